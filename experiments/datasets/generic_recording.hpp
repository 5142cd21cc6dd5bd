// The `imubench apply` / `correct` / `score` input: a user's recording as the generic CSV
//   t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z[,mag_x,mag_y,mag_z][,temp_c][,label]
// (any delimiter; other column names through `columns`; a triad column may carry its unit as a
// suffix, `gyr_x_dps`, `acc_x_g`, `mag_x_gauss`, `t_ms`, as `imubench correct` writes them) or a
// MATLAB .mat file with named variables, converted to SI (or kept in raw counts when a unit says
// `counts`, with the series' units set accordingly). Any other CSV column is kept as text in
// `LoadedRecording::other` and named once in a warning. Nothing silent: a non-finite sample, a time
// column that does not increase or implies a rate outside [1 Hz, 100 kHz], `fs_hz` contradicting
// the times, |ω| beyond any IMU's range and a median |a| or |m| far from the earth's for the
// declared unit are errors with the evidence (docs/conventions.md, "Input checks"). Errors name
// FILE:LINE (CSV) or FILE and variable.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/types.hpp"

namespace imubench::datasets {

enum class GyrUnit { rad_s, dps, counts };
enum class AccUnit { m_s2, g, counts };
enum class MagUnit { ut, gauss, nt, counts };
enum class TimeUnit { s, ms, us, ns };
/// What a non-finite triad sample does: an error naming FILE:LINE (default), dropped with its row,
/// or replaced by the triad's previous finite sample (the first finite one for a leading run).
enum class NonFinite { error, skip, hold };

/// Parse "rad_s|dps|counts", "m_s2|g|counts", "ut|gauss|nt|counts"; throw std::invalid_argument naming the valid ones.
GyrUnit parse_gyr_unit(const std::string& s);
AccUnit parse_acc_unit(const std::string& s);
MagUnit parse_mag_unit(const std::string& s);
TimeUnit parse_time_unit(const std::string& s);   ///< s | ms | us | ns
NonFinite parse_nonfinite(const std::string& s);  ///< error | skip | hold
const char* unit_name(GyrUnit u);
const char* unit_name(AccUnit u);
const char* unit_name(MagUnit u);
/// Seconds per unit (1, 1e-3, 1e-6, 1e-9).
double seconds_per(TimeUnit u);

struct RecordingOptions {
  /// Declared units; unset: the column's unit suffix, else SI (rad_s, m_s2, ut). A declared unit that
  /// contradicts a suffix is an error.
  std::optional<GyrUnit> gyr_unit;
  std::optional<AccUnit> acc_unit;
  std::optional<MagUnit> mag_unit;
  /// Unit of the time column; unset: the `t_UNIT` suffix, else seconds.
  std::optional<TimeUnit> time_unit;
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
  /// CSV delimiter; ' ' means runs of spaces or tabs.
  char delimiter = ',';
  /// CSV only: role -> column name (roles t, gyr_x..z, acc_x..z, mag_x..z, temp_c, label), e.g.
  /// {"t": "timestamp", "gyr_x": "gx"} (the --columns flag).
  std::map<std::string, std::string> columns;
  NonFinite nonfinite = NonFinite::error;
  /// False skips the unit plausibility checks (|ω| range, median |a| and |m|); the time and
  /// non-finite checks always apply.
  bool check_units = true;
};

struct LoadedRecording {
  ImuSeries series;
  bool has_gyr = false, has_acc = false;  ///< series.has_mag says the same for mag
  std::vector<std::string> warnings;      ///< ignored columns, estimated rate, handled non-finite samples...
  /// The units the triads were read in (declared or from the header), for messages and `correct`.
  GyrUnit gyr_unit = GyrUnit::rad_s;
  AccUnit acc_unit = AccUnit::m_s2;
  MagUnit mag_unit = MagUnit::ut;
  /// CSV columns that are no part of the recording, as text per kept row (`correct` passes them on).
  std::vector<std::string> other_names;
  std::vector<std::vector<std::string>> other;  ///< other[c][k]
  std::size_t nonfinite_handled = 0;            ///< samples skipped or held (NonFinite::skip / hold)
};

/// The nominal rate of a time column: 1 / its median step (what the readers store in fs_hz when no
/// --fs is given; the Python module uses it so that its results equal the CLI's).
double rate_from_times(const std::vector<double>& t_s);

/// Parses --columns "t=timestamp,gyr_x=gx,..."; throws std::invalid_argument on an unknown role,
/// a malformed item or a role given twice.
std::map<std::string, std::string> parse_columns(const std::string& spec);
/// Parses --delimiter: one character, or "tab", "space" (runs of blanks), "comma", "semicolon".
char parse_delimiter(const std::string& s);

/// Dispatches on the extension: .mat -> read_generic_mat, anything else -> read_generic_csv.
LoadedRecording read_recording(const std::filesystem::path& path, const RecordingOptions& options = {});
LoadedRecording read_generic_csv(const std::filesystem::path& path, const RecordingOptions& options = {});
LoadedRecording read_generic_mat(const std::filesystem::path& path, const RecordingOptions& options = {});
/// The generic CSV from text in memory (`file_name` is used in messages).
LoadedRecording parse_generic_csv(std::string_view text, const std::string& file_name, const RecordingOptions& options = {});

/// Parses "gyr=imu_gyr,acc=imu_acc,mag=imu_mag,t=ts" (the --mat-vars flag); throws
/// std::invalid_argument on an unknown role or a malformed item.
std::map<std::string, std::string> parse_mat_vars(const std::string& spec);

}  // namespace imubench::datasets
