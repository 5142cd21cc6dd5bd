// BROAD benchmark (Laidig et al., Data 6(7):72, 2021; data README and
// docs/studies/orientation.md#broad): 9 trials, v5-compressed .mat: imu_gyr rad/s, imu_acc m/s²,
// imu_mag µT, opt_quat (w x y z, IMU to ENU, NaN where markers were lost) -> truth.q_eb, movement
// -> truth.active, sampling_rate; trials.json groups -> attributes (group name -> "1"/"0", category
// -> group, "description"). opt_pos is not loaded.
#pragma once

#include <filesystem>
#include <memory>

#include "experiments/datasets/dataset.hpp"

namespace imubench::datasets {

/// One trial file with its trials.json (tests pass explicit paths; empty json path: no groups).
Recording load_broad_file(const std::filesystem::path& mat_path, const std::filesystem::path& trials_json, const std::string& id);
std::unique_ptr<Dataset> make_broad_dataset();

}  // namespace imubench::datasets
