#include "synth/synth_csv.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "synth/columns.hpp"

namespace imubench::synth {

namespace {

using nlohmann::json;

void put(std::string& s, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}
void put_field(std::string& s, const std::string& f) {
  if (f.find_first_of(",\"\r\n") == std::string::npos) {
    s += f;
    return;
  }
  s += '"';
  for (char c : f) {
    if (c == '"') s += '"';
    s += c;
  }
  s += '"';
}
// One typed value of a column: its sub-column suffixes, its text, and its parse.
const std::vector<const char*> kNoSuffix{""}, kAxes{"_x", "_y", "_z"}, kQuat{"_w", "_x", "_y", "_z"};
const std::vector<const char*>& suffixes(const std::vector<Vec3>&) { return kAxes; }
const std::vector<const char*>& suffixes(const std::vector<Quat>&) { return kQuat; }
template <class V>
const std::vector<const char*>& suffixes(const V&) {
  return kNoSuffix;
}

void put_number(std::string& s, double v) {
  s += ',';
  put(s, v);
}
void put_value(std::string& s, double v) { put_number(s, v); }
void put_value(std::string& s, std::uint8_t v) { put_number(s, v); }
void put_value(std::string& s, const Vec3& v) {
  for (int i = 0; i < 3; ++i) put_number(s, v[i]);
}
void put_value(std::string& s, const Quat& q) {
  for (double x : {q.w(), q.x(), q.y(), q.z()}) put_number(s, x);
}
void put_value(std::string& s, Activity a) {
  s += ',';
  s += activity_name(a);
}
void put_value(std::string& s, const std::string& f) {
  s += ',';
  put_field(s, f);
}

/// Whether a column is written for this series: mag with has_mag, angle columns when filled.
template <class V>
bool written(const ColumnInfo& c, const ImuSeries& s, const V& v) {
  if (std::string_view(c.name) == "mag") return s.has_mag;
  return c.presence != Presence::angle || !v.empty();
}

std::vector<std::string> header(const ImuSeries& s, bool sets) {
  std::vector<std::string> h;
  auto add = [&](const ColumnInfo& c, const auto& v) {
    if (written(c, s, v))
      for (const char* x : suffixes(v)) h.push_back(std::string(c.name) + x);
  };
  for_each_series_column(s, add);
  if (sets) h.push_back("set");
  for_each_truth_column(*s.truth, add);
  return h;
}

void write_rows(std::string& line, std::ostream& out, const ImuSeries& s, long set) {
  for (std::size_t k = 0; k < s.size(); ++k) {
    line.clear();
    auto cell = [&](const ColumnInfo& c, const auto& v) {
      if (!written(c, s, v)) return;
      if (!v.empty())
        put_value(line, v[k]);
      else
        line += ',';  // a series without labels: the label column is blank
    };
    for_each_series_column(s, cell);
    if (set >= 0) put_number(line, double(set));
    for_each_truth_column(*s.truth, cell);
    line.erase(0, 1);  // every value wrote its leading comma
    line += "\r\n";
    out << line;
  }
}

json mat(const Mat3& A) {
  json j = json::array();
  for (int i = 0; i < 3; ++i) j.push_back({A(i, 0), A(i, 1), A(i, 2)});
  return j;
}
json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Mat3 to_mat(const json& j) {
  Mat3 A;
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) A(i, c) = j.at(std::size_t(i)).at(std::size_t(c)).get<double>();
  return A;
}
Vec3 to_vec(const json& j) { return Vec3(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()); }
json model(const SensorModel& m) {
  return {{"A", mat(m.A)}, {"b", vec(m.b)}, {"unit_in", m.unit_in}, {"unit_out", m.unit_out}, {"valid", m.valid}};
}
SensorModel to_model(const json& j) {
  SensorModel m;
  m.A = to_mat(j.at("A"));
  m.b = to_vec(j.at("b"));
  m.unit_in = j.at("unit_in").get<std::string>();
  m.unit_out = j.at("unit_out").get<std::string>();
  m.valid = j.at("valid").get<bool>();
  return m;
}
const char* units_name(TriadUnits u) { return u == TriadUnits::counts ? "counts" : "si"; }

json truth_json(const ImuSeries& s) {
  const Truth& T = *s.truth;
  json segs = json::array(), poses = json::array(), turns = json::array();
  for (const auto& g : T.segments) segs.push_back({{"start", g.start}, {"end", g.end}, {"activity", activity_name(g.activity)}});
  for (const auto& p : T.poses)
    poses.push_back({{"start", p.start}, {"end", p.end}, {"q_eb", {p.q_eb.w(), p.q_eb.x(), p.q_eb.y(), p.q_eb.z()}},
                     {"g_b", vec(p.g_b)}, {"m_b", vec(p.m_b)}, {"label", p.label}});
  for (const auto& t : T.turns)
    turns.push_back({{"start", t.start}, {"end", t.end}, {"axis_b", vec(t.axis_b)}, {"angle_rad", t.angle_rad},
                     {"told_rad", t.told_rad}, {"label", t.label}});
  return {{"data_seed", std::to_string(T.data_seed)},
          {"samples", s.size()},
          {"models", {{"acc", model(T.acc)}, {"gyr", model(T.gyr)}, {"mag", model(T.mag)}}},
          {"iron", {{"soft_w", mat(T.iron.soft_w)}, {"hard_h_ut", vec(T.iron.hard_h_ut)}}},
          {"earth",
           {{"gravity_m_s2", T.earth.gravity_m_s2},
            {"mag_field_ut", T.earth.mag_field_ut},
            {"mag_dip_rad", T.earth.mag_dip_rad},
            {"mag_declination_rad", T.earth.mag_declination_rad}}},
          {"segments", segs},
          {"poses", poses},
          {"turns", turns}};
}

Activity activity_from(const std::string& s) {
  for (int i = 0; i <= int(Activity::turn); ++i)
    if (s == activity_name(Activity(i))) return Activity(i);
  throw std::runtime_error("unknown activity \"" + s + "\"");
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          q = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"') {
      q = true;
    } else if (c == ',') {
      out.push_back(std::move(cur));
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(std::move(cur));
  return out;
}

double parse_double(const std::string& s) {
  double v = 0.0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) throw std::runtime_error("bad number \"" + s + "\"");
  return v;
}

