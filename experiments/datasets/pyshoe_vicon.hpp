// PyShoe VICON trials (Wagstaff, Peretroukhin, Kelly, IEEE Sensors J. 2019; data README and
// docs/studies/detection.md#real-recordings-and-their-references): 28 foot-mounted trials, v5 .mat:
// imu N×6 (acc m/s², then gyro rad/s), ts, gt (VICON foot position, m) -> channels gt_x/y/z; the
// stored zero-velocity labels zv_*_opt (1 = rest; detector outputs, not truth) -> channels;
// G_*_opt, trial_error_*, best_error -> scalars; best_detector -> attributes. truth.active =
// vicon_speed >= 0.05 m/s (the stated rule).
#pragma once

#include <filesystem>
#include <memory>

#include "experiments/datasets/dataset.hpp"

namespace imubench::datasets {

inline constexpr double kPyshoeGravity = 9.8029;          ///< m/s², pyshoe's g
inline constexpr double kPyshoeActiveSpeed = 0.05;        ///< m/s, the vicon_speed rule
inline constexpr double kPyshoeFs = 200.0;                ///< Hz

Recording load_pyshoe_file(const std::filesystem::path& mat_path, const std::string& id);
std::unique_ptr<Dataset> make_pyshoe_vicon_dataset();

}  // namespace imubench::datasets
