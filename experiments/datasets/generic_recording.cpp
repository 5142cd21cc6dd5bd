#include "experiments/datasets/generic_recording.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <set>
#include <stdexcept>

#include "experiments/datasets/csv_reader.hpp"
#include "experiments/datasets/mat_file.hpp"

namespace imubench::datasets {
namespace {

const std::set<std::string> kMatRoles = {"gyr", "acc", "mag", "t", "temp"};
const std::vector<std::string> kCsvRoles = {"t",     "gyr_x", "gyr_y", "gyr_z", "acc_x",  "acc_y",
                                            "acc_z", "mag_x", "mag_y", "mag_z", "temp_c", "label"};

// Limits of the input checks (docs/conventions.md, "Input checks").
constexpr double kMinRateHz = 1.0, kMaxRateHz = 1e5;
constexpr double kFsTolerance = 0.05;  // --fs against the time column's median step, relative
// 10 % beyond +-4000 deg/s, the widest full-scale range of the MEMS gyroscopes of motion studies.
constexpr double kMaxGyrRadS = 4400.0 * kDegToRad;
constexpr double kAccMedianMinG = 0.5, kAccMedianMaxG = 2.0;       // median |a| over the recording, in g
constexpr double kMagMedianMinUt = 5.0, kMagMedianMaxUt = 1000.0;  // the earth's field is 25-65 uT

using Where = std::function<std::string(std::size_t)>;  // location of sample k: "FILE:LINE" or "FILE: sample K"

double gyr_factor(GyrUnit u) { return u == GyrUnit::dps ? kDegToRad : 1.0; }
double acc_factor(AccUnit u, double g) { return u == AccUnit::g ? g : 1.0; }
double mag_factor(MagUnit u) {
  switch (u) {
    case MagUnit::gauss: return kUtPerGauss;
    case MagUnit::nt: return 1e-3;
    default: return 1.0;
  }
}

void set_units(LoadedRecording& out) {
  ImuSeries& s = out.series;
  s.units.gyr = out.gyr_unit == GyrUnit::counts ? TriadUnits::counts : TriadUnits::si;
  s.units.acc = out.acc_unit == AccUnit::counts ? TriadUnits::counts : TriadUnits::si;
  s.units.mag = out.mag_unit == MagUnit::counts ? TriadUnits::counts : TriadUnits::si;
}

std::vector<Vec3> triad(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z, double f) {
  std::vector<Vec3> out(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) out[k] = Vec3(x[k], y[k], z[k]) * f;
  return out;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double median_dt(const std::vector<double>& t) {
  std::vector<double> d;
  d.reserve(t.size());
  for (std::size_t k = 1; k < t.size(); ++k) d.push_back(t[k] - t[k - 1]);
  return median(std::move(d));
}

template <class T>
void keep_rows(std::vector<T>& v, const std::vector<char>& bad) {
  if (v.empty()) return;
  std::size_t j = 0;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!bad[k]) v[j++] = std::move(v[k]);
  v.resize(j);
}

// Non-finite triad or temperature samples: an error naming the sample, or skipped / held and counted.
// `rows` maps the kept samples to the input's (for later messages); skipping compacts it too.
void handle_nonfinite(LoadedRecording& out, const RecordingOptions& o, const std::string& file, const Where& where,
                      std::vector<std::size_t>& rows) {
  ImuSeries& s = out.series;
  const std::size_t n = s.size();
  std::vector<char> bad(n, 0);
  std::size_t count = 0;
  auto scan = [&](const char* name, auto&& finite_at, auto&& text_at, std::size_t size) {
    for (std::size_t k = 0; k < size; ++k) {
      if (finite_at(k)) continue;
      if (o.nonfinite == NonFinite::error)
        throw std::runtime_error(
            fmt::format("{}: {} sample is not finite ({}); --nonfinite skip|hold drops or holds such samples", where(k), name, text_at(k)));
      if (!bad[k]) ++count;
      bad[k] = 1;
    }
  };
  for (const auto& triad : {std::pair{"gyr", &s.gyr_b}, std::pair{"acc", &s.acc_b}, std::pair{"mag", &s.mag_b}}) {
    const std::vector<Vec3>& v = *triad.second;  // not a structured binding: Clang 14 cannot capture one
    scan(
        triad.first, [&](std::size_t k) { return v[k].allFinite(); },
        [&](std::size_t k) { return fmt::format("{}, {}, {}", v[k].x(), v[k].y(), v[k].z()); }, v.size());
  }
  scan(
      "temp_c", [&](std::size_t k) { return std::isfinite(s.temp_c[k]); }, [&](std::size_t k) { return fmt::format("{}", s.temp_c[k]); },
      s.temp_c.size());
  if (count == 0) return;
  if (o.nonfinite == NonFinite::skip) {
    keep_rows(s.t_s, bad);
    keep_rows(s.gyr_b, bad);
    keep_rows(s.acc_b, bad);
    keep_rows(s.mag_b, bad);
    keep_rows(s.temp_c, bad);
    keep_rows(s.label, bad);
    for (auto& c : out.other) keep_rows(c, bad);
    keep_rows(rows, bad);
    if (s.t_s.empty()) throw std::runtime_error(file + ": every sample has a non-finite value (--nonfinite skip leaves none)");
  } else {
    auto hold = [&](auto& v, auto&& finite) {
      std::size_t first = 0;
      while (first < v.size() && !finite(v[first])) ++first;
      if (first == v.size()) {
        if (v.empty()) return;
        throw std::runtime_error(file + ": a channel has no finite sample at all (--nonfinite hold has nothing to hold)");
      }
      for (std::size_t k = 0; k < first; ++k) v[k] = v[first];
      for (std::size_t k = first + 1; k < v.size(); ++k)
        if (!finite(v[k])) v[k] = v[k - 1];
    };
    for (auto* v : {&s.gyr_b, &s.acc_b, &s.mag_b}) hold(*v, [](const Vec3& x) { return x.allFinite(); });
    hold(s.temp_c, [](double x) { return std::isfinite(x); });
  }
  out.nonfinite_handled = count;
  out.warnings.push_back(fmt::format("{}: {} samples with non-finite values {} (--nonfinite {})", file, count,
                                     o.nonfinite == NonFinite::skip ? "dropped" : "held",
                                     o.nonfinite == NonFinite::skip ? "skip" : "hold"));
}

// The time column: finite and increasing (errors name the sample).
void check_times(const std::vector<double>& t, const Where& where) {
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k])) throw std::runtime_error(fmt::format("{}: time t = {} is not finite", where(k), t[k]));
    if (k > 0 && !(t[k] > t[k - 1]))
      throw std::runtime_error(fmt::format("{}: time t = {} does not increase (previous row t = {})", where(k), t[k], t[k - 1]));
  }
}

