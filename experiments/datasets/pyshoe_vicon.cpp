#include "experiments/datasets/pyshoe_vicon.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "experiments/datasets/dataset_util.hpp"
#include "experiments/datasets/mat_file.hpp"
#include "experiments/datasets/reference_rules.hpp"

namespace imubench::datasets {
namespace {

constexpr const char* kDir = "pyshoe-vicon";
constexpr const char* kDetectors[] = {"shoe", "ared", "amvd", "mbgtd", "vicon"};

class PyshoeDataset final : public Dataset {
 public:
  std::string name() const override { return "pyshoe_vicon"; }
  std::vector<std::string> recordings() const override { return detail::list_stems(detail::dataset_dir(kDir), ".mat"); }
  Recording load(const std::string& id) const override {
    detail::require_id(name(), recordings(), id);
    return load_pyshoe_file(detail::dataset_dir(kDir) / (id + ".mat"), id);
  }
};

}  // namespace

Recording load_pyshoe_file(const std::filesystem::path& mat_path, const std::string& id) {
  const MatFile f(mat_path);
  const std::string& file = f.path();
  const auto imu = f.matrix_cols("imu", 6, false);
  const auto ts = f.vector("ts");
  const auto gt = f.matrix_cols("gt", 3, false);
  const std::size_t n = imu.rows;
  if (ts.size() != n || gt.rows != n)
    throw std::runtime_error(fmt::format("{}: imu, ts and gt differ in length ({}, {}, {})", file, n, ts.size(), gt.rows));
  for (std::size_t k = 1; k < n; ++k)
    if (!(ts[k] > ts[k - 1])) throw std::runtime_error(fmt::format("{}: ts does not increase at sample {} (1-based)", file, k + 1));

  Recording r;
  r.id = id;
  ImuSeries& s = r.series;
  s.fs_hz = kPyshoeFs;
  s.t_s = ts;
  s.acc_b = detail::rows3(imu, 0);
  s.gyr_b = detail::rows3(imu, 3);
  s.source = "pyshoe_vicon:" + id;
  const auto pos = detail::rows3(gt);
  const auto v = vicon_speed(pos, ts);
  Truth truth;
  truth.earth.gravity_m_s2 = kPyshoeGravity;
  truth.active.resize(n);
  for (std::size_t k = 0; k < n; ++k) truth.active[k] = v[k] >= kPyshoeActiveSpeed ? 1 : 0;
  s.truth = std::move(truth);
  r.channels["gt_x"] = gt.column(0);
  r.channels["gt_y"] = gt.column(1);
  r.channels["gt_z"] = gt.column(2);
  r.channels["vicon_speed_m_s"] = v;
  for (const char* d : kDetectors) {
    const std::string zv = fmt::format("zv_{}_opt", d), g = fmt::format("G_{}_opt", d);
    if (f.has(zv)) {
      auto lab = f.vector(zv);
      if (lab.size() != n) throw std::runtime_error(fmt::format("{}: variable \"{}\" has {} samples, imu {}", file, zv, lab.size(), n));
      r.channels[zv] = std::move(lab);
    }
    if (f.has(g)) r.scalars[g] = f.scalar(g);
  }
  if (f.has("trial_error")) {
    const auto e = f.vector("trial_error");
    // pyshoe's order: shoe, ared, amvd, mbgtd, vicon (the detectors of the G_* thresholds).
    for (std::size_t i = 0; i < e.size() && i < std::size(kDetectors); ++i) r.scalars[fmt::format("trial_error_{}", kDetectors[i])] = e[i];
  }
  if (f.has("best_error")) r.scalars["best_error"] = f.scalar("best_error");
  if (f.has("best_detector")) r.attributes["best_detector"] = f.string("best_detector");
  r.scalars["gravity_m_s2"] = kPyshoeGravity;
  r.scalars["active_speed_m_s"] = kPyshoeActiveSpeed;
  r.attributes["file"] = file;
  return r;
}

std::unique_ptr<Dataset> make_pyshoe_vicon_dataset() { return std::make_unique<PyshoeDataset>(); }

}  // namespace imubench::datasets
