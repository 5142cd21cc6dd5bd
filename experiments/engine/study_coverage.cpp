// ROC tuning of the coverage check (docs/studies/calibration.md#roc-tuning, T6): config calib_coverage, a calibration
// config with metric.name = "coverage_roc". Bases: the source's dense synthetic sphere (a fresh
// device per trial, truth model as reference) and the magnetometer recordings named in
// metric.bases (reference: their full-data fit by the config's calibrator, camps2009). A trial
// draws, per base and N bucket, one subset: 1-4 caps of random centre and half-angle 20-90 deg
// are removed (in the reference-calibrated directions; a draw leaving fewer than N samples is
// redrawn), the rest subsampled to N and fitted with the coverage check off. Error = RMS over the
// whole base of |u_fit|/|u_ref| - 1 (RECONSTRUCTION: the spec's "normalised radius error on the
// full base" relative to the reference model, so a recording's own misfit floor, 1.26 % on
// ck-tumble, is not counted); invalid when > metric.target or the fit fails. finish() pools the
// trials per bucket: AUC and the Youden threshold -> OUT/coverage_thresholds.toml, OUT/roc.csv and
// the table. Everything is seeded by the engine's per-trial seed.
#include <cmath>
#include <fmt/format.h>
#include <map>

#include "algorithms/calibration/coverage.hpp"
#include "algorithms/core/conventions.hpp"
#include "algorithms/registry.hpp"
#include "experiments/datasets/dataset.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/manifest.hpp"
#include "experiments/engine/plan.hpp"
#include "experiments/engine/seeds.hpp"
#include "experiments/engine/study_factory.hpp"
#include "experiments/engine/table_writers.hpp"

namespace fs = std::filesystem;