// The nominal rate: from the times (checked against --fs when both are given) or --fs; always in
// [1 Hz, 100 kHz].
void set_rate(LoadedRecording& out, const RecordingOptions& o, const std::string& file, bool has_time, const char* time_unit) {
  ImuSeries& s = out.series;
  if (s.size() < 2 && o.fs_hz <= 0.0)
    throw std::runtime_error(
        fmt::format("{}: {} sample: at least 2 are needed to estimate the sampling rate (or give --fs)", file, s.size()));
  if (has_time && s.size() >= 2) {
    const double dt = median_dt(s.t_s), rate = rate_from_times(s.t_s);
    if (!(rate >= kMinRateHz && rate <= kMaxRateHz))
      throw std::runtime_error(
          fmt::format("{}: the time column's median step is {:.6g} s (time unit {}), a rate of {:.6g} Hz, outside [1 Hz, 100 kHz]; "
                      "is the time in another unit? (--time-unit s|ms|us|ns)",
                      file, dt, time_unit, rate));
    if (o.fs_hz > 0.0 && std::abs(o.fs_hz * dt - 1.0) > kFsTolerance)
      throw std::runtime_error(
          fmt::format("{}: --fs {} Hz contradicts the time column (median step {:.6g} s = {:.6g} Hz)", file, o.fs_hz, dt, rate));
    s.fs_hz = o.fs_hz > 0.0 ? o.fs_hz : rate;
    if (o.fs_hz <= 0.0)
      out.warnings.push_back(fmt::format("{}: sampling rate estimated from the times: {:.6g} Hz (median step)", file, s.fs_hz));
  } else {
    s.fs_hz = o.fs_hz;
  }
  if (!(s.fs_hz >= kMinRateHz && s.fs_hz <= kMaxRateHz))
    throw std::runtime_error(fmt::format("{}: sampling rate {} Hz is outside [1 Hz, 100 kHz]", file, s.fs_hz));
}

