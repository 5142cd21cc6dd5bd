#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "experiments/datasets/calibration_sessions.hpp"
#include "experiments/datasets/csv_reader.hpp"
#include "experiments/datasets/dataset_util.hpp"

namespace imubench::datasets {
namespace {

constexpr const char* kDir = "calibration/imu_tk-xsens";

CsvTable read_txt(const std::filesystem::path& p) {
  CsvOptions o;
  o.whitespace = true;
  o.has_header = false;
  o.column_names = {"t", "x", "y", "z"};
  return CsvTable::read(detail::require_file(p), o);
}

class XsensDataset final : public Dataset {
 public:
  std::string name() const override { return "imu_tk_xsens"; }
  std::vector<std::string> recordings() const override { return {"xsens"}; }
  Recording load(const std::string& id) const override {
    detail::require_id(name(), recordings(), id);
    const auto dir = detail::dataset_dir(kDir);
    const auto acc = read_txt(dir / "xsens_acc.txt");
    const auto gyr = read_txt(dir / "xsens_gyro.txt");
    if (acc.rows() != gyr.rows())
      throw std::runtime_error(fmt::format("{}: {} rows, but {} has {}", gyr.file(), gyr.rows(), acc.file(), acc.rows()));
    const auto ta = acc.numeric("t"), tg = gyr.numeric("t");
    for (std::size_t k = 0; k < ta.size(); ++k) {
      if (std::abs(ta[k] - tg[k]) > 1e-9)
        throw std::runtime_error(fmt::format("{}: time {} differs from the accelerometer's {} ({})", gyr.where(k), tg[k], ta[k], acc.where(k)));
      if (k > 0 && !(ta[k] > ta[k - 1])) throw std::runtime_error(acc.where(k) + ": time does not increase");
    }
    Recording r;
    r.id = id;
    ImuSeries& s = r.series;
    s.fs_hz = 100.0;
    s.units.acc = s.units.gyr = TriadUnits::counts;
    s.t_s = ta;
    const auto ax = acc.numeric("x"), ay = acc.numeric("y"), az = acc.numeric("z");
    const auto gx = gyr.numeric("x"), gy = gyr.numeric("y"), gz = gyr.numeric("z");
    s.acc_b.resize(ta.size());
    s.gyr_b.resize(ta.size());
    for (std::size_t k = 0; k < ta.size(); ++k) {
      s.acc_b[k] = Vec3(ax[k], ay[k], az[k]);
      s.gyr_b[k] = Vec3(gx[k], gy[k], gz[k]);
    }
    s.source = "imu_tk_xsens:" + id;
    r.attributes["file"] = acc.file() + "," + gyr.file();
    return r;
  }
};

}  // namespace

std::unique_ptr<Dataset> make_imu_tk_xsens_dataset() { return std::make_unique<XsensDataset>(); }

}  // namespace imubench::datasets
