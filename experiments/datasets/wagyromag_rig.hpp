// Wagyromag rig (the thesis author's MIMU on a one-axis pitch rig, INMED 2014; data README and
// docs/studies/orientation.md#preprocessing): 40 Hz raw 10-bit recordings, the author's
// calibration, a potentiometer reference angle. Three datasets: `wagyromag_rig` (calibrated, the
// authors' preprocessing, SI, every recorded sample), `wagyromag_rig_inmed2014` (the same without
// each file's first data row, as the INMED 2014 author's reader loads them; RigFirstRow) and
// `wagyromag_rig_raw` (the samples of `wagyromag_rig` in raw counts, units = counts, for
// calibration studies).
#pragma once

#include <filesystem>
#include <memory>

#include "algorithms/core/sensor_model.hpp"
#include "experiments/datasets/dataset.hpp"

namespace imubench::datasets {

/// The author's calibration (calibration.json) in the y = A u + b form of SensorModel, in the
/// author's units: acc u in m/s² (A = Ka·Ra, b = ba), gyro u in deg/s (A = Kg·Rg, b = bg),
/// mag u in Gauss (A = S·T, b); y in counts. Throws naming the file when it is missing/malformed.
struct WagyromagCalibration {
  SensorModel acc, gyr, mag;
};
WagyromagCalibration wagyromag_calibration();
/// The same from an explicit calibration.json path (tests).
WagyromagCalibration wagyromag_calibration(const std::filesystem::path& json_path);

/// Raw potentiometer value -> degrees from angle_lut.csv (raw,angle_deg; raw 1..644), linear
/// interpolation; 0 or outside the table -> NaN.
class AngleLut {
 public:
  explicit AngleLut(const std::filesystem::path& csv_path);
  double operator()(double raw) const;

 private:
  std::vector<double> raw_, deg_;
};

/// Constants of the authors' preprocessing.
inline constexpr double kWagyromagGravity = 9.797024;  ///< m/s², local gravity (Granada)
inline constexpr double kWagyromagFs = 40.0;            ///< Hz
inline constexpr double kRigIntenseRateDegS = 35.0;     ///< deg/s, the rig's intensity rule

/// Options for reading one rig file directly (tests and tools).
struct RigFiles {
  std::filesystem::path csv, calibration_json, angle_lut_csv;
};
/// What the reader does with a file's first data row (line 3, packet counter 0). `keep`: every
/// recorded sample (imubench's reading; the row is a valid rest sample). `drop`: the reader of the
/// INMED 2014 scripts (wagLibrary.m load_data: dlmread(file, ';', 3, 1) skips the device line, the
/// header and that row), on which the author's published and reference results were computed: the
/// gyro rest offset then comes from the second row, and every detector frame starts one sample
/// later — for the fsd gating marker that alone decides whether ours equals his (docs/studies/orientation.md).
enum class RigFirstRow { keep, drop };

/// Loads one recording. `raw`: counts, no calibration or axis changes (reference angle and
/// intensity still given). Malformed files throw FILE:LINE.
Recording load_wagyromag_file(const RigFiles& files, const std::string& id, bool raw, RigFirstRow first_row = RigFirstRow::keep);

std::unique_ptr<Dataset> make_wagyromag_rig_dataset(bool raw, RigFirstRow first_row = RigFirstRow::keep);

}  // namespace imubench::datasets
