#include "experiments/datasets/broad.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "experiments/datasets/dataset_util.hpp"
#include "experiments/datasets/mat_file.hpp"

namespace imubench::datasets {
namespace {

constexpr const char* kDir = "broad";

class BroadDataset final : public Dataset {
 public:
  std::string name() const override { return "broad"; }
  std::vector<std::string> recordings() const override { return detail::list_stems(detail::dataset_dir(kDir), ".mat"); }
  Recording load(const std::string& id) const override {
    detail::require_id(name(), recordings(), id);
    const auto dir = detail::dataset_dir(kDir);
    return load_broad_file(dir / (id + ".mat"), dir / "trials.json", id);
  }
};

void add_groups(Recording& r, const std::filesystem::path& json_path, const std::string& id) {
  const auto j = detail::read_json(json_path);
  const std::string file = json_path.string();
  if (!j.contains("groups") || !j.contains("trials") || !j["trials"].is_object())
    throw std::runtime_error(file + ": expected the keys \"groups\" and \"trials\"");
  if (!j["trials"].contains(id)) throw std::runtime_error(fmt::format("{}: no entry for trial \"{}\"", file, id));
  const auto& trial = j["trials"][id];
  std::vector<std::string> member;
  for (const auto& g : trial.value("groups", nlohmann::json::array())) member.push_back(g.get<std::string>());
  std::string joined;
  for (const auto& g : j["groups"]) {
    const std::string name = g.value("name", "");
    const std::string category = g.value("category", "");
    const bool in = std::find(member.begin(), member.end(), name) != member.end();
    r.attributes[name] = std::string(1, in ? '1' : '0');
    if (in && !category.empty()) r.attributes[category] = name;
  }
  for (const auto& m : member) {
    if (!joined.empty()) joined += ",";
    joined += m;
  }
  r.attributes["groups"] = joined;
  r.attributes["description"] = trial.value("description", "");
}

}  // namespace

Recording load_broad_file(const std::filesystem::path& mat_path, const std::filesystem::path& trials_json, const std::string& id) {
  const MatFile f(mat_path);
  const std::string& file = f.path();
  const auto gyr = f.matrix_cols("imu_gyr", 3, false);
  const auto acc = f.matrix_cols("imu_acc", 3, false);
  const auto mag = f.matrix_cols("imu_mag", 3, false);
  const auto quat = f.matrix_cols("opt_quat", 4, false);
  const auto movement = f.vector("movement");
  const double fs = f.scalar("sampling_rate");
  const std::size_t n = gyr.rows;
  if (acc.rows != n || mag.rows != n || quat.rows != n || movement.size() != n)
    throw std::runtime_error(fmt::format("{}: imu_gyr, imu_acc, imu_mag, opt_quat and movement differ in length ({}, {}, {}, {}, {})",
                                         file, n, acc.rows, mag.rows, quat.rows, movement.size()));
  if (!(fs > 0.0) || !std::isfinite(fs)) throw std::runtime_error(fmt::format("{}: sampling_rate = {} is not a positive rate", file, fs));

  Recording r;
  r.id = id;
  ImuSeries& s = r.series;
  s.fs_hz = fs;
  s.t_s = detail::uniform_times(n, fs);
  s.gyr_b = detail::rows3(gyr);
  s.acc_b = detail::rows3(acc);
  s.mag_b = detail::rows3(mag);
  s.has_mag = true;
  s.source = "broad:" + id;
  Truth truth;
  truth.q_eb.resize(n);
  std::size_t lost = 0;
  for (std::size_t k = 0; k < n; ++k) {
    // NaN quaternions are kept: the metric skips them (markers lost).
    truth.q_eb[k] = Quat(quat(k, 0), quat(k, 1), quat(k, 2), quat(k, 3));
    if (!std::isfinite(quat(k, 0))) ++lost;
  }
  truth.active.resize(n);
  std::size_t moving = 0;
  for (std::size_t k = 0; k < n; ++k) {
    truth.active[k] = movement[k] != 0.0 ? 1 : 0;
    moving += truth.active[k];
  }
  s.truth = std::move(truth);
  // opt_pos is not loaded: no study uses it and it costs a fifth of the inflate time.
  r.scalars["sampling_rate"] = fs;
  r.scalars["quat_nan_samples"] = static_cast<double>(lost);
  r.scalars["moving_fraction"] = n == 0 ? 0.0 : static_cast<double>(moving) / static_cast<double>(n);
  if (f.has("info")) r.attributes["info"] = f.string("info");
  r.attributes["file"] = file;
  if (!trials_json.empty()) add_groups(r, trials_json, id);
  return r;
}

std::unique_ptr<Dataset> make_broad_dataset() { return std::make_unique<BroadDataset>(); }

}  // namespace imubench::datasets