// The declared units against what a body on earth measures: |ω| within any IMU's range, median |a|
// near g, median |m| near the earth's field (SI triads only; counts are not checked).
void check_units(const LoadedRecording& out, const RecordingOptions& o, const std::string& file, const Where& where) {
  const ImuSeries& s = out.series;
  const std::string skip = "--trust-units skips this check";
  if (!s.gyr_b.empty() && out.gyr_unit != GyrUnit::counts) {
    std::size_t kmax = 0;
    for (std::size_t k = 1; k < s.gyr_b.size(); ++k)
      if (s.gyr_b[k].norm() > s.gyr_b[kmax].norm()) kmax = k;
    const double w = s.gyr_b[kmax].norm();
    if (w > kMaxGyrRadS)
      throw std::runtime_error(
          fmt::format("{}: |gyr| = {:.6g} rad/s ({:.6g} deg/s) read as {}, beyond the range of any IMU (+-4000 deg/s); {} ({})",
                      where(kmax), w, rad2deg(w), unit_name(out.gyr_unit),
                      out.gyr_unit == GyrUnit::rad_s ? "is the gyroscope in deg/s? (--gyr-unit dps)" : "check --gyr-unit", skip));
  }
  auto median_norm = [](const std::vector<Vec3>& v) {
    std::vector<double> n(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) n[k] = v[k].norm();
    return median(std::move(n));
  };
  if (!s.acc_b.empty() && out.acc_unit != AccUnit::counts) {
    const double a = median_norm(s.acc_b), g = o.gravity_m_s2;
    if (!(a >= kAccMedianMinG * g && a <= kAccMedianMaxG * g))
      throw std::runtime_error(fmt::format(
          "{}: median |acc| = {:.6g} m/s^2 over {} samples read as {}, but a body on earth reads about g = {} m/s^2 at rest; {} ({})", file,
          a, s.acc_b.size(), unit_name(out.acc_unit), g,
          out.acc_unit == AccUnit::m_s2 && a < kAccMedianMinG * g ? "is the accelerometer in g? (--acc-unit g)"
          : out.acc_unit == AccUnit::g                            ? "is the accelerometer in m/s^2? (--acc-unit m_s2)"
                                                                  : "check --acc-unit",
          skip));
  }
  if (s.has_mag && !s.mag_b.empty() && out.mag_unit != MagUnit::counts) {
    const double m = median_norm(s.mag_b);
    if (!(m >= kMagMedianMinUt && m <= kMagMedianMaxUt))
      throw std::runtime_error(
          fmt::format("{}: median |mag| = {:.6g} uT over {} samples read as {}, but the earth's field is 25-65 uT; {} ({})", file, m,
                      s.mag_b.size(), unit_name(out.mag_unit),
                      m < kMagMedianMinUt ? "is the magnetometer in gauss? (--mag-unit gauss)" : "is it in nT? (--mag-unit nt)", skip));
  }
}

