#include "experiments/datasets/wagyromag_rig.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "algorithms/core/conventions.hpp"
#include "experiments/datasets/csv_reader.hpp"
#include "experiments/datasets/dataset_util.hpp"
#include "experiments/datasets/reference_rules.hpp"

namespace imubench::datasets {
namespace {

constexpr const char* kDir = "wagyromag-rig";

// A calibration.json entry as n numbers (row-major; [[a,b,c]] and [[a],[b],[c]] both flatten).
std::vector<double> flat(const nlohmann::json& j, const std::string& key, std::size_t n, const std::string& file) {
  if (!j.contains(key)) throw std::runtime_error(fmt::format("{}: missing entry \"{}\"", file, key));
  std::vector<double> out;
  auto walk = [&](const auto& self, const nlohmann::json& v) -> void {
    if (v.is_array()) {
      for (const auto& e : v) self(self, e);
    } else if (v.is_number()) {
      out.push_back(v.get<double>());
    } else {
      throw std::runtime_error(fmt::format("{}: entry \"{}\" holds a non-number", file, key));
    }
  };
  walk(walk, j.at(key));
  if (out.size() != n) throw std::runtime_error(fmt::format("{}: entry \"{}\" has {} numbers, expected {}", file, key, out.size(), n));
  return out;
}

Mat3 mat3(const std::vector<double>& v) {
  Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = v[static_cast<std::size_t>(3 * r + c)];
  return m;
}
Vec3 vec3(const std::vector<double>& v) { return Vec3(v[0], v[1], v[2]); }

SensorModel model(const Mat3& A, const Vec3& b, const char* unit_out, const std::string& file, const char* what) {
  if (!A.allFinite() || !b.allFinite() || std::abs(A.determinant()) < 1e-300)
    throw std::runtime_error(fmt::format("{}: the {} calibration matrix is singular or not finite", file, what));
  SensorModel m;
  m.A = A;
  m.b = b;
  m.unit_in = "counts";
  m.unit_out = unit_out;
  m.valid = true;
  return m;
}

class RigDataset final : public Dataset {
 public:
  RigDataset(bool raw, RigFirstRow first_row) : raw_(raw), first_row_(first_row) {}
  std::string name() const override {
    return raw_ ? "wagyromag_rig_raw" : first_row_ == RigFirstRow::drop ? "wagyromag_rig_inmed2014" : "wagyromag_rig";
  }
  std::vector<std::string> recordings() const override {
    return detail::list_stems(detail::dataset_dir(kDir), ".csv", "pitch_fast_slow_");
  }
  Recording load(const std::string& id) const override {
    detail::require_id(name(), recordings(), id);
    const auto dir = detail::dataset_dir(kDir);
    return load_wagyromag_file({dir / (id + ".csv"), dir / "calibration.json", dir / "angle_lut.csv"}, id, raw_, first_row_);
  }

 private:
  bool raw_;
  RigFirstRow first_row_;
};

}  // namespace

WagyromagCalibration wagyromag_calibration(const std::filesystem::path& json_path) {
  const auto j = detail::read_json(json_path);
  const std::string file = json_path.string();
  WagyromagCalibration c;
  c.acc = model(mat3(flat(j, "Ka", 9, file)) * mat3(flat(j, "Ra", 9, file)), vec3(flat(j, "ba", 3, file)), "m_s2", file, "accelerometer");
  c.gyr = model(mat3(flat(j, "Kg", 9, file)) * mat3(flat(j, "Rg", 9, file)), vec3(flat(j, "bg", 3, file)), "dps", file, "gyroscope");
  c.mag = model(mat3(flat(j, "S", 9, file)) * mat3(flat(j, "T", 9, file)), vec3(flat(j, "b", 3, file)), "gauss", file, "magnetometer");
  return c;
}

WagyromagCalibration wagyromag_calibration() { return wagyromag_calibration(detail::dataset_dir(kDir) / "calibration.json"); }

AngleLut::AngleLut(const std::filesystem::path& csv_path) {
  const auto t = CsvTable::read(detail::require_file(csv_path));
  raw_ = t.numeric("raw");
  deg_ = t.numeric("angle_deg");
  if (raw_.size() < 2) throw std::runtime_error(fmt::format("{}: the angle table needs at least 2 rows", t.file()));
  for (std::size_t k = 1; k < raw_.size(); ++k)
    if (!(raw_[k] > raw_[k - 1]))
      throw std::runtime_error(fmt::format("{}: raw values must increase (raw = {} after {})", t.where(k), raw_[k], raw_[k - 1]));
}

double AngleLut::operator()(double raw) const {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(raw >= raw_.front()) || !(raw <= raw_.back()) || raw == 0.0) return nan;
  // The table is dense (every integer raw), so a direct index is the common case.
  auto it = std::lower_bound(raw_.begin(), raw_.end(), raw);
  const std::size_t i = static_cast<std::size_t>(it - raw_.begin());
  if (raw_[i] == raw) return deg_[i];
  const double w = (raw - raw_[i - 1]) / (raw_[i] - raw_[i - 1]);
  return deg_[i - 1] + w * (deg_[i] - deg_[i - 1]);
}

