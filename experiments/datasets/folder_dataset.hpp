// A generic dataset: a folder of CSV or .mat recordings with truth columns, described by a small
// `dataset.toml` beside them (data/README.md, "Add a dataset"). Named in configs and on the
// command line as "folder:PATH" (PATH absolute, or relative to the data root):
//
//   files = ".csv"                  # recordings: every file of the folder with this ending (.csv | .mat)
//   fs_hz = 100.0                   # optional; required without a time column
//   delimiter = ","                 # CSV only; time_unit = "s" | "ms" | "us" | "ns"
//   [units]    gyr = "dps"  acc = "g"  mag = "ut"        # as --gyr-unit ... (default SI)
//   [columns]  t = "timestamp"  gyr_x = "gx" ...         # CSV: as --columns
//   [mat_vars] gyr = "imu_gyr"  acc = "imu_acc" ...      # .mat: as --mat-vars
//   [truth]                                               # any of:
//   quaternion = ["qw", "qx", "qy", "qz"]   # CSV columns (or one N×4 .mat variable name): truth.q_eb
//   frame = "enu"                            # earth frame of that quaternion (enu | ned | nwu)
//   angle_deg = "angle"                      # reference angle (deg): truth.angle_rad
//   active = "moving"                        # reference marker 0/1: truth.active
//
// Every recording is read by the generic reader, with its checks (generic_recording.hpp).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "experiments/datasets/dataset.hpp"

namespace imubench::datasets {

/// The prefix that names a folder dataset: make_dataset("folder:PATH").
inline constexpr const char* kFolderDatasetPrefix = "folder:";

/// Reads DIR/dataset.toml; throws std::runtime_error "DIR/dataset.toml:LINE: ..." on a bad key.
std::unique_ptr<Dataset> make_folder_dataset(const std::filesystem::path& dir);

}  // namespace imubench::datasets
