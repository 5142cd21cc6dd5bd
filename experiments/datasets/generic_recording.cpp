#include "experiments/datasets/generic_recording.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "experiments/datasets/csv_reader.hpp"
#include "experiments/datasets/mat_file.hpp"

namespace imubench::datasets {
namespace {

const std::set<std::string> kMatRoles = {"gyr", "acc", "mag", "t", "temp"};

double gyr_factor(GyrUnit u) { return u == GyrUnit::dps ? kDegToRad : 1.0; }
double acc_factor(AccUnit u, double g) { return u == AccUnit::g ? g : 1.0; }
double mag_factor(MagUnit u) {
  switch (u) {
    case MagUnit::gauss: return kUtPerGauss;
    case MagUnit::nt: return 1e-3;
    default: return 1.0;
  }
}

void set_units(ImuSeries& s, const RecordingOptions& o) {
  s.units.gyr = o.gyr_unit == GyrUnit::counts ? TriadUnits::counts : TriadUnits::si;
  s.units.acc = o.acc_unit == AccUnit::counts ? TriadUnits::counts : TriadUnits::si;
  s.units.mag = o.mag_unit == MagUnit::counts ? TriadUnits::counts : TriadUnits::si;
}

std::vector<Vec3> triad(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z, double f) {
  std::vector<Vec3> out(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) out[k] = Vec3(x[k], y[k], z[k]) * f;
  return out;
}

double median_dt(const std::vector<double>& t) {
  std::vector<double> d;
  d.reserve(t.size());
  for (std::size_t k = 1; k < t.size(); ++k) d.push_back(t[k] - t[k - 1]);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// Shared tail: times, nominal rate, non-finite check.
void finish(LoadedRecording& out, const RecordingOptions& o, const std::string& file) {
  ImuSeries& s = out.series;
  if (s.t_s.size() >= 2) {
    if (o.fs_hz > 0.0) {
      s.fs_hz = o.fs_hz;
    } else {
      const double dt = median_dt(s.t_s);
      if (!(dt > 0.0)) throw std::runtime_error(file + ": cannot estimate the sampling rate from the times (median step not positive)");
      s.fs_hz = 1.0 / dt;
      out.warnings.push_back(fmt::format("{}: sampling rate estimated from the times: {:.6g} Hz (median step)", file, s.fs_hz));
    }
  } else if (o.fs_hz > 0.0) {
    s.fs_hz = o.fs_hz;
  }
  std::size_t bad = 0;
  auto count = [&bad](const std::vector<Vec3>& v) {
    for (const auto& x : v)
      if (!x.allFinite()) ++bad;
  };
  count(s.gyr_b);
  count(s.acc_b);
  count(s.mag_b);
  if (bad > 0) out.warnings.push_back(fmt::format("{}: {} triad samples contain non-finite values", file, bad));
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

}  // namespace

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

std::map<std::string, std::string> parse_mat_vars(const std::string& spec) {
  std::map<std::string, std::string> out;
  std::size_t i = 0;
  while (i <= spec.size()) {
    // Commas inside [a:b] do not occur, so a plain split is enough.
    const auto j = std::min(spec.find(',', i), spec.size());
    const std::string item = spec.substr(i, j - i);
    if (!item.empty()) {
      const auto eq = item.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
        throw std::invalid_argument("--mat-vars item \"" + item + "\": expected ROLE=VARIABLE");
      const std::string role = item.substr(0, eq);
      if (kMatRoles.count(role) == 0)
        throw std::invalid_argument("--mat-vars: unknown role \"" + role + "\" (known: gyr, acc, mag, t, temp)");
      if (out.count(role) != 0) throw std::invalid_argument("--mat-vars: role \"" + role + "\" given twice");
      out[role] = item.substr(eq + 1);
    }
    i = j + 1;
  }
  return out;
}

LoadedRecording read_recording(const std::filesystem::path& path, const RecordingOptions& options) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".mat" ? read_generic_mat(path, options) : read_generic_csv(path, options);
}

LoadedRecording read_generic_csv(const std::filesystem::path& path, const RecordingOptions& o) {
  CsvOptions co;
  co.delimiter = o.delimiter;
  const CsvTable t = CsvTable::read(path, co);
  const std::string& file = t.file();
  LoadedRecording out;
  ImuSeries& s = out.series;
  set_units(s, o);
  std::set<std::string> used;
  auto has_triad = [&](const std::string& p, bool needed) {
    const bool any = t.has_column(p + "_x") || t.has_column(p + "_y") || t.has_column(p + "_z");
    if (!any && !needed) return false;
    for (const char* ax : {"_x", "_y", "_z"}) t.column_index(p + ax);  // throws "missing column"
    return true;
  };
  auto read_triad = [&](const std::string& p, double f) {
    for (const char* ax : {"_x", "_y", "_z"}) used.insert(p + ax);
    return triad(t.numeric(p + "_x"), t.numeric(p + "_y"), t.numeric(p + "_z"), f);
  };
  if (t.rows() == 0) throw std::runtime_error(fmt::format("{}:{}: no data rows after the header", file, t.header_line()));
  if (t.has_column("t") || o.fs_hz <= 0.0) {
    s.t_s = t.numeric("t");
    used.insert("t");
    for (std::size_t k = 1; k < s.t_s.size(); ++k)
      if (!(s.t_s[k] > s.t_s[k - 1]))
        throw std::runtime_error(fmt::format("{}: time t = {} does not increase (previous row t = {})", t.where(k), s.t_s[k], s.t_s[k - 1]));
    for (std::size_t k = 0; k < s.t_s.size(); ++k)
      if (!std::isfinite(s.t_s[k])) throw std::runtime_error(fmt::format("{}: time t is not finite", t.where(k)));
  } else {
    s.t_s.resize(t.rows());
    for (std::size_t k = 0; k < t.rows(); ++k) s.t_s[k] = static_cast<double>(k) / o.fs_hz;
  }
  if ((out.has_gyr = has_triad("gyr", o.need_gyr))) s.gyr_b = read_triad("gyr", gyr_factor(o.gyr_unit));
  if ((out.has_acc = has_triad("acc", o.need_acc))) s.acc_b = read_triad("acc", acc_factor(o.acc_unit, o.gravity_m_s2));
  if ((s.has_mag = has_triad("mag", o.need_mag))) s.mag_b = read_triad("mag", mag_factor(o.mag_unit));
  if (t.has_column("temp_c")) {
    s.temp_c = t.numeric("temp_c");
    used.insert("temp_c");
  }
  if (t.has_column("label")) {
    s.label = t.text("label");
    used.insert("label");
  }
  std::string ignored;
  for (const auto& h : t.header())
    if (used.count(h) == 0) {
      if (!ignored.empty()) ignored += ", ";
      ignored += h;
    }
  if (!ignored.empty()) out.warnings.push_back(fmt::format("{}:{}: ignored columns: {}", file, t.header_line(), ignored));
  finish(out, o, file);
  return out;
}

LoadedRecording read_generic_mat(const std::filesystem::path& path, const RecordingOptions& o) {
  const MatFile mf(path);
  const std::string& file = mf.path();
  LoadedRecording out;
  ImuSeries& s = out.series;
  set_units(s, o);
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
  out.has_gyr = triad_role("gyr", {"gyr", "imu_gyr", "gyro"}, o.need_gyr, gyr_factor(o.gyr_unit), s.gyr_b);
  out.has_acc = triad_role("acc", {"acc", "imu_acc", "accel"}, o.need_acc, acc_factor(o.acc_unit, o.gravity_m_s2), s.acc_b);
  s.has_mag = triad_role("mag", {"mag", "imu_mag"}, o.need_mag, mag_factor(o.mag_unit), s.mag_b);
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
    for (std::size_t k = 1; k < n; ++k)
      if (!(s.t_s[k] > s.t_s[k - 1]))
        throw std::runtime_error(fmt::format("{}: time variable \"{}\" does not increase at sample {} (1-based)", file, tv, k + 1));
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
  finish(out, o, file);
  return out;
}

}  // namespace imubench::datasets
