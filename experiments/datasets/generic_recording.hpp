// The `imubench apply` / `correct` input: a user's recording as the generic CSV
//   t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z[,mag_x,mag_y,mag_z][,temp_c][,label]
// or a MATLAB .mat file with named variables, converted to SI (or kept in raw counts when a unit
// flag says `counts`, with the series' units set accordingly). Any other CSV column is ignored and
// named once in a warning returned to the caller. Errors name FILE:LINE (CSV) or FILE and variable.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/types.hpp"

namespace imubench::datasets {

enum class GyrUnit { rad_s, dps, counts };
enum class AccUnit { m_s2, g, counts };
enum class MagUnit { ut, gauss, nt, counts };

/// Parse "rad_s|dps|counts", "m_s2|g|counts", "ut|gauss|nt|counts"; throw std::invalid_argument naming the valid ones.
GyrUnit parse_gyr_unit(const std::string& s);
AccUnit parse_acc_unit(const std::string& s);
MagUnit parse_mag_unit(const std::string& s);

struct RecordingOptions {
  GyrUnit gyr_unit = GyrUnit::rad_s;
  AccUnit acc_unit = AccUnit::m_s2;
  MagUnit mag_unit = MagUnit::ut;
  /// g -> m/s^2 factor for `acc_unit = g`.
  double gravity_m_s2 = kStandardGravity;
  /// Sampling rate (Hz) when the input has no time column/variable; when both are given the
  /// times are used and fs_hz is the nominal rate stored in the series.
  double fs_hz = 0.0;
  /// Which triads must be present (filters/detectors: gyr and acc; a calibrator: its sensor's).
  /// A triad that is absent and not required is left empty (see LoadedRecording::has_*).
  bool need_gyr = true;
  bool need_acc = true;
  bool need_mag = false;
  /// .mat only: role -> variable, roles gyr, acc, mag, t, temp. A value may select three columns
  /// of a wider variable, 1-based inclusive: "imu[4:6]" (e.g. pyshoe's N×6 imu, acc then gyro).
  /// Empty: the usual names are tried (gyr|imu_gyr|gyro, acc|imu_acc, mag|imu_mag, t|ts|time, temp_c).
  std::map<std::string, std::string> mat_vars;
  /// CSV delimiter.
  char delimiter = ',';
};

struct LoadedRecording {
  ImuSeries series;
  bool has_gyr = false, has_acc = false;  ///< series.has_mag says the same for mag
  std::vector<std::string> warnings;      ///< ignored columns, estimated rate, non-finite values...
};

/// Dispatches on the extension: .mat -> read_generic_mat, anything else -> read_generic_csv.
LoadedRecording read_recording(const std::filesystem::path& path, const RecordingOptions& options = {});
LoadedRecording read_generic_csv(const std::filesystem::path& path, const RecordingOptions& options = {});
LoadedRecording read_generic_mat(const std::filesystem::path& path, const RecordingOptions& options = {});

/// Parses "gyr=imu_gyr,acc=imu_acc,mag=imu_mag,t=ts" (the --mat-vars flag); throws
/// std::invalid_argument on an unknown role or a malformed item.
std::map<std::string, std::string> parse_mat_vars(const std::string& spec);

}  // namespace imubench::datasets