// Shared tail of both readers: non-finite samples, times, rate, units.
void finish(LoadedRecording& out, const RecordingOptions& o, const std::string& file, bool has_time, TimeUnit tu, const Where& where) {
  ImuSeries& s = out.series;
  if (has_time) {
    check_times(s.t_s, where);
    if (tu != TimeUnit::s)
      for (double& x : s.t_s) x *= seconds_per(tu);
  }
  std::vector<std::size_t> rows(s.size());
  for (std::size_t k = 0; k < rows.size(); ++k) rows[k] = k;
  handle_nonfinite(out, o, file, where, rows);
  static const char* const kTimeNames[] = {"s", "ms", "us", "ns"};
  set_rate(out, o, file, has_time, kTimeNames[static_cast<int>(tu)]);
  if (o.check_units) check_units(out, o, file, [&](std::size_t k) { return where(rows[k]); });
  s.source = "file:" + file;
}

// Parses "name" or "name[a:b]" (1-based inclusive, three columns).
struct VarSel {
  std::string name;
  std::size_t first = 0;  // 0-based
  bool ranged = false;
};

VarSel parse_sel(const std::string& role, const std::string& v) {
  VarSel s;
  const auto lb = v.find('[');
  if (lb == std::string::npos) {
    s.name = v;
    return s;
  }
  s.name = v.substr(0, lb);
  const auto colon = v.find(':', lb);
  const auto rb = v.find(']', lb);
  int a = 0, b = 0;
  try {
    if (colon == std::string::npos || rb == std::string::npos || rb != v.size() - 1) throw std::invalid_argument("");
    a = std::stoi(v.substr(lb + 1, colon - lb - 1));
    b = std::stoi(v.substr(colon + 1, rb - colon - 1));
  } catch (const std::exception&) {
    throw std::invalid_argument(fmt::format("mat variable \"{}\" for {}: expected NAME or NAME[a:b] (1-based columns)", v, role));
  }
  if (a < 1 || b - a != 2)
    throw std::invalid_argument(fmt::format("mat variable \"{}\" for {}: the column range must select 3 columns, e.g. [4:6]", v, role));
  s.first = static_cast<std::size_t>(a - 1);
  s.ranged = true;
  return s;
}

// "k=v,k=v" into a map, roles checked against `known`.
std::map<std::string, std::string> parse_assignments(const std::string& spec, const std::string& flag, const std::string& known_list,
                                                     const std::function<bool(const std::string&)>& known) {
  std::map<std::string, std::string> out;
  std::size_t i = 0;
  while (i <= spec.size()) {
    // Commas inside [a:b] do not occur, so a plain split is enough.
    const auto j = std::min(spec.find(',', i), spec.size());
    const std::string item = spec.substr(i, j - i);
    if (!item.empty()) {
      const auto eq = item.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
        throw std::invalid_argument(flag + " item \"" + item + "\": expected ROLE=" + (flag == "--columns" ? "COLUMN" : "VARIABLE"));
      const std::string role = item.substr(0, eq);
      if (!known(role)) throw std::invalid_argument(flag + ": unknown role \"" + role + "\" (known: " + known_list + ")");
      if (out.count(role) != 0) throw std::invalid_argument(flag + ": role \"" + role + "\" given twice");
      out[role] = item.substr(eq + 1);
    }
    i = j + 1;
  }
  return out;
}

}  // namespace

double rate_from_times(const std::vector<double>& t_s) { return t_s.size() < 2 ? 0.0 : 1.0 / median_dt(t_s); }

