#include "experiments/datasets/folder_dataset.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <cmath>
#include <set>
#include <stdexcept>

#include "algorithms/core/conventions.hpp"
#include "experiments/datasets/csv_reader.hpp"
#include "experiments/datasets/dataset_util.hpp"
#include "experiments/datasets/earth_frame.hpp"
#include "experiments/datasets/generic_recording.hpp"
#include "experiments/datasets/mat_file.hpp"

namespace imubench::datasets {
namespace {

struct TruthSpec {
  std::vector<std::string> quaternion;  ///< four CSV columns, or one .mat variable
  EarthFrame frame = EarthFrame::enu;
  std::string angle_deg, active;
};

class FolderDataset final : public Dataset {
 public:
  explicit FolderDataset(const std::filesystem::path& dir) : dir_(dir) { parse(dir / "dataset.toml"); }

  std::string name() const override { return name_; }
  std::vector<std::string> recordings() const override { return detail::list_stems(dir_, ext_); }

  Recording load(const std::string& id) const override {
    detail::require_id(name_, recordings(), id);
    const auto path = dir_ / (id + ext_);
    LoadedRecording rec = read_recording(path, options_);
    Recording r;
    r.id = id;
    r.series = std::move(rec.series);
    r.series.source = name_ + ":" + id;
    if (truth_.quaternion.empty() && truth_.angle_deg.empty() && truth_.active.empty()) return r;
    Truth& T = r.series.truth.emplace();
    const std::size_t n = r.series.size();
    if (ext_ == ".mat") {
      const MatFile mf(path);
      if (!truth_.quaternion.empty()) {
        const MatMatrix q = mf.matrix_cols(truth_.quaternion.front(), 4);
        for (std::size_t k = 0; k < q.rows; ++k) T.q_eb.push_back(to_enu(Quat(q(k, 0), q(k, 1), q(k, 2), q(k, 3)), truth_.frame));
      }
      if (!truth_.angle_deg.empty())
        for (double a : mf.vector(truth_.angle_deg)) T.angle_rad.push_back(deg2rad(a));
      if (!truth_.active.empty())
        for (double a : mf.vector(truth_.active)) T.active.push_back(a != 0.0);
    } else {
      // Truth columns are no part of the recording: the reader kept them, row for row, as text.
      auto column = [&](const std::string& name) {
        for (std::size_t c = 0; c < rec.other_names.size(); ++c)
          if (rec.other_names[c] == name) {
            std::vector<double> v(n);
            for (std::size_t k = 0; k < n; ++k)
              if (!parse_double(rec.other[c][k], v[k]))
                throw std::runtime_error(
                    fmt::format("{}: truth column \"{}\": non-numeric field \"{}\" (row {})", path.string(), name, rec.other[c][k], k + 1));
            return v;
          }
        throw std::runtime_error(fmt::format("{}: truth column \"{}\" (named in {}) is missing", path.string(), name, toml_path_));
      };
      if (!truth_.quaternion.empty()) {
        const auto w = column(truth_.quaternion[0]), x = column(truth_.quaternion[1]), y = column(truth_.quaternion[2]),
                   z = column(truth_.quaternion[3]);
        for (std::size_t k = 0; k < n; ++k) T.q_eb.push_back(to_enu(Quat(w[k], x[k], y[k], z[k]), truth_.frame));
      }
      if (!truth_.angle_deg.empty())
        for (double a : column(truth_.angle_deg)) T.angle_rad.push_back(deg2rad(a));
      if (!truth_.active.empty())
        for (double a : column(truth_.active)) T.active.push_back(a != 0.0);
    }
    if ((!T.q_eb.empty() && T.q_eb.size() != n) || (!T.angle_rad.empty() && T.angle_rad.size() != n) ||
        (!T.active.empty() && T.active.size() != n))
      throw std::runtime_error(fmt::format("{}: a truth variable's length differs from the recording's {} samples", path.string(), n));
    return r;
  }