void get_value(const std::vector<std::string>& v, std::size_t c, double& x) { x = parse_double(v[c]); }
void get_value(const std::vector<std::string>& v, std::size_t c, std::uint8_t& x) { x = std::uint8_t(parse_double(v[c])); }
void get_value(const std::vector<std::string>& v, std::size_t c, Vec3& x) {
  for (int i = 0; i < 3; ++i) x[i] = parse_double(v[c + std::size_t(i)]);
}
void get_value(const std::vector<std::string>& v, std::size_t c, Quat& q) {
  q = Quat(parse_double(v[c]), parse_double(v[c + 1]), parse_double(v[c + 2]), parse_double(v[c + 3]));
}
void get_value(const std::vector<std::string>& v, std::size_t c, Activity& a) { a = activity_from(v[c]); }
void get_value(const std::vector<std::string>& v, std::size_t c, std::string& x) { x = v[c]; }

}  // namespace

void write_synth_csv(std::ostream& out, const SynthResult& r) {
  const bool sets = !r.sets.empty();
  const ImuSeries& first = sets ? r.sets.front() : r.series;
  std::string line;
  const auto h = header(first, sets);
  for (std::size_t i = 0; i < h.size(); ++i) line += (i ? "," : "") + h[i];
  line += "\r\n";
  out << line;
  if (sets)
    for (std::size_t k = 0; k < r.sets.size(); ++k) write_rows(line, out, r.sets[k], long(k));
  else
    write_rows(line, out, r.series, -1);
}