GyrUnit parse_gyr_unit(const std::string& s) {
  if (s == "rad_s") return GyrUnit::rad_s;
  if (s == "dps") return GyrUnit::dps;
  if (s == "counts") return GyrUnit::counts;
  throw std::invalid_argument("unknown gyroscope unit \"" + s + "\" (known: rad_s, dps, counts)");
}
AccUnit parse_acc_unit(const std::string& s) {
  if (s == "m_s2") return AccUnit::m_s2;
  if (s == "g") return AccUnit::g;
  if (s == "counts") return AccUnit::counts;
  throw std::invalid_argument("unknown accelerometer unit \"" + s + "\" (known: m_s2, g, counts)");
}
MagUnit parse_mag_unit(const std::string& s) {
  if (s == "ut") return MagUnit::ut;
  if (s == "gauss") return MagUnit::gauss;
  if (s == "nt") return MagUnit::nt;
  if (s == "counts") return MagUnit::counts;
  throw std::invalid_argument("unknown magnetometer unit \"" + s + "\" (known: ut, gauss, nt, counts)");
}
TimeUnit parse_time_unit(const std::string& s) {
  if (s == "s") return TimeUnit::s;
  if (s == "ms") return TimeUnit::ms;
  if (s == "us") return TimeUnit::us;
  if (s == "ns") return TimeUnit::ns;
  throw std::invalid_argument("unknown time unit \"" + s + "\" (known: s, ms, us, ns)");
}
NonFinite parse_nonfinite(const std::string& s) {
  if (s == "error") return NonFinite::error;
  if (s == "skip") return NonFinite::skip;
  if (s == "hold") return NonFinite::hold;
  throw std::invalid_argument("unknown --nonfinite policy \"" + s + "\" (known: error, skip, hold)");
}
const char* unit_name(GyrUnit u) { return u == GyrUnit::rad_s ? "rad_s" : u == GyrUnit::dps ? "dps" : "counts"; }
const char* unit_name(AccUnit u) { return u == AccUnit::m_s2 ? "m_s2" : u == AccUnit::g ? "g" : "counts"; }
const char* unit_name(MagUnit u) {
  switch (u) {
    case MagUnit::ut:
      return "ut";
    case MagUnit::gauss:
      return "gauss";
    case MagUnit::nt:
      return "nt";
    default:
      return "counts";
  }
}
double seconds_per(TimeUnit u) {
  switch (u) {
    case TimeUnit::ms:
      return 1e-3;
    case TimeUnit::us:
      return 1e-6;
    case TimeUnit::ns:
      return 1e-9;
    default:
      return 1.0;
  }
}

std::map<std::string, std::string> parse_mat_vars(const std::string& spec) {
  return parse_assignments(spec, "--mat-vars", "gyr, acc, mag, t, temp", [](const std::string& r) { return kMatRoles.count(r) != 0; });
}

std::map<std::string, std::string> parse_columns(const std::string& spec) {
  return parse_assignments(spec, "--columns", "t, gyr_x..z, acc_x..z, mag_x..z, temp_c, label",
                           [](const std::string& r) { return std::find(kCsvRoles.begin(), kCsvRoles.end(), r) != kCsvRoles.end(); });
}

char parse_delimiter(const std::string& s) {
  if (s == "tab" || s == "\\t" || s == "\t") return '\t';
  if (s == "space" || s == " ") return ' ';
  if (s == "comma") return ',';
  if (s == "semicolon") return ';';
  if (s.size() == 1 && s[0] != '"' && s[0] != '\n' && s[0] != '\r') return s[0];
  throw std::invalid_argument("--delimiter \"" + s + "\": expected one character, or tab, space, comma, semicolon");
}

LoadedRecording read_recording(const std::filesystem::path& path, const RecordingOptions& options) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".mat" ? read_generic_mat(path, options) : read_generic_csv(path, options);
}

