#include <fmt/format.h>

#include <stdexcept>

#include "algorithms/core/conventions.hpp"
#include "experiments/datasets/calibration_sessions.hpp"
#include "experiments/datasets/dataset_util.hpp"
#include "experiments/datasets/mat_file.hpp"

namespace imubench::datasets {
namespace {

constexpr const char* kDir = "calibration/sunsided-sphere";

// A (t, x, y, z) buffer: N×4 with increasing t.
MatMatrix buffer(const MatFile& f, const std::string& var, std::size_t cols) {
  MatMatrix m = f.matrix_cols(var, cols, false);
  for (std::size_t k = 1; k < m.rows; ++k)
    if (!(m(k, 0) > m(k - 1, 0)))
      throw std::runtime_error(fmt::format("{}: variable \"{}\": time (column 1) does not increase at row {}", f.path(), var, k + 1));
  return m;
}

double mean_rate(const std::vector<double>& t) {
  return t.size() < 2 ? 0.0 : static_cast<double>(t.size() - 1) / (t.back() - t.front());
}

class SphereDataset final : public Dataset {
 public:
  std::string name() const override { return "sunsided_sphere"; }
  std::vector<std::string> recordings() const override { return {"hmc5883l", "mpu6050"}; }
  Recording load(const std::string& id) const override {
    detail::require_id(name(), recordings(), id);
    const auto dir = detail::dataset_dir(kDir);
    Recording r;
    r.id = id;
    ImuSeries& s = r.series;
    s.source = "sunsided_sphere:" + id;
    if (id == "hmc5883l") {
      const MatFile f(dir / "hmc5883l_compass.mat");
      const auto m = buffer(f, "compassBuffer", 4);
      s.t_s = m.column(0);
      s.mag_b = detail::rows3(m, 1, kUtPerGauss);  // Gauss -> uT
      s.has_mag = true;
      r.attributes["file"] = f.path();
    } else {
      const MatFile fa(dir / "mpu6050_accelerometer.mat");
      const MatFile fg(dir / "mpu6050_gyroscope.mat");
      const MatFile ft(dir / "mpu6050_temperature.mat");
      const auto a = buffer(fa, "accelBuffer", 4);
      const auto g = buffer(fg, "gyroBuffer", 4);
      const auto t = buffer(ft, "temperatureBuffer", 2);
      if (g.rows != a.rows || t.rows != a.rows)
        throw std::runtime_error(fmt::format("{}: accelBuffer has {} rows, gyroBuffer {}, temperatureBuffer {}", fa.path(), a.rows, g.rows, t.rows));
      for (std::size_t k = 0; k < a.rows; ++k)
        if (a(k, 0) != g(k, 0))
          throw std::runtime_error(fmt::format("{}: gyroBuffer time at row {} differs from the accelerometer's", fg.path(), k + 1));
      s.t_s = a.column(0);
      s.acc_b = detail::rows3(a, 1, kStandardGravity);  // g -> m/s²
      s.gyr_b = detail::rows3(g, 1, kDegToRad);          // deg/s -> rad/s
      s.temp_c = t.column(1);
      r.attributes["file"] = fa.path() + "," + fg.path() + "," + ft.path();
      r.scalars["gyr_saturation_rad_s"] = 250.0 * kDegToRad;
    }
    s.fs_hz = mean_rate(s.t_s);
    r.scalars["mean_rate_hz"] = s.fs_hz;
    return r;
  }
};

}  // namespace

std::unique_ptr<Dataset> make_sunsided_sphere_dataset() { return std::make_unique<SphereDataset>(); }

}  // namespace imubench::datasets
