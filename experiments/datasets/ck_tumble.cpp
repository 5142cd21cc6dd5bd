#include "algorithms/core/conventions.hpp"
#include "experiments/datasets/calibration_sessions.hpp"
#include "experiments/datasets/csv_reader.hpp"
#include "experiments/datasets/dataset_util.hpp"

namespace imubench::datasets {
namespace {

constexpr const char* kDir = "calibration/ck-tumble";

class TumbleDataset final : public Dataset {
 public:
  std::string name() const override { return "ck_tumble"; }
  std::vector<std::string> recordings() const override { return {"acc_mag_log"}; }
  Recording load(const std::string& id) const override {
    detail::require_id(name(), recordings(), id);
    const auto t = CsvTable::read(detail::require_file(detail::dataset_dir(kDir) / "acc_mag_log.csv"));
    const auto ax = t.numeric("ax"), ay = t.numeric("ay"), az = t.numeric("az");
    const auto mx = t.numeric("mx"), my = t.numeric("my"), mz = t.numeric("mz");
    Recording r;
    r.id = id;
    ImuSeries& s = r.series;
    // The rate is not published: one "second" per sample keeps dt explicit and honest.
    s.fs_hz = 1.0;
    s.t_s = detail::uniform_times(t.rows(), 1.0);
    s.acc_b.resize(t.rows());
    s.mag_b.resize(t.rows());
    for (std::size_t k = 0; k < t.rows(); ++k) {
      s.acc_b[k] = Vec3(ax[k], ay[k], az[k]) * kStandardGravity;  // g -> m/s²
      s.mag_b[k] = Vec3(mx[k], my[k], mz[k]) * kUtPerGauss;       // Gauss (probably) -> uT
    }
    s.has_mag = true;
    s.source = "ck_tumble:" + id;
    r.attributes["fs_unknown"] = std::string(1, '1');
    r.attributes["mag_unit_assumed"] = "gauss";
    r.attributes["file"] = t.file();
    return r;
  }
};

}  // namespace

std::unique_ptr<Dataset> make_ck_tumble_dataset() { return std::make_unique<TumbleDataset>(); }

}  // namespace imubench::datasets