namespace {

CsvOptions csv_options(const RecordingOptions& o) {
  CsvOptions co;
  co.whitespace = o.delimiter == ' ';
  co.delimiter = o.delimiter;
  return co;
}

LoadedRecording recording_from_table(const CsvTable& t, const RecordingOptions& o) {
  const std::string& file = t.file();
  const std::string at_header = fmt::format("{}:{}", file, t.header_line());
  LoadedRecording out;
  ImuSeries& s = out.series;
  std::set<std::string> used;
  for (const auto& [role, name] : o.columns) {
    if (std::find(kCsvRoles.begin(), kCsvRoles.end(), role) == kCsvRoles.end())
      throw std::invalid_argument(fmt::format("--columns: unknown role \"{}\"", role));
    if (!t.has_column(name))
      throw std::runtime_error(fmt::format("{}: --columns {}={}: the header has no column \"{}\"", at_header, role, name, name));
  }
  // The column of a role: mapped by --columns, else its own name, else its name with a unit suffix
  // (returned in `suffix`). Empty when absent.
  auto find = [&](const std::string& role, std::initializer_list<const char*> suffixes, std::string& suffix) -> std::string {
    suffix.clear();
    if (auto it = o.columns.find(role); it != o.columns.end()) return it->second;
    if (t.has_column(role)) return role;
    std::string hit;
    for (const char* sx : suffixes)
      if (t.has_column(role + "_" + sx)) {
        if (!hit.empty()) throw std::runtime_error(fmt::format("{}: both \"{}\" and \"{}\" are present", at_header, hit, role + "_" + sx));
        hit = role + "_" + sx;
        suffix = sx;
      }
    return hit;
  };
  // A triad: all three axes or none (unless needed), one unit for the three.
  auto triad_columns = [&](const std::string& p, std::initializer_list<const char*> suffixes, bool needed, std::string& unit) {
    std::array<std::string, 3> names, sfx;
    bool any = false;
    for (int i = 0; i < 3; ++i) {
      names[static_cast<std::size_t>(i)] = find(p + "_" + "xyz"[i], suffixes, sfx[static_cast<std::size_t>(i)]);
      any = any || !names[static_cast<std::size_t>(i)].empty();
    }
    if (!any && !needed) return std::array<std::string, 3>{};
    for (int i = 0; i < 3; ++i)
      if (names[static_cast<std::size_t>(i)].empty()) (void)t.column_index(p + "_" + "xyz"[i]);  // throws "missing column"
    if (sfx[0] != sfx[1] || sfx[0] != sfx[2])
      throw std::runtime_error(
          fmt::format("{}: the {} columns carry different units ({}, {}, {})", at_header, p, names[0], names[1], names[2]));
    unit = sfx[0];
    for (const auto& n : names) used.insert(n);
    return names;
  };
  // The declared unit against the header's suffix.
  auto resolve = [&](const char* flag, const auto& declared, const std::string& suffix, auto parse, auto fallback) {
    if (suffix.empty()) return declared.value_or(fallback);
    const auto from_header = parse(suffix);
    if (declared && *declared != from_header)
      throw std::runtime_error(
          fmt::format("{}: {} {} contradicts the header's unit suffix \"_{}\"", at_header, flag, unit_name(*declared), suffix));
    return from_header;
  };
  if (t.rows() == 0) throw std::runtime_error(fmt::format("{}:{}: no data rows after the header", file, t.header_line()));

  std::string tsfx;
  const std::string tcol = find("t", {"s", "ms", "us", "ns"}, tsfx);
  TimeUnit tu = o.time_unit.value_or(TimeUnit::s);
  if (!tsfx.empty()) {
    const TimeUnit h = parse_time_unit(tsfx);
    if (o.time_unit && *o.time_unit != h)
      throw std::runtime_error(fmt::format("{}: --time-unit contradicts the header's time column \"{}\"", at_header, tcol));
    tu = h;
  }
  const bool has_time = !tcol.empty() || o.fs_hz <= 0.0;
  if (has_time) {
    s.t_s = t.numeric(tcol.empty() ? "t" : tcol);  // throws "missing column "t"" when absent
    used.insert(tcol);
  } else {
    s.t_s.resize(t.rows());
    for (std::size_t k = 0; k < t.rows(); ++k) s.t_s[k] = static_cast<double>(k) / o.fs_hz;
  }
  std::string gu, au, mu;
  const auto gcols = triad_columns("gyr", {"rad_s", "dps", "counts"}, o.need_gyr, gu);
  const auto acols = triad_columns("acc", {"m_s2", "g", "counts"}, o.need_acc, au);
  const auto mcols = triad_columns("mag", {"ut", "gauss", "nt", "counts"}, o.need_mag, mu);
  out.gyr_unit = resolve("--gyr-unit", o.gyr_unit, gu, parse_gyr_unit, GyrUnit::rad_s);
  out.acc_unit = resolve("--acc-unit", o.acc_unit, au, parse_acc_unit, AccUnit::m_s2);
  out.mag_unit = resolve("--mag-unit", o.mag_unit, mu, parse_mag_unit, MagUnit::ut);
  set_units(out);
  auto read_triad = [&](const std::array<std::string, 3>& c, double f) {
    return triad(t.numeric(c[0]), t.numeric(c[1]), t.numeric(c[2]), f);
  };
  if ((out.has_gyr = !gcols[0].empty())) s.gyr_b = read_triad(gcols, gyr_factor(out.gyr_unit));
  if ((out.has_acc = !acols[0].empty())) s.acc_b = read_triad(acols, acc_factor(out.acc_unit, o.gravity_m_s2));
  if ((s.has_mag = !mcols[0].empty())) s.mag_b = read_triad(mcols, mag_factor(out.mag_unit));
  std::string none;
  if (const std::string c = find("temp_c", {}, none); !c.empty()) {
    s.temp_c = t.numeric(c);
    used.insert(c);
  }
  if (const std::string c = find("label", {}, none); !c.empty()) {
    s.label = t.text(c);
    used.insert(c);
  }
  std::string ignored;
  for (const auto& h : t.header())
    if (used.count(h) == 0) {
      if (!ignored.empty()) ignored += ", ";
      ignored += h;
      out.other_names.push_back(h);
      out.other.push_back(t.text(h));
    }
  if (!ignored.empty()) out.warnings.push_back(fmt::format("{}: ignored columns: {}", at_header, ignored));
  finish(out, o, file, has_time, tu, [&t](std::size_t k) { return t.where(k); });
  return out;
}

}  // namespace