 private:
  void parse(const std::filesystem::path& file) {
    toml_path_ = detail::require_file(file).string();
    toml::table t;
    try {
      t = toml::parse_file(toml_path_);
    } catch (const toml::parse_error& e) {
      throw std::runtime_error(fmt::format("{}:{}: TOML syntax error: {}", toml_path_, e.source().begin.line, e.description()));
    }
    auto fail = [&](const toml::node* node, const std::string& key, const std::string& msg) -> std::runtime_error {
      return std::runtime_error(fmt::format("{}:{}: {}: {}", toml_path_, node ? node->source().begin.line : 1, key, msg));
    };
    auto str = [&](const toml::table& tab, const std::string& key, const std::string& prefix) -> std::optional<std::string> {
      const toml::node* node = tab.get(key);
      if (node == nullptr) return std::nullopt;
      if (!node->is_string()) throw fail(node, prefix + key, "must be a string");
      return node->as_string()->get();
    };
    auto only = [&](const toml::table& tab, const std::string& prefix, const std::set<std::string>& keys) {
      for (const auto& [k, v] : tab)
        if (!keys.count(std::string(k.str()))) throw fail(&v, prefix + std::string(k.str()), "unknown key");
    };
    // Parsing a value may throw std::invalid_argument; give it the key's line.
    auto guarded = [&](const toml::node* node, const std::string& key, auto&& f) {
      try {
        f();
      } catch (const std::invalid_argument& e) {
        throw fail(node, key, e.what());
      }
    };
    only(t, "", {"name", "files", "fs_hz", "delimiter", "time_unit", "units", "columns", "mat_vars", "truth"});
    name_ = str(t, "name", "").value_or(kFolderDatasetPrefix + dir_.string());
    ext_ = str(t, "files", "").value_or(".csv");
    if (ext_ != ".csv" && ext_ != ".mat") throw fail(t.get("files"), "files", "must be \".csv\" or \".mat\"");
    if (const toml::node* fs = t.get("fs_hz")) {
      if (!fs->is_number() || !(fs->value<double>().value_or(0.0) > 0.0)) throw fail(fs, "fs_hz", "must be a positive number (Hz)");
      options_.fs_hz = fs->value<double>().value_or(0.0);
    }
    if (auto d = str(t, "delimiter", "")) guarded(t.get("delimiter"), "delimiter", [&] { options_.delimiter = parse_delimiter(*d); });
    if (auto u = str(t, "time_unit", "")) guarded(t.get("time_unit"), "time_unit", [&] { options_.time_unit = parse_time_unit(*u); });
    auto sub = [&](const char* key) -> const toml::table* {
      const toml::node* node = t.get(key);
      if (node == nullptr) return nullptr;
      if (!node->is_table()) throw fail(node, key, "must be a table");
      return node->as_table();
    };
    if (const auto* u = sub("units")) {
      only(*u, "units.", {"gyr", "acc", "mag"});
      if (auto v = str(*u, "gyr", "units.")) guarded(u->get("gyr"), "units.gyr", [&] { options_.gyr_unit = parse_gyr_unit(*v); });
      if (auto v = str(*u, "acc", "units.")) guarded(u->get("acc"), "units.acc", [&] { options_.acc_unit = parse_acc_unit(*v); });
      if (auto v = str(*u, "mag", "units.")) guarded(u->get("mag"), "units.mag", [&] { options_.mag_unit = parse_mag_unit(*v); });
    }
    auto assignments = [&](const char* key, auto parse_spec) {
      std::map<std::string, std::string> out;
      if (const auto* c = sub(key)) {
        std::string spec;
        for (const auto& [k, v] : *c) {
          if (!v.is_string()) throw fail(&v, std::string(key) + "." + std::string(k.str()), "must be a string");
          if (!spec.empty()) spec += ',';  // appended piece by piece: GCC 12's -Wrestrict misfires on a + chain
          spec += k.str();
          spec += '=';
          spec += v.as_string()->get();
        }
        guarded(c, key, [&] { out = parse_spec(spec); });
      }
      return out;
    };
    options_.columns = assignments("columns", parse_columns);
    options_.mat_vars = assignments("mat_vars", parse_mat_vars);
    options_.need_gyr = options_.need_acc = false;  // a dataset may hold only some triads; the study checks its own
    if (const auto* tr = sub("truth")) {
      only(*tr, "truth.", {"quaternion", "frame", "angle_deg", "active"});
      if (const toml::node* q = tr->get("quaternion")) {
        if (const auto* arr = q->as_array(); arr != nullptr && arr->size() == 4 && arr->is_homogeneous<std::string>()) {
          for (const auto& e : *arr) truth_.quaternion.push_back(e.as_string()->get());
        } else if (q->is_string() && ext_ == ".mat") {
          truth_.quaternion.push_back(q->as_string()->get());
        } else {
          throw fail(q, "truth.quaternion",
                     ext_ == ".mat" ? "must be one variable name (N×4, w x y z)" : "must be four column names [w, x, y, z]");
        }
      }
      if (auto f = str(*tr, "frame", "truth.")) guarded(tr->get("frame"), "truth.frame", [&] { truth_.frame = parse_earth_frame(*f); });
      truth_.angle_deg = str(*tr, "angle_deg", "truth.").value_or("");
      truth_.active = str(*tr, "active", "truth.").value_or("");
    }
  }

  std::filesystem::path dir_;
  std::string toml_path_, name_, ext_;
  RecordingOptions options_;
  TruthSpec truth_;
};

}  // namespace

std::unique_ptr<Dataset> make_folder_dataset(const std::filesystem::path& dir) { return std::make_unique<FolderDataset>(dir); }

}  // namespace imubench::datasets