std::string hash_resolved(const toml::table& resolved) {
  std::ostringstream os;
  os << resolved;
  const std::string s = os.str();
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void write_synth_sidecar(std::ostream& out, const SynthResult& r, const Scenario& scenario, std::uint64_t trial_seed,
                         std::uint64_t cell_seed) {
  const ImuSeries& s = r.sets.empty() ? r.series : r.sets.front();
  json sets = json::array();
  if (r.sets.empty()) sets.push_back(truth_json(r.series));
  for (const auto& x : r.sets) sets.push_back(truth_json(x));
  json j = {{"scenario", scenario.name()},
            {"preset", scenario.preset()},
            {"source", s.source},
            {"fs_hz", s.fs_hz},
            {"units", {{"acc", units_name(s.units.acc)}, {"gyr", units_name(s.units.gyr)}, {"mag", units_name(s.units.mag)}}},
            {"has_mag", s.has_mag},
            {"trial_seed", std::to_string(trial_seed)},
            {"cell_seed", std::to_string(cell_seed)},
            {"config_hash", hash_resolved(scenario.resolved())},
            {"generator", "imubench synth (RECONSTRUCTION, docs/synth.md)"},
            {"sets", sets}};
  out << j.dump(1) << "\n";
}

std::vector<ImuSeries> read_synth_csv_sets(const std::string& csv_path) {
  std::filesystem::path jp(csv_path);
  jp.replace_extension(".json");
  std::ifstream jf(jp);
  if (!jf) throw std::runtime_error(jp.string() + ": cannot open the sidecar");
  const json J = json::parse(jf);
  std::ifstream f(csv_path);
  if (!f) throw std::runtime_error(csv_path + ": cannot open");
  std::string line;
  std::getline(f, line);
  const auto cols = split_csv(line);
  std::map<std::string, std::size_t> idx;
  for (std::size_t i = 0; i < cols.size(); ++i) idx[cols[i]] = i;
  auto col = [&](const std::string& n) {
    auto it = idx.find(n);
    if (it == idx.end()) throw std::runtime_error(csv_path + ": missing column " + n);
    return it->second;
  };
  const bool has_set = idx.count("set") > 0, has_mag = idx.count("mag_x") > 0;
  const auto& jsets = J.at("sets");
  std::vector<ImuSeries> out(jsets.size());
  auto units = [](const std::string& u) { return u == "counts" ? TriadUnits::counts : TriadUnits::si; };
  for (std::size_t k = 0; k < out.size(); ++k) {
    ImuSeries& s = out[k];
    const json& js = jsets[k];
    s.fs_hz = J.at("fs_hz").get<double>();
    s.units.acc = units(J.at("units").at("acc"));
    s.units.gyr = units(J.at("units").at("gyr"));
    s.units.mag = units(J.at("units").at("mag"));
    s.has_mag = has_mag;
    s.source = J.at("source").get<std::string>();
    Truth& T = s.truth.emplace();
    T.data_seed = std::stoull(js.at("data_seed").get<std::string>());
    T.acc = to_model(js.at("models").at("acc"));
    T.gyr = to_model(js.at("models").at("gyr"));
    T.mag = to_model(js.at("models").at("mag"));
    T.iron.soft_w = to_mat(js.at("iron").at("soft_w"));
    T.iron.hard_h_ut = to_vec(js.at("iron").at("hard_h_ut"));
    const json& e = js.at("earth");
    T.earth.gravity_m_s2 = e.at("gravity_m_s2");
    T.earth.mag_field_ut = e.at("mag_field_ut");
    T.earth.mag_dip_rad = e.at("mag_dip_rad");
    T.earth.mag_declination_rad = e.at("mag_declination_rad");
    for (const auto& g : js.at("segments"))
      T.segments.push_back(Segment{g.at("start"), g.at("end"), activity_from(g.at("activity"))});
    for (const auto& p : js.at("poses")) {
      Pose x;
      x.start = p.at("start");
      x.end = p.at("end");
      x.q_eb = Quat(p.at("q_eb")[0], p.at("q_eb")[1], p.at("q_eb")[2], p.at("q_eb")[3]);
      x.g_b = to_vec(p.at("g_b"));
      x.m_b = to_vec(p.at("m_b"));
      x.label = p.at("label");
      T.poses.push_back(x);
    }
    for (const auto& t : js.at("turns")) {
      Turn x;
      x.start = t.at("start");
      x.end = t.at("end");
      x.axis_b = to_vec(t.at("axis_b"));
      x.angle_rad = t.at("angle_rad");
      x.told_rad = t.at("told_rad");
      x.label = t.at("label");
      T.turns.push_back(x);
    }
  }
  // Where each column starts in the header, in visiting order (npos: an optional column left out).
  constexpr std::size_t npos = std::size_t(-1);
  std::vector<std::size_t> at;
  ImuSeries probe;
  for_each_column(probe, probe.truth.emplace(), [&](const ColumnInfo& c, const auto& v) {
    const std::string first = std::string(c.name) + suffixes(v)[0];
    const bool optional = c.presence == Presence::angle || std::string_view(c.name) == "mag";
    at.push_back(optional && !idx.count(first) ? npos : col(first));
  });
  while (std::getline(f, line)) {
    if (line.empty() || line == "\r") continue;
    const auto v = split_csv(line);
    if (v.size() != cols.size()) throw std::runtime_error(csv_path + ": row with " + std::to_string(v.size()) + " fields");
    const std::size_t set = has_set ? std::size_t(parse_double(v[col("set")])) : 0;
    if (set >= out.size()) throw std::runtime_error(csv_path + ": set index out of range");
    std::size_t i = 0;
    for_each_column(out[set], *out[set].truth, [&](const ColumnInfo&, auto& column) {
      const std::size_t c = at[i++];
      if (c == npos) return;
      typename std::decay_t<decltype(column)>::value_type x;
      get_value(v, c, x);
      column.push_back(std::move(x));
    });
  }
  // Calibration sessions carry a label column for every sample; others have none.
  bool any_label = has_set;
  for (const ImuSeries& s : out)
    for (const std::string& l : s.label) any_label = any_label || !l.empty();
  if (!any_label)
    for (ImuSeries& s : out) s.label.clear();
  return out;
}

ImuSeries read_synth_csv(const std::string& csv_path) {
  auto sets = read_synth_csv_sets(csv_path);
  if (sets.empty()) throw std::runtime_error(csv_path + ": no set");
  return std::move(sets.front());
}

}  // namespace imubench::synth