LoadedRecording read_generic_csv(const std::filesystem::path& path, const RecordingOptions& o) {
  return recording_from_table(CsvTable::read(path, csv_options(o)), o);
}

LoadedRecording parse_generic_csv(std::string_view text, const std::string& file_name, const RecordingOptions& o) {
  return recording_from_table(CsvTable::parse(text, file_name, csv_options(o)), o);
}

LoadedRecording read_generic_mat(const std::filesystem::path& path, const RecordingOptions& o) {
  const MatFile mf(path);
  const std::string& file = mf.path();
  LoadedRecording out;
  ImuSeries& s = out.series;
  out.gyr_unit = o.gyr_unit.value_or(GyrUnit::rad_s);
  out.acc_unit = o.acc_unit.value_or(AccUnit::m_s2);
  out.mag_unit = o.mag_unit.value_or(MagUnit::ut);
  set_units(out);
  for (const auto& [role, v] : o.mat_vars)
    if (kMatRoles.count(role) == 0) throw std::invalid_argument(fmt::format("{}: unknown mat variable role \"{}\"", file, role));

  // The variable for a role: explicit, or the first usual name present.
  auto pick = [&](const std::string& role, std::initializer_list<const char*> usual) -> std::string {
    if (auto it = o.mat_vars.find(role); it != o.mat_vars.end()) return it->second;
    for (const char* n : usual)
      if (mf.has(n)) return n;
    return {};
  };
  auto names_hint = [&]() {
    std::string known;
    for (const auto& n : mf.variables()) {
      if (!known.empty()) known += ", ";
      known += n;
    }
    return known;
  };
  auto load_triad = [&](const std::string& role, const std::string& spec, double f) {
    const VarSel sel = parse_sel(role, spec);
    std::vector<Vec3> v;
    if (sel.ranged) {
      const MatMatrix m = mf.matrix(sel.name);
      if (sel.first + 3 > m.cols)
        throw std::runtime_error(fmt::format("{}: variable \"{}\" has shape {}x{}: columns {}..{} do not exist", file,
                                             sel.name, m.rows, m.cols, sel.first + 1, sel.first + 3));
      v.resize(m.rows);
      for (std::size_t r = 0; r < m.rows; ++r) v[r] = Vec3(m(r, sel.first), m(r, sel.first + 1), m(r, sel.first + 2)) * f;
    } else {
      const MatMatrix m = mf.matrix_cols(sel.name, 3);
      v.resize(m.rows);
      for (std::size_t r = 0; r < m.rows; ++r) v[r] = Vec3(m(r, 0), m(r, 1), m(r, 2)) * f;
    }
    return v;
  };
  auto triad_role = [&](const std::string& role, std::initializer_list<const char*> usual, bool needed, double f,
                        std::vector<Vec3>& dst) {
    const std::string v = pick(role, usual);
    if (v.empty()) {
      if (needed)
        throw std::runtime_error(fmt::format("{}: no {} variable (give --mat-vars {}=NAME; the file has: {})", file, role, role, names_hint()));
      return false;
    }
    dst = load_triad(role, v, f);
    return true;
  };
  out.has_gyr = triad_role("gyr", {"gyr", "imu_gyr", "gyro"}, o.need_gyr, gyr_factor(out.gyr_unit), s.gyr_b);
  out.has_acc = triad_role("acc", {"acc", "imu_acc", "accel"}, o.need_acc, acc_factor(out.acc_unit, o.gravity_m_s2), s.acc_b);
  s.has_mag = triad_role("mag", {"mag", "imu_mag"}, o.need_mag, mag_factor(out.mag_unit), s.mag_b);
  std::size_t n = 0;
  for (const auto* v : {&s.gyr_b, &s.acc_b, &s.mag_b}) {
    if (v->empty()) continue;
    if (n != 0 && v->size() != n)
      throw std::runtime_error(fmt::format("{}: the triad variables have different lengths ({} and {} samples)", file, n, v->size()));
    n = v->size();
  }
  if (n == 0) throw std::runtime_error(fmt::format("{}: no sensor samples found (the file has: {})", file, names_hint()));
  const std::string tv = pick("t", {"t", "ts", "time"});
  if (!tv.empty()) {
    s.t_s = mf.vector(tv);
    if (s.t_s.size() != n)
      throw std::runtime_error(fmt::format("{}: time variable \"{}\" has {} samples, the sensors {}", file, tv, s.t_s.size(), n));
  } else if (o.fs_hz > 0.0) {
    s.t_s.resize(n);
    for (std::size_t k = 0; k < n; ++k) s.t_s[k] = static_cast<double>(k) / o.fs_hz;
  } else {
    throw std::runtime_error(fmt::format("{}: no time variable (t, ts, time) and no --fs given", file));
  }
  const std::string temp = pick("temp", {"temp_c"});
  if (!temp.empty()) {
    s.temp_c = mf.vector(temp);
    if (s.temp_c.size() != n)
      throw std::runtime_error(fmt::format("{}: temperature variable \"{}\" has {} samples, the sensors {}", file, temp, s.temp_c.size(), n));
  }
  finish(out, o, file, !tv.empty(), o.time_unit.value_or(TimeUnit::s),
         [&](std::size_t k) { return fmt::format("{}: sample {} (1-based)", file, k + 1); });
  return out;
}

}  // namespace imubench::datasets
