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

/// Known names (each adapter's header states its conversions):
///   wagyromag_rig      12 rig files, SI after the authors' preprocessing; truth.angle_rad,
///                      angle_rate_rad_s, intensity = active (r > 35 deg/s); channels angle_ref_deg,
///                      rate_ref_deg_s, rate_rms_deg_s, angle_raw, temp_raw, battery_raw,
///                      packet_counter; scalars gravity_m_s2 (9.797024), rmse_skip_samples (300)
///   wagyromag_rig_inmed2014  the same without each file's first data row (the INMED 2014 reader)
///   wagyromag_rig_raw  the same in raw counts (units = counts); wagyromag_calibration() gives the models
///   broad              9 trials; truth.q_eb (NaN kept), truth.active = movement; attributes = trial groups
///   pyshoe_vicon       28 trials; truth.active = vicon_speed >= 0.05 m/s; channels gt_x/y/z,
///                      vicon_speed_m_s, zv_*_opt; scalars G_*_opt, trial_error_*, best_error, gravity_m_s2
///   imucal_ferraris    annotated_session (counts), example_ferraris_session (SI); labels, poses, turns
///   imu_tk_xsens       xsens (counts, 100 Hz)
///   sunsided_sphere    mpu6050 (acc, gyr, temp), hmc5883l (mag only): separate rates, not resampled
///   ck_tumble          acc_mag_log (acc + mag, rate unknown: fs_hz = 1)
/// Throws std::invalid_argument naming the known ones.
std::unique_ptr<Dataset> make_dataset(const std::string& name);
std::vector<std::string> dataset_names();

}  // namespace imubench::datasets