namespace imubench::engine {

namespace {

struct Base {
  std::string name;
  std::vector<Vec3> y;    ///< raw samples
  std::vector<Vec3> dir;  ///< reference-calibrated unit directions
  std::vector<double> ref_mag;
  double ref_norm = 1.0;
};

void set_reference(Base& b, const SensorModel& ref) {
  const Mat3 inv = ref.A.inverse();
  b.dir.resize(b.y.size());
  b.ref_mag.resize(b.y.size());
  for (std::size_t k = 0; k < b.y.size(); ++k) {
    const Vec3 u = inv * (b.y[k] - ref.b);
    b.ref_mag[k] = u.norm();
    b.dir[k] = u / b.ref_mag[k];
  }
}

/// Uniforms in (0, 1) from the engine's seed derivation: stateless per draw index, portable.
struct Draws {
  std::uint64_t seed, k = 0;
  double u() { return (static_cast<double>(derive(seed, k++) >> 11) + 0.5) * 0x1p-53; }
};

double number(const toml::table& o, const char* key, double def) {
  const toml::node* n = o.get(key);
  return n && n->is_number() ? n->value<double>().value_or(def) : def;
}

class CoverageStudy final : public Study {
 public:
  explicit CoverageStudy(const ExperimentConfig& cfg) : fit_(cfg.algorithms.front().name) {
    const auto& o = cfg.metric_options;
    const std::vector<std::string> keys{"name", "bases", "n", "target", "caps", "half_angle_deg", "max_redraws"};
    for (const auto& [k, v] : o)
      if (std::find(keys.begin(), keys.end(), std::string(k.str())) == keys.end())
        throw ConfigError(where(cfg.path, &v) + "metric." + std::string(k.str()) +
                          ": unknown key (allowed: name, bases, n, target, caps, half_angle_deg, max_redraws)");
    auto array = [&](const char* key) -> const toml::array* {
      const toml::node* n = o.get(key);
      if (n && !n->is_array()) throw ConfigError(where(cfg.path, n) + "metric." + key + ": must be an array");
      return n ? n->as_array() : nullptr;
    };
    if (const auto* a = array("bases"))
      for (const auto& e : *a) {
        const auto s = e.value<std::string>();
        const auto colon = s ? s->find(':') : std::string::npos;
        if (!s || (*s != "synth" && colon == std::string::npos))
          throw ConfigError(where(cfg.path, &e) + "metric.bases: each entry is \"synth\" or \"DATASET:RECORDING\"");
        bases_.push_back(*s);
      }
    if (bases_.empty()) bases_ = {"synth"};
    if (const auto* a = array("n")) {
      n_.clear();
      for (const auto& e : *a) {
        if (!e.is_integer() || *e.value<std::int64_t>() < 10)
          throw ConfigError(where(cfg.path, &e) + "metric.n: N buckets are integers >= 10");
        n_.push_back(static_cast<std::size_t>(*e.value<std::int64_t>()));
      }
    }
    auto pair = [&](const char* key, double& lo, double& hi) {
      if (const auto* a = array(key)) {
        if (a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
          throw ConfigError(where(cfg.path, a) + "metric." + key + ": must be [min, max]");
        lo = (*a)[0].value<double>().value_or(lo);
        hi = (*a)[1].value<double>().value_or(hi);
        if (!(lo <= hi) || !(lo > 0)) throw ConfigError(where(cfg.path, a) + "metric." + key + ": need 0 < min <= max");
      }
    };
    pair("caps", caps_lo_, caps_hi_);
    pair("half_angle_deg", h_lo_, h_hi_);
    target_ = number(o, "target", target_);
    max_redraws_ = static_cast<int>(number(o, "max_redraws", max_redraws_));
    if (!(target_ > 0)) throw ConfigError(cfg.metric_where + "metric.target must be > 0 (relative radius error)");
    if (cfg.algorithms.size() != 1) throw ConfigError(cfg.metric_where + "calib_coverage takes one [[algorithm]] (the fitter, camps2009)");
  }

  std::string default_metric() const override { return "coverage_roc"; }
  bool maximize(const std::string&) const override { return false; }
  Family family() const override { return Family::calibrator; }

  std::vector<StudyStage> stages() override {
    return {{StudyStage::At::before_items, "reference fits of the real bases",
             [this](const Plan& plan, const fs::path&) { prepare(plan.cfg.algorithms); }},
            {StudyStage::At::after_tables, "coverage ROC and thresholds",
             [this](const Plan& plan, const fs::path& dir) { finish(dir, plan); }}};
  }

  /// The full-data reference fit of every real base.
  void prepare(const std::vector<AlgorithmEntry>& algorithms) {
    real_.clear();
    for (const auto& b : bases_) {
      if (b == "synth") continue;
      const std::string ds = b.substr(0, b.find(':')), rec = b.substr(b.find(':') + 1);
      Base base;
      base.name = ds;
      base.y = datasets::make_dataset(ds)->load(rec).series.mag_b;
      if (base.y.size() < 100) throw std::runtime_error("metric.bases: " + b + " has no magnetometer samples");
      CalibSession s = session(base.y, 1.0);
      const CalibResult r = make_calibrator(fit_, fit_params(algorithms.front().fixed))->calibrate(s);
      if (r.status.is_failed() || !r.model.valid) throw std::runtime_error(b + ": the full-data reference fit failed: " + r.status.message);
      set_reference(base, r.model);
      real_.push_back(std::move(base));
    }
  }

  Evaluation evaluate(const SourceItem& item, std::size_t, const AlgorithmEntry&, const ParamSet& params) const override {
    Evaluation ev;
    std::vector<const Base*> bases;
    Base synth;
    std::size_t r = 0;
    for (const auto& b : bases_) {
      if (b != "synth") {
        bases.push_back(&real_.at(r++));
        continue;
      }
      const ImuSeries& s = item.sets.front();
      if (!s.truth || s.mag_b.empty()) {
        ev.status = Status::failed("no_truth", "the synthetic base needs a magnetometer with the synthesizer's truth");
        return ev;
      }
      synth.name = "synth";
      synth.y = s.mag_b;
      synth.ref_norm = s.truth->earth.mag_field_ut;
      set_reference(synth, s.truth->mag);
      bases.push_back(&synth);
    }
    const auto cal = make_calibrator(fit_, fit_params(params));
    std::vector<MetricValue> out;
    std::size_t n_invalid = 0, n_total = 0;
    for (std::size_t bi = 0; bi < bases.size(); ++bi)
      for (std::size_t ni = 0; ni < n_.size(); ++ni) {
        Draws d{derive(derive(item.data_seed, 1000 + bi), ni)};
        const std::vector<Vec3> sub = subset(*bases[bi], n_[ni], d);
        if (sub.empty()) continue;  // no cap draw left N samples: the subset is skipped
        const double empty = coverage(sub).bins_empty;
        const CalibResult fit = cal->calibrate(session(sub, bases[bi]->ref_norm));
        const double err = fit.status.is_failed() || !fit.model.valid ? NAN : radius_error(*bases[bi], fit.model);
        const std::string tag = bases[bi]->name + ":" + std::to_string(n_[ni]);
        out.push_back({"empty:" + tag, empty});
        out.push_back({"err:" + tag, err});
        n_invalid += !(err <= target_);
        ++n_total;
      }
    ev.metrics.push_back({"coverage_roc", n_total ? static_cast<double>(n_invalid) / static_cast<double>(n_total) : NAN});
    ev.metrics.insert(ev.metrics.end(), out.begin(), out.end());
    return ev;
  }

  /// The ROC of every (N, base) and the pooled thresholds, from the whole trials.csv:
  /// OUT/coverage_thresholds.toml, OUT/roc.csv and its own table (replacing the generic one).
  void finish(const fs::path& dir, const Plan& plan) const;

 private:
  static CalibSession session(const std::vector<Vec3>& y, double ref_norm) {
    CalibSession s;
    s.kind = SensorKind::mag;
    s.y = y;
    s.ref_norm = ref_norm;
    s.t_s.resize(y.size());
    for (std::size_t k = 0; k < y.size(); ++k) s.t_s[k] = static_cast<double>(k);
    return s;
  }
  static ParamSet fit_params(ParamSet p) {
    p["sensor"] = std::string("mag");
    p["coverage_policy"] = std::string("off");  // the check is what is being tuned
    return p;
  }
  std::vector<Vec3> subset(const Base& b, std::size_t n, Draws& d) const {
    std::vector<std::size_t> keep;
    for (int attempt = 0; attempt <= max_redraws_; ++attempt) {
      const int caps = static_cast<int>(std::floor(caps_lo_ + d.u() * (caps_hi_ - caps_lo_ + 1)));
      std::vector<std::pair<Vec3, double>> cs;
      for (int c = 0; c < caps; ++c) {
        const double z = 2 * d.u() - 1, phi = 2 * kPi * d.u(), rho = std::sqrt(std::max(0.0, 1 - z * z));
        cs.emplace_back(Vec3(rho * std::cos(phi), rho * std::sin(phi), z), std::cos(deg2rad(h_lo_ + d.u() * (h_hi_ - h_lo_))));
      }
      keep.clear();
      for (std::size_t k = 0; k < b.dir.size(); ++k) {
        bool in = true;
        for (const auto& [c, cos_h] : cs) in = in && b.dir[k].dot(c) < cos_h;
        if (in) keep.push_back(k);
      }
      if (keep.size() >= n) break;
    }
    if (keep.size() < n) return {};
    for (std::size_t i = 0; i < n; ++i) {  // partial Fisher-Yates, then time order
      const std::size_t j = i + std::min(keep.size() - i - 1, static_cast<std::size_t>(d.u() * static_cast<double>(keep.size() - i)));
      std::swap(keep[i], keep[j]);
    }
    keep.resize(n);
    std::sort(keep.begin(), keep.end());
    std::vector<Vec3> y;
    for (std::size_t k : keep) y.push_back(b.y[k]);
    return y;
  }
  static double radius_error(const Base& b, const SensorModel& m) {
    const Mat3 inv = m.A.inverse();
    double s = 0;
    for (std::size_t k = 0; k < b.y.size(); ++k) {
      const double e = (inv * (b.y[k] - m.b)).norm() / b.ref_mag[k] - 1.0;
      s += e * e;
    }
    return std::sqrt(s / static_cast<double>(b.y.size()));
  }

  std::string fit_;
  std::vector<std::string> bases_;
  std::vector<std::size_t> n_{300, 1000, 3000};
  double caps_lo_ = 1, caps_hi_ = 4, h_lo_ = 20, h_hi_ = 90;
  double target_ = 0.0116;  ///< 0.005 G at 0.432 G (docs/studies/calibration.md#roc-tuning)
  int max_redraws_ = 100;
  std::vector<Base> real_;
};

void CoverageStudy::finish(const fs::path& dir, const Plan& plan) const {
  const ExperimentConfig& cfg = plan.cfg;
  const CsvTable t = read_csv_file((dir / "trials.csv").string());
  const int c_item = t.column("item"), c_metric = t.column("metric"), c_value = t.column("value");
  // (N, base) -> item -> (empty, err)
  std::map<std::pair<std::size_t, std::string>, std::map<std::size_t, std::pair<double, double>>> data;
  for (const auto& row : t.rows) {
    const std::string& m = row[c_metric];
    const bool is_empty = m.rfind("empty:", 0) == 0, is_err = m.rfind("err:", 0) == 0;
    if (!is_empty && !is_err) continue;
    const std::string tag = m.substr(m.find(':') + 1);
    const std::size_t colon = tag.rfind(':');
    const std::pair<std::size_t, std::string> key{std::stoul(tag.substr(colon + 1)), tag.substr(0, colon)};
    const double v = row[c_value] == "nan" ? NAN : std::stod(row[c_value]);
    auto& cell = data[key][std::stoul(row[c_item])];
    (is_empty ? cell.first : cell.second) = v;
  }
  struct Row {
    std::size_t n;
    std::string base;
    std::size_t subsets, invalid;
    CoverageRoc roc;
  };
  std::vector<Row> rows;
  auto roc_of = [&](std::size_t n, const std::string& base) {
    std::vector<double> e;
    std::vector<bool> pos;
    for (const auto& [key, items] : data)
      if (key.first == n && (base == "pooled" || key.second == base))
        for (const auto& [i, v] : items) {
          e.push_back(v.first);
          pos.push_back(!(v.second <= target_));
        }
    Row r{n, base, e.size(), static_cast<std::size_t>(std::count(pos.begin(), pos.end(), true)), coverage_roc(e, pos)};
    rows.push_back(r);
  };
  for (std::size_t n : n_) {
    roc_of(n, "pooled");
    for (const auto& [key, items] : data)
      if (key.first == n) roc_of(n, key.second);
  }
  std::string toml = fmt::format(
      "# Coverage-check thresholds (docs/studies/calibration.md), ROC-tuned by {} ({} trials: one subset per base and bucket each).\n"
      "# The check passes iff empty bins < threshold; the nearest bucket in log N applies (below the smallest: reported only).\n"
      "# Youden-optimal over the pooled bases; invalid = {} fit error > {}. Generated: do not edit; published beside the calib_coverage "
      "table.\n"
      "grid = \"equal_angle\"\nrows = 80\ncols = 100\ntarget = {}\n",
      display_path(cfg.path), plan.trials, fit_, fmt_num(target_), fmt_num(target_));
  std::string roc = csv_line({"base", "n", "threshold", "tpr", "fpr"});
  std::string csv = csv_line({"n_bucket", "base", "n_subsets", "n_invalid", "auc", "threshold", "tpr", "fpr"});
  const TableSpec spec = cfg.tables.empty() ? TableSpec::named(cfg.name, "thesis") : cfg.tables.front();
  std::string md = "# " + (spec.title.empty() ? spec.stem : spec.title) +
                   "\n\n| N | base | subsets | invalid | AUC | threshold (empty bins) | TPR | FPR |\n|---|---|---|---|---|---|---|---|\n";
  std::string tex = "\\begin{tabular}{rlrrrrrr}\n\\hline\nN & base & subsets & invalid & AUC & threshold & TPR & FPR \\\\\n\\hline\n";
  auto f = [](double x, int p) { return std::isfinite(x) ? fmt::format("{:.{}f}", x, p) : std::string("—"); };
  for (const auto& r : rows) {
    if (r.base == "pooled") {
      if (std::isfinite(r.roc.threshold))
        toml += fmt::format("\n[[bucket]]\nn = {}\nthreshold = {}\nauc = {}\ntpr = {}\nfpr = {}\nsubsets = {}\ninvalid = {}\n", r.n,
                            fmt_num(r.roc.threshold), fmt_num(r.roc.auc), fmt_num(r.roc.tpr), fmt_num(r.roc.fpr), r.subsets, r.invalid);
      else
        toml += fmt::format("\n# N = {}: no threshold ({} of {} subsets invalid: one class only)\n", r.n, r.invalid, r.subsets);
    }
    for (const auto& p : r.roc.curve) roc += csv_line({r.base, std::to_string(r.n), fmt_num(p[0]), fmt_num(p[1]), fmt_num(p[2])});
    csv += csv_line({std::to_string(r.n), r.base, std::to_string(r.subsets), std::to_string(r.invalid), fmt_num(r.roc.auc),
                     fmt_num(r.roc.threshold), fmt_num(r.roc.tpr), fmt_num(r.roc.fpr)});
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", r.n, r.base, r.subsets, r.invalid, f(r.roc.auc, 3),
                      f(r.roc.threshold, 0), f(r.roc.tpr, 3), f(r.roc.fpr, 3));
    tex += fmt::format("{} & {} & {} & {} & {} & {} & {} & {} \\\\\n", r.n, tex_escape(r.base), r.subsets, r.invalid, f(r.roc.auc, 3),
                       f(r.roc.threshold, 0), f(r.roc.tpr, 3), f(r.roc.fpr, 3));
  }
  tex += "\\hline\n\\end{tabular}\n";
  md += fmt::format(
      "\nSource: `{}` ({} trials, master seed {}); run {}, config hash {}; equal-angle 80 x 100 grid; thresholds = pooled rows "
      "(published as {}_thresholds.toml).",
      display_path(cfg.path), plan.trials, cfg.master_seed, manifest_id(dir), hash_hex(cfg.text), spec.stem);
  if (!spec.footnote.empty()) md += "\n\n" + spec.footnote;
  md += "\n";
  write_file_atomic(dir / "coverage_thresholds.toml", toml);
  write_file_atomic(dir / "roc.csv", roc);
  fs::create_directories(dir / "tables");
  write_file_atomic(dir / "tables" / (spec.stem + ".csv"), csv);
  write_file_atomic(dir / "tables" / (spec.stem + ".md"), md);
  write_file_atomic(dir / "tables" / (spec.stem + ".tex"), tex);
  // The thresholds are published beside the table: `imubench apply` reads the workspace's copy.
  write_file_atomic(dir / "tables" / (spec.stem + "_thresholds.toml"), toml);
  std::string pub = publish_line("file", "publish");
  for (const std::string ext : {".csv", ".md", ".tex", "_thresholds.toml"}) pub += publish_line(spec.stem + ext, spec.publish);
  write_file_atomic(dir / "tables" / "publish.csv", pub);
}

}  // namespace

std::unique_ptr<Study> make_coverage_study(const ExperimentConfig& cfg) { return std::make_unique<CoverageStudy>(cfg); }

}  // namespace imubench::engine