Recording load_wagyromag_file(const RigFiles& files, const std::string& id, bool raw, RigFirstRow first_row) {
  CsvOptions o;
  o.delimiter = ';';
  o.skip_lines = 1;
  o.allow_trailing_delimiter = true;
  const auto t = CsvTable::read(detail::require_file(files.csv), o);
  const std::string& file = t.file();
  {
    // Line 1 is the device tag; another ';' file would parse but mean something else.
    std::ifstream in(files.csv);
    std::string first;
    std::getline(in, first);
    if (first.rfind("WAGYRO", 0) != 0)
      throw std::runtime_error(fmt::format("{}:1: expected the device line \"WAGYRO;10\", found \"{}\"", file, first.substr(0, 40)));
  }
  const std::size_t skip = first_row == RigFirstRow::drop ? 1 : 0;
  if (t.rows() <= skip)
    throw std::runtime_error(fmt::format("{}:{}: no data rows after the header{}", file, t.header_line(),
                                         skip ? " and the first data row (dropped as the INMED 2014 reader does)" : ""));
  const auto col = [&](const char* n) {
    auto v = t.numeric(n);
    v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(skip));
    return v;
  };
  const auto ax = col("Ax"), ay = col("Ay"), az = col("Az");
  const auto gx = col("Gx"), gy = col("Gy"), gz = col("Gz");
  const auto hx = col("Hx"), hy = col("Hy"), hz = col("Hz");
  const auto temp = col("Temp"), bat = col("AnBat"), angle_raw = col("Angle"), counter = col("Time");
  const std::size_t n = t.rows() - skip;

  Recording r;
  r.id = id;
  ImuSeries& s = r.series;
  s.fs_hz = kWagyromagFs;
  s.t_s = detail::uniform_times(n, kWagyromagFs);
  s.has_mag = true;
  s.source = (raw ? "wagyromag_rig_raw:" : "wagyromag_rig:") + id;
  s.acc_b.resize(n);
  s.gyr_b.resize(n);
  s.mag_b.resize(n);
  if (raw) {
    s.units.acc = s.units.gyr = s.units.mag = TriadUnits::counts;
    for (std::size_t k = 0; k < n; ++k) {
      s.acc_b[k] = Vec3(ax[k], ay[k], az[k]);
      s.gyr_b[k] = Vec3(gx[k], gy[k], gz[k]);
      s.mag_b[k] = Vec3(hx[k], hy[k], hz[k]);
    }
  } else {
    const auto cal = wagyromag_calibration(files.calibration_json);
    Vec3 w0 = Vec3::Zero();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3 a = cal.acc.invert(Vec3(ax[k], ay[k], az[k]));  // m/s²
      s.acc_b[k] = Vec3(a.z(), a.y(), a.x());                     // X and Z swapped to fit the rig
      const Vec3 w = cal.gyr.invert(Vec3(gx[k], gy[k], gz[k]));  // deg/s
      if (k == 0) w0 = w;                                         // every recording starts at rest
      const Vec3 wr = (w - w0) * kDegToRad;
      s.gyr_b[k] = Vec3(wr.x(), wr.y(), -wr.z());
      const Vec3 h = cal.mag.invert(Vec3(hx[k], hy[k], hz[k])) * kUtPerGauss;  // Gauss -> uT
      s.mag_b[k] = Vec3(h.x(), -h.y(), -h.z());
    }
  }

  // Packet counter 0..99: a step other than +1 mod 100 is a lost packet (kept, dt = 1/40).
  std::size_t lost = 0;
  for (std::size_t k = 1; k < n; ++k) {
    const long step = (static_cast<long>(counter[k]) - static_cast<long>(counter[k - 1]) + 100) % 100;
    if (step != 1) lost += step == 0 ? 1 : static_cast<std::size_t>(step - 1);
  }
  r.attributes["lost_packets"] = std::to_string(lost);
  r.attributes["file"] = file;
  r.attributes["first_data_row"] = skip ? "dropped (INMED 2014 reader)" : "kept";

  const AngleLut lut(files.angle_lut_csv);
  std::vector<double> angle_deg(n);
  std::size_t invalid = 0;
  for (std::size_t k = 0; k < n; ++k) {
    angle_deg[k] = lut(angle_raw[k]);
    if (std::isnan(angle_deg[k])) ++invalid;
  }
  r.attributes["invalid_reference_samples"] = std::to_string(invalid);
  const auto rate_deg_s = central_difference_rate(angle_deg, kWagyromagFs);
  const auto rms = centred_rms(rate_deg_s, 41);

  Truth truth;
  truth.earth.gravity_m_s2 = kWagyromagGravity;
  truth.angle_rad.resize(n);
  truth.angle_rate_rad_s.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    truth.angle_rad[k] = deg2rad(angle_deg[k]);
    truth.angle_rate_rad_s[k] = deg2rad(rate_deg_s[k]);
  }
  truth.intensity = above(rms, kRigIntenseRateDegS);
  truth.active = truth.intensity;  // the rig's rest/motion reference is the same smooth/intense split
  s.truth = std::move(truth);

  r.channels["angle_ref_deg"] = angle_deg;
  r.channels["angle_raw"] = angle_raw;
  r.channels["rate_ref_deg_s"] = rate_deg_s;
  r.channels["rate_rms_deg_s"] = rms;
  r.channels["temp_raw"] = temp;
  r.channels["battery_raw"] = bat;
  r.channels["packet_counter"] = counter;
  r.scalars["gravity_m_s2"] = kWagyromagGravity;
  r.scalars["rmse_skip_samples"] = 300;
  r.scalars["intense_threshold_deg_s"] = kRigIntenseRateDegS;
  return r;
}

std::unique_ptr<Dataset> make_wagyromag_rig_dataset(bool raw, RigFirstRow first_row) {
  return std::make_unique<RigDataset>(raw, first_row);
}

}  // namespace imubench::datasets
