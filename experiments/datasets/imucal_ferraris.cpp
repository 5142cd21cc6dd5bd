#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "algorithms/core/conventions.hpp"
#include "experiments/datasets/calibration_sessions.hpp"
#include "experiments/datasets/csv_reader.hpp"
#include "experiments/datasets/dataset_util.hpp"

namespace imubench::datasets {
namespace {

constexpr const char* kDir = "calibration/imucal-ferraris";
constexpr double kExampleFs = 102.4, kAnnotatedFs = 204.8;

std::vector<Vec3> triad(const CsvTable& t, const std::string& p, double f) {
  const auto x = t.numeric(p + "_x"), y = t.numeric(p + "_y"), z = t.numeric(p + "_z");
  std::vector<Vec3> out(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) out[k] = Vec3(x[k], y[k], z[k]) * f;
  return out;
}

Recording load_example(const std::filesystem::path& dir) {
  const auto t = CsvTable::read(detail::require_file(dir / "example_ferraris_session.csv"));
  Recording r;
  r.id = "example_ferraris_session";
  ImuSeries& s = r.series;
  s.fs_hz = kExampleFs;
  const auto n_samples = t.numeric("n_samples");
  s.t_s.resize(t.rows());
  for (std::size_t k = 0; k < t.rows(); ++k) {
    s.t_s[k] = n_samples[k] / kExampleFs;
    if (k > 0 && !(s.t_s[k] > s.t_s[k - 1])) throw std::runtime_error(t.where(k) + ": n_samples does not increase");
  }
  s.gyr_b = triad(t, "gyr", kDegToRad);  // deg/s -> rad/s
  s.acc_b = triad(t, "acc", 1.0);        // m/s² (factory-scaled)
  s.source = "imucal_ferraris:" + r.id;
  // Sections [start, end) in sample indices (n_samples counts from 0 in row order).
  const auto json_path = dir / "example_ferraris_session_list.json";
  const auto j = detail::read_json(json_path);
  s.label.assign(t.rows(), "");
  for (const char* name : {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a", "x_rot", "y_rot", "z_rot"}) {
    if (!j.contains(name)) throw std::runtime_error(fmt::format("{}: missing section \"{}\"", json_path.string(), name));
    const auto& sec = j[name];
    if (!sec.contains("start") || !sec.contains("end") || !sec["start"].is_number_integer() || !sec["end"].is_number_integer())
      throw std::runtime_error(fmt::format("{}: section \"{}\" needs integer start and end", json_path.string(), name));
    const long a = sec["start"].get<long>(), b = sec["end"].get<long>();
    if (a < 0 || b <= a || static_cast<std::size_t>(b) > t.rows())
      throw std::runtime_error(fmt::format("{}: section \"{}\" [{}, {}) is outside the {} samples", json_path.string(), name, a, b, t.rows()));
    for (long k = a; k < b; ++k) s.label[static_cast<std::size_t>(k)] = name;
  }
  sections_from_labels(s);
  r.attributes["file"] = t.file();
  r.attributes["gyr_unit_file"] = "dps";
  r.attributes["acc_unit_file"] = "m_s2";
  return r;
}

Recording load_annotated(const std::filesystem::path& dir) {
  const auto t = CsvTable::read(detail::require_file(dir / "annotated_session.csv"));
  Recording r;
  r.id = "annotated_session";
  ImuSeries& s = r.series;
  s.fs_hz = kAnnotatedFs;
  s.units.acc = s.units.gyr = TriadUnits::counts;
  s.units.mag = TriadUnits::si;
  // The file groups rows by part (alphabetically); `samples` is the original sample index, so
  // sorting by it restores the recording's time order.
  const auto samples = t.numeric("samples");
  const auto acc = triad(t, "acc", 1.0), gyr = triad(t, "gyr", 1.0);
  const auto part = t.text("part");
  std::vector<std::size_t> order(t.rows());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return samples[a] < samples[b]; });
  std::vector<double> sorted_samples(t.rows());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::size_t k = order[i];
    if (i > 0 && samples[k] == samples[order[i - 1]])
      throw std::runtime_error(fmt::format("{}: sample index {} appears twice (also on line {})", t.where(k), samples[k], t.line_of_row(order[i - 1])));
    sorted_samples[i] = samples[k];
    s.t_s.push_back(samples[k] / kAnnotatedFs);
    s.acc_b.push_back(acc[k]);
    s.gyr_b.push_back(gyr[k]);
    s.label.push_back(part[k]);
  }
  s.source = "imucal_ferraris:" + r.id;
  sections_from_labels(s);
  r.channels["samples"] = sorted_samples;
  r.attributes["file"] = t.file();
  return r;
}

class ImucalDataset final : public Dataset {
 public:
  std::string name() const override { return "imucal_ferraris"; }
  std::vector<std::string> recordings() const override { return {"annotated_session", "example_ferraris_session"}; }
  Recording load(const std::string& id) const override {
    detail::require_id(name(), recordings(), id);
    const auto dir = detail::dataset_dir(kDir);
    return id == "annotated_session" ? load_annotated(dir) : load_example(dir);
  }
};

}  // namespace

std::unique_ptr<Dataset> make_imucal_ferraris_dataset() { return std::make_unique<ImucalDataset>(); }

}  // namespace imubench::datasets
