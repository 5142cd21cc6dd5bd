// Real-recording datasets: each adapter turns one dataset folder of the data root into ImuSeries
// (SI, with whatever truth the dataset has) — or, for the calibration sessions, raw series with
// their sections. A missing or malformed file is an error naming the file (and line).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/core/types.hpp"

namespace imubench::datasets {

/// One recording of a dataset with its truth (in series.truth) and dataset-specific channels.
struct Recording {
  std::string id;     ///< e.g. "01_undisturbed_slow_rotation_A", "pitch_fast_slow_03"
  ImuSeries series;   ///< SI unless the dataset is raw calibration data (units say so)
  /// Extra per-sample channels, e.g. "zv_shoe_opt" (pyshoe stored labels), "angle_ref_rad".
  std::map<std::string, std::vector<double>> channels;
  /// Extra scalars, e.g. "G_shoe_opt", "gravity_m_s2".
  std::map<std::string, double> scalars;
  /// Free-form attributes, e.g. trial groups from broad/trials.json ("disturbed" -> "1").
  std::map<std::string, std::string> attributes;
};

class Dataset {
 public:
  virtual ~Dataset() = default;
  virtual std::string name() const = 0;
  /// Recording ids in a stable order (file-name order).
  virtual std::vector<std::string> recordings() const = 0;
  virtual Recording load(const std::string& id) const = 0;
};

/// Known names: "wagyromag_rig", "broad", "pyshoe_vicon", "imucal_ferraris", "imu_tk_xsens",
/// "sunsided_sphere", "ck_tumble". Throws std::invalid_argument naming the known ones.
std::unique_ptr<Dataset> make_dataset(const std::string& name);
std::vector<std::string> dataset_names();

}  // namespace imubench::datasets
