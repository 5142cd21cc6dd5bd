// Calibration study (docs/studies/calibration.md#experiments, #tables-and-figures). A trial of a synthetic calibration scenario carries
// its sets (5 sessions of one device); every calibrator is fitted leave-one-set-out (fit on the
// other sets pooled, score the held-out one) and scored in-sample on its own training sets; the
// per-trial value is the mean over the folds (`heldout_set_sd` = sd of the held-out per-set scores).
// A recording of a dataset (one set) is split into `folds` contiguous blocks when unlabelled (or,
// `fold_by = "intervals"`, into every folds-th detected static interval); a labelled recording
// (six-position session) is scored in-sample only.
// Scores (algorithms/core/calibration_metrics.hpp), in g (acc), Gauss (synthetic mag) or normalised
// radius (real mag, ref_norm = 1):
//   element  six-position element error, aligned (Kabsch on the training poses) and raw;
//   norm     RMS(‖û‖ − 1·ref) over the static-pose samples (acc) or every sample (mag);
//   radius   RMS(‖û‖/R̂ − 1), R̂ = 1 the model's (ref_norm = 1) radius.
// A failed fit in any fold fails the evaluation with the calibrator's code and message.
#include <fmt/format.h>
#include <cmath>
#include <numeric>
#include <set>

#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/gyro_common.hpp"
#include "algorithms/calibration/session.hpp"
#include "algorithms/core/calibration_metrics.hpp"
#include "algorithms/core/conventions.hpp"
#include "algorithms/registry.hpp"
#include "experiments/engine/coverage_thresholds.hpp"
#include "experiments/engine/study_factory.hpp"

namespace imubench::engine {

namespace {

const std::vector<std::string> kMetricNames{"heldout_aligned",  "heldout_raw",  "insample_aligned", "insample_raw",
                                            "heldout",          "insample",     "scale_err_pct",    "nonorth_err_deg",
                                            "misalign_err_deg", "bias_err_dps", "turn_err_deg",     "turn_err_raw_deg"};

enum class Score { auto_, element, norm, radius };

/// The samples `keep` (ascending indices) of a recording, with every per-sample channel.
ImuSeries samples_of(const ImuSeries& s, const std::vector<std::size_t>& keep) {
  ImuSeries o;
  o.fs_hz = s.fs_hz;
  o.units = s.units;
  o.has_mag = s.has_mag;
  o.source = s.source;
  auto take = [&](const auto& v, auto& out) {
    if (v.size() != s.size()) return;
    out.reserve(keep.size());
    for (std::size_t k : keep) out.push_back(v[k]);
  };
  take(s.t_s, o.t_s);
  take(s.acc_b, o.acc_b);
  take(s.gyr_b, o.gyr_b);
  take(s.mag_b, o.mag_b);
  take(s.temp_c, o.temp_c);
  take(s.label, o.label);
  return o;
}

/// A sub-series [b, e) of an unlabelled recording (a contiguous fold).
ImuSeries slice(const ImuSeries& s, std::size_t b, std::size_t e) {
  std::vector<std::size_t> keep(e - b);
  std::iota(keep.begin(), keep.end(), b);
  return samples_of(s, keep);
}

/// The recording without the samples whose label is in `cut` (held-out sections): the kept samples
/// keep their times, so a cut leaves a time step as long as the section it removed.
ImuSeries without_sections(const ImuSeries& s, const std::set<std::string>& cut) {
  std::vector<std::size_t> keep;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (k >= s.label.size() || !cut.count(s.label[k])) keep.push_back(k);
  return samples_of(s, keep);
}

/// Pools training sessions into one. `group_labels`: the samples of every pose label are made
/// contiguous (one pose per label: the Ferraris closed form wants x_p..z_a once), else each
/// session's poses are kept apart (an N-point method sees all 24 placements). Accelerometer pools
/// keep the static-pose samples only (transitions and turns are never fitted; less copying).
CalibSession pool(const std::vector<const CalibSession*>& in, bool group_labels) {
  CalibSession o;
  const CalibSession& f = *in.front();
  o.kind = f.kind;
  o.ref_norm = f.ref_norm;
  o.unit_in = f.unit_in;
  double dt = 0.01;
  if (f.t_s.size() > 1) dt = (f.t_s.back() - f.t_s.front()) / static_cast<double>(f.t_s.size() - 1);
  if (group_labels) {
    std::vector<std::string> labels;
    for (const auto* s : in)
      for (const auto& p : s->poses)
        if (std::find(labels.begin(), labels.end(), p.label) == labels.end()) labels.push_back(p.label);
    for (const auto& l : labels) {
      StaticPose q;
      q.label = l;
      q.begin = o.y.size();
      for (const auto* s : in)
        for (const auto& p : s->poses)
          if (p.label == l)
            for (std::size_t k = p.begin; k < p.end && k < s->y.size(); ++k) o.y.push_back(s->y[k]);
      q.end = o.y.size();
      q.mean = calib::pose_mean(o.y, q);
      q.cov = calib::pose_cov(o.y, q);
      o.poses.push_back(q);
    }
    for (std::size_t k = 0; k < o.y.size(); ++k) o.t_s.push_back(static_cast<double>(k) * dt);
    return o;
  }
  if (o.kind == SensorKind::acc) {  // static poses only: what every accelerometer method fits
    std::size_t n = 0;
    for (const auto* s : in)
      for (const auto& p : s->poses) n += p.end - p.begin;
    o.y.reserve(n);
    for (const auto* s : in)
      for (auto p : s->poses) {
        const std::size_t b = o.y.size();
        for (std::size_t k = p.begin; k < p.end && k < s->y.size(); ++k) o.y.push_back(s->y[k]);
        p.begin = b;
        p.end = o.y.size();
        o.poses.push_back(p);
      }
    for (std::size_t k = 0; k < o.y.size(); ++k) o.t_s.push_back(static_cast<double>(k) * dt);
    return o;
  }
  std::size_t n = 0;
  for (const auto* s : in) n += s->y.size();
  o.y.reserve(n);
  o.t_s.reserve(n);
  for (const auto* s : in) {
    const std::size_t off = o.y.size();
    const double t_off = o.t_s.empty() ? 0.0 : o.t_s.back() + dt - (s->t_s.empty() ? 0.0 : s->t_s.front());
    o.y.insert(o.y.end(), s->y.begin(), s->y.end());
    for (double t : s->t_s) o.t_s.push_back(t + t_off);
    if (s->acc_y.size() == s->y.size()) o.acc_y.insert(o.acc_y.end(), s->acc_y.begin(), s->acc_y.end());
    if (s->mag_y.size() == s->y.size()) o.mag_y.insert(o.mag_y.end(), s->mag_y.begin(), s->mag_y.end());
    if (s->temp_c.size() == s->y.size()) o.temp_c.insert(o.temp_c.end(), s->temp_c.begin(), s->temp_c.end());
    for (auto p : s->poses) {
      p.begin += off;
      p.end += off;
      o.poses.push_back(p);
    }
    for (auto r : s->rotations) {
      r.begin += off;
      r.end += off;
      o.rotations.push_back(r);
    }
  }
  if (o.acc_y.size() != o.y.size()) o.acc_y.clear();
  if (o.mag_y.size() != o.y.size()) o.mag_y.clear();
  if (o.temp_c.size() != o.y.size()) o.temp_c.clear();
  return o;
}

bool has_six_labels(const CalibSession& s) {
  int n = 0;
  for (const auto& l : calib::six_labels())
    n += calib::find_pose(s, l) != nullptr;
  return n == 6;
}

class CalibrationStudy final : public Study {
 public:
  CalibrationStudy(const ExperimentConfig& cfg, const NeededRuns& needs) {
    const auto& o = cfg.metric_options;
    const std::vector<std::string> keys{"name",  "sensor",  "score",        "acc6_metric", "ref_norm",
                                        "folds", "fold_by", "param_errors", "aiding",      "coverage_thresholds"};
    const std::string allowed = "name, sensor, score, acc6_metric, ref_norm, folds, fold_by, param_errors, aiding, coverage_thresholds";
    for (const auto& [k, v] : o) {
      const std::string key(k.str());
      if (std::find(keys.begin(), keys.end(), key) == keys.end())
        throw ConfigError(where(cfg.path, &v) + "metric." + key + ": unknown key (allowed: " + allowed + ")");
    }
    auto str = [&](const char* key, std::initializer_list<const char*> values, std::string& out) {
      const toml::node* n = o.get(key);
      if (!n) return;
      std::string list;
      for (const char* v : values) list += (list.empty() ? "" : ", ") + std::string(v);
      if (!n->is_string()) throw ConfigError(where(cfg.path, n) + "metric." + key + ": must be a string (" + list + ")");
      out = std::string(*n->value<std::string>());
      for (const char* v : values)
        if (out == v) return;
      throw ConfigError(where(cfg.path, n) + "metric." + key + ": '" + out + "' is not one of " + list);
    };
    std::string sensor = "acc", score = "auto", acc6 = "per_sample";
    str("sensor", {"acc", "mag", "gyr"}, sensor);
    if (const toml::node* n = o.get("aiding")) {
      const AlgorithmInfo* a = n->is_string() ? find_algorithm(std::string(*n->value<std::string>())) : nullptr;
      if (a == nullptr || a->family != Family::calibrator)
        throw ConfigError(where(cfg.path, n) + "metric.aiding: must name a registered calibrator (the aiding acc/mag fit)");
      aiding_ = a->name;
    } else if (sensor == "gyr") {
      throw ConfigError(cfg.metric_where +
                        "metric.aiding: the gyroscope procedures need the calibrator that fits their aiding "
                        "accelerometer and magnetometer (e.g. aiding = \"camps2009\")");
    }
    str("score", {"auto", "element", "norm", "radius"}, score);
    str("acc6_metric", {"per_sample", "static_mean"}, acc6);
    std::string fold_by = "blocks";
    str("fold_by", {"blocks", "intervals"}, fold_by);
    fold_intervals_ = fold_by == "intervals";
    kind_ = sensor == "mag" ? SensorKind::mag : sensor == "gyr" ? SensorKind::gyr : SensorKind::acc;
    score_ = score == "element" ? Score::element : score == "norm" ? Score::norm : score == "radius" ? Score::radius : Score::auto_;
    element_ = element_metric_from(acc6);
    if (const auto* n = o.get("ref_norm")) {
      if (!n->is_number() || !(*n->value<double>() > 0))
        throw ConfigError(where(cfg.path, n) + "metric.ref_norm: must be a number > 0 (m/s^2 for acc, uT or 1 for mag)");
      ref_norm_ = *n->value<double>();
    }
    if (const auto* n = o.get("folds")) {
      if (!n->is_integer() || *n->value<std::int64_t>() < 2 || *n->value<std::int64_t>() > 100)
        throw ConfigError(where(cfg.path, n) + "metric.folds: must be an integer in [2, 100] (contiguous blocks of a recording)");
      folds_ = static_cast<std::size_t>(*n->value<std::int64_t>());
    }
    if (const auto* n = o.get("param_errors")) {
      if (!n->is_boolean()) throw ConfigError(where(cfg.path, n) + "metric.param_errors: must be true or false");
      param_errors_ = *n->value<bool>();
    }
    // The ROC-tuned coverage thresholds of a needed calib_coverage run (docs/studies/calibration.md):
    // norm methods warn (their default coverage_policy) on poorly covered training data.
    if (const toml::node* n = o.get("coverage_thresholds")) {
      const auto name = n->value<std::string>();
      const auto run = name ? needs.find(*name) : needs.end();
      if (run == needs.end())
        throw ConfigError(where(cfg.path, n) +
                          "metric.coverage_thresholds: must name one of the config's needs (the calib_coverage run "
                          "whose coverage_thresholds.toml it uses)");
      coverage_thresholds_ = load_coverage_thresholds((run->second / "coverage_thresholds.toml").string());
    }
    metric_ = cfg.metric.empty() ? default_metric() : cfg.metric;
    if (std::find(kMetricNames.begin(), kMetricNames.end(), metric_) == kMetricNames.end())
      throw ConfigError(cfg.metric_where + "metric: '" + metric_ +
                        "' is not a calibration metric (heldout_aligned, heldout_raw, insample_aligned, insample_raw, heldout, insample)");
  }

  std::string default_metric() const override { return "heldout_aligned"; }
  bool maximize(const std::string&) const override { return false; }

  Family family() const override { return Family::calibrator; }

  Evaluation evaluate(const SourceItem& item, std::size_t, const AlgorithmEntry& e, const ParamSet& params) const override {
    if (kind_ == SensorKind::gyr) return evaluate_gyro(item, e, params);
    Evaluation ev;
    const ImuSeries& s0 = item.sets.front();
    SessionOptions so;
    const bool truth = s0.truth.has_value();
    so.ref_norm = ref_norm_ > 0 ? ref_norm_
                  : kind_ == SensorKind::acc ? (truth ? s0.truth->earth.gravity_m_s2 : 9.80665)
                                             : (truth ? s0.truth->earth.mag_field_ut : 1.0);
    so.detect_when_unlabelled = kind_ == SensorKind::acc;
    bool in_sample_only = false;
    const std::vector<CalibSession> sets = sets_of(item, so, in_sample_only);
    Score score = score_;
    if (score == Score::auto_)
      score =
          kind_ == SensorKind::acc ? (has_six_labels(sets.front()) ? Score::element : Score::norm) : (truth ? Score::norm : Score::radius);
    if (score == Score::element)
      for (const auto& s : sets)
        if (!has_six_labels(s)) {
          ev.status = Status::failed("missing_pose", "the element score needs the six labelled poses x_p..z_a in every set");
          return ev;
        }
    Scoring sc;
    sc.score = score;
    sc.scale = 1.0 / so.ref_norm;
    // Error unit: g (acc), Gauss (synthetic mag, uT inside) or the normalised radius (real mag).
    sc.unit = kind_ == SensorKind::mag && truth && ref_norm_ <= 0 ? so.ref_norm / kUtPerGauss : 1.0;
    sc.in_sample_only = in_sample_only;
    FoldScores fs;
    if (!cross_validate(*make_calibrator(e.name, params), find_algorithm(e.name)->descriptor.needs.six_labelled_poses, sets, s0, sc, fs,
                        ev))
      return ev;
    add_metrics(fs, sc, ev);
    if (!std::isfinite(ev.metrics.front().value) && !ev.status.is_failed())
      ev.status = Status::failed("no_score", "the headline score is not finite (no scored samples?)");
    return ev;
  }

 private:
  /// How the calibrated samples of a session are scored.
  struct Scoring {
    Score score = Score::norm;
    double scale = 1.0;  ///< 1 / ref_norm: calibrated samples in units of the reference norm
    double unit = 1.0;   ///< the error's printed unit
    bool in_sample_only = false;
  };
  /// The scores of every fold (leave one set out), and the mean parameter errors against the truth.
  struct FoldScores {
    std::vector<double> ho_al, ho_raw, in_al, in_raw;
    double pe_scale = 0, pe_nonorth = 0, pe_mis = 0, pe_bias = 0;
    std::size_t n_fit = 0;
  };

  /// The sets a recording is scored on: every set of a multi-set item; a labelled recording as one
  /// set (scored in-sample only); else folds_ folds of it.
  std::vector<CalibSession> sets_of(const SourceItem& item, const SessionOptions& so, bool& in_sample_only) const {
    const ImuSeries& s0 = item.sets.front();
    std::vector<CalibSession> sets;
    if (item.sets.size() > 1) {
      for (const auto& s : item.sets) sets.push_back(session_from_series(s, kind_, so));
    } else if (!s0.label.empty()) {
      sets.push_back(session_from_series(s0, kind_, so));
      in_sample_only = true;
    } else if (fold_intervals_) {
      // Every folds_-th detected static interval of the whole recording (imu_tk xsens): the
      // detector needs the recording's initial rest, which only the first block would have.
      const CalibSession whole = session_from_series(s0, kind_, so);
      for (std::size_t f = 0; f < folds_; ++f) {
        CalibSession part = whole;
        part.poses.clear();
        for (std::size_t k = f; k < whole.poses.size(); k += folds_) part.poses.push_back(whole.poses[k]);
        sets.push_back(std::move(part));
      }
    } else {
      for (std::size_t f = 0; f < folds_; ++f)
        sets.push_back(session_from_series(slice(s0, f * s0.size() / folds_, (f + 1) * s0.size() / folds_), kind_, so));
    }
    return sets;
  }

  /// Calibrated poses of a session (one pose of every sample for the magnetometer).
  std::vector<ScoredPose> scored(const CalibSession& s, const SensorModel& m, double scale) const {
    std::vector<ScoredPose> out;
    if (kind_ == SensorKind::mag || s.poses.empty()) {
      out.push_back({"", calibrate_samples(m, s.y, 0, s.y.size(), scale)});
      return out;
    }
    for (const auto& p : s.poses) out.push_back({p.label, calibrate_samples(m, s.y, p.begin, p.end, scale)});
    return out;
  }

  double norm_score(const std::vector<ScoredPose>& poses, Score score) const {
    if (score == Score::radius) {
      std::vector<Vec3> all;
      for (const auto& p : poses) all.insert(all.end(), p.u.begin(), p.u.end());
      return normalised_radius_rms(all, 1.0);
    }
    return norm_error(poses, kind_ == SensorKind::mag ? ElementMetric::per_sample : element_);
  }

  /// Fits on every fold's training sets and scores in sample and on the held-out set; false with
  /// ev.status failed when a fit fails.
  bool cross_validate(const Calibrator& calibrator, bool group, const std::vector<CalibSession>& sets, const ImuSeries& s0,
                      const Scoring& sc, FoldScores& fs, Evaluation& ev) const {
    const std::size_t n_folds = sc.in_sample_only ? 1 : sets.size();
    for (std::size_t f = 0; f < n_folds; ++f) {
      std::vector<const CalibSession*> train;
      for (std::size_t j = 0; j < sets.size(); ++j)
        if (sc.in_sample_only || j != f) train.push_back(&sets[j]);
      CalibSession fit_on = pool(train, group);
      fit_on.coverage_thresholds = coverage_thresholds_;
      const CalibResult res = calibrator.calibrate(fit_on);
      if (res.status.is_failed() || !res.model.valid) {
        ev.status = res.status.is_failed() ? res.status : Status::failed("invalid_model", "the calibrator returned an invalid model");
        ev.status.message = fmt::format("fold {}: {}", f, ev.status.message);
        ev.metrics.clear();
        return false;
      }
      if (res.status.level == Status::Level::warning && ev.status.is_ok()) ev.status = res.status;
      // Alignment on the training poses (docs/studies/calibration.md); identity for scores that
      // ignore direction.
      std::vector<ScoredPose> train_poses;
      for (const auto* t : train) {
        auto p = scored(*t, res.model, sc.scale);
        train_poses.insert(train_poses.end(), p.begin(), p.end());
      }
      Mat3 R = Mat3::Identity();
      if (sc.score == Score::element) R = six_position_alignment(train_poses);
      auto add = [&](const std::vector<ScoredPose>& poses, std::vector<double>& al, std::vector<double>& raw) {
        if (sc.score == Score::element) {
          al.push_back(element_error(poses, R, element_) * sc.unit);
          raw.push_back(element_error(poses, Mat3::Identity(), element_) * sc.unit);
        } else {
          al.push_back(norm_score(poses, sc.score) * sc.unit);
        }
      };
      for (const auto* t : train) add(scored(*t, res.model, sc.scale), fs.in_al, fs.in_raw);
      if (!sc.in_sample_only) add(scored(sets[f], res.model, sc.scale), fs.ho_al, fs.ho_raw);
      if (param_errors_ && s0.truth) {
        const ParamErrors pe = parameter_errors(res.model, kind_ == SensorKind::acc ? s0.truth->acc : s0.truth->mag);
        fs.pe_scale += pe.scale_rel * 100.0;
        fs.pe_nonorth += rad2deg(pe.nonorth_rad);
        fs.pe_mis += rad2deg(pe.misalign_rad);
        fs.pe_bias += pe.bias * sc.scale * sc.unit;
        ++fs.n_fit;
      }
    }
    return true;
  }

  /// The metrics of the folds, the headline first.
  void add_metrics(const FoldScores& fs, const Scoring& sc, Evaluation& ev) const {
    auto mean = [](const std::vector<double>& v) -> double {
      if (v.empty()) return NAN;
      double s = 0;
      for (double x : v) s += x;
      return s / static_cast<double>(v.size());
    };
    auto sd = [&](const std::vector<double>& v) -> double {
      if (v.size() < 2) return NAN;
      const double m = mean(v);
      double s = 0;
      for (double x : v) s += (x - m) * (x - m);
      return std::sqrt(s / static_cast<double>(v.size() - 1));
    };
    // Names: the element score's aligned values answer to "heldout"/"insample" when the config's
    // headline is one of those (calib_acc_npos scores its six-position cell with the T1 metric).
    const bool plain = metric_ == "heldout" || metric_ == "insample";
    std::vector<MetricValue> all;
    if (sc.score == Score::element) {
      all = {{plain ? "heldout" : "heldout_aligned", mean(fs.ho_al)},
             {"heldout_raw", mean(fs.ho_raw)},
             {plain ? "insample" : "insample_aligned", mean(fs.in_al)},
             {"insample_raw", mean(fs.in_raw)}};
    } else {
      all = {{"heldout", mean(fs.ho_al)}, {"insample", mean(fs.in_al)}};
    }
    if (sc.in_sample_only)
      all.erase(std::remove_if(all.begin(), all.end(), [](const MetricValue& m) { return m.name.rfind("heldout", 0) == 0; }),
                all.end());
    auto head = std::find_if(all.begin(), all.end(), [&](const MetricValue& m) { return m.name == metric_; });
    if (head == all.end()) {
      ev.status = Status::failed("bad_metric", "metric '" + metric_ + "' is not produced by this score" +
                                                   (sc.in_sample_only ? " (a labelled recording is scored in-sample only)" : ""));
      ev.metrics = {{metric_, NAN}};
      return;
    }
    ev.metrics.push_back(*head);
    for (const auto& m : all)
      if (m.name != metric_) ev.metrics.push_back(m);
    if (!sc.in_sample_only) ev.metrics.push_back({"heldout_set_sd", sd(fs.ho_al)});
    if (fs.n_fit) {
      const double n = static_cast<double>(fs.n_fit);
      ev.metrics.push_back({"scale_err_pct", fs.pe_scale / n});
      ev.metrics.push_back({"nonorth_err_deg", fs.pe_nonorth / n});
      ev.metrics.push_back({"misalign_err_deg", fs.pe_mis / n});
      ev.metrics.push_back({"bias_err", fs.pe_bias / n});
    }
  }

  /// Gyroscope procedures (docs/calibration-gyro.md). The even turns of the session (the first, third, ...
  /// of the truth's turns: turn_00, turn_02, ...) are held out: their samples are cut from the
  /// recording that the aiding fits and the procedure see, so every procedure is scored on turns it
  /// never used (the known-angle one fits the odd turns about a body axis with their told angles).
  /// The aiding accelerometer (and magnetometer) are fitted first by `aiding_`, then the procedure.
  /// Scores: turn_err_deg = RMS over the held-out turns of ‖∫ω̂ dt‖ − |θ|, the turn angle of the
  /// calibrated gyro (its b(T) when it has one) minus the true one (a frame rotation of the gyro does
  /// not change it: the aided fits live in the aiding sensor's frame); turn_err_raw_deg the same with
  /// the uncalibrated gyro; bias_err_dps = RMS over every sample of ‖b̂(T_n) − b_n‖ against the true
  /// bias at that sample (temperature-driven in these sessions); the errors of the identified
  /// parameters against the truth model (scale %, non-orthogonality and misalignment deg; NaN where
  /// the procedure does not identify them).
  Evaluation evaluate_gyro(const SourceItem& item, const AlgorithmEntry& e, const ParamSet& params) const {
    Evaluation ev;
    const ImuSeries& s0 = item.sets.front();
    if (!s0.truth.has_value()) {
      ev.status = Status::failed("no_truth", "the gyroscope score needs the synthesizer's truth model");
      return ev;
    }
    const Truth& truth = *s0.truth;
    std::set<std::string> held_out;
    for (std::size_t k = 0; k < truth.turns.size(); k += 2) held_out.insert(truth.turns[k].label);
    const ImuSeries fit = without_sections(s0, held_out);
    SessionOptions so;
    so.ref_norm = truth.earth.gravity_m_s2;
    CalibSession g = session_from_series(fit, SensorKind::gyr, so);
    const CalibratorNeeds& needs = find_algorithm(e.name)->descriptor.needs;
    // The told angle and axis of every turn come from the truth (the protractor reading); a
    // known-angle procedure uses only the turns about a body axis (the tilts and yaws are not).
    std::vector<RotationSection> rots;
    for (auto r : g.rotations) {
      for (const auto& t : truth.turns)
        if (t.label == r.label) {
          r.told_rad = t.told_rad;
          r.axis_b = t.axis_b;
          break;
        }
      if (!needs.body_axis_turns || r.axis_b.cwiseAbs().maxCoeff() > std::cos(deg2rad(1.0))) rots.push_back(r);
    }
    g.rotations = rots;
    auto fit_aiding = [&](SensorKind k, double ref, SensorModel& out) {
      SessionOptions sa = so;
      sa.ref_norm = ref;
      sa.detect_when_unlabelled = k == SensorKind::acc;
      const CalibSession a = session_from_series(fit, k, sa);
      const CalibResult r = make_calibrator(aiding_, {{"sensor", std::string(k == SensorKind::mag ? "mag" : "acc")}})->calibrate(a);
      if (r.status.is_failed() || !r.model.valid) {
        ev.status = Status::failed(r.status.code.empty() ? "invalid_model" : r.status.code,
                                   "aiding " + aiding_ + ": " + r.status.message);
        return false;
      }
      out = r.model;
      return true;
    };
    // The aiding triads in the order the procedure names them; the last one aids it.
    std::vector<SensorModel> aiding(needs.aiding.size());
    for (std::size_t k = 0; k < needs.aiding.size(); ++k) {
      const bool mag = needs.aiding[k] == SensorKind::mag;
      if (mag && !s0.has_mag) {
        ev.status = Status::failed("bad_input", e.name + " needs a magnetometer in the recording");
        return ev;
      }
      if (!fit_aiding(needs.aiding[k], mag ? truth.earth.mag_field_ut : so.ref_norm, aiding[k])) return ev;
      g.aiding = &aiding[k];
    }
    const CalibResult r = make_calibrator(e.name, params)->calibrate(g);
    if (r.status.is_failed() || !r.model.valid) {
      ev.status = r.status.is_failed() ? r.status : Status::failed("invalid_model", "the calibrator returned an invalid model");
      return ev;
    }
    if (r.status.level == Status::Level::warning) ev.status = r.status;
    const calib::GyroCorrection corr(r);
    auto temp_at = [&](std::size_t n) { return n < s0.temp_c.size() ? s0.temp_c[n] : 0.0; };
    double bias_ss = 0.0;
    for (std::size_t n = 0; n < s0.size() && n < truth.bias_gyr.size(); ++n)
      bias_ss += (corr.bias(temp_at(n)) - truth.bias_gyr[n]).squaredNorm();
    // Held-out turn angles, from the static sample before the turn to the one after it (trapezoid).
    const bool si = s0.units.gyr != TriadUnits::counts;
    double turn_ss = 0.0, raw_ss = 0.0;
    std::size_t n_turns = 0;
    for (std::size_t k = 0; k < truth.turns.size(); k += 2) {
      const Turn& t = truth.turns[k];
      const std::size_t a = t.start > 0 ? t.start - 1 : 0, b = std::min(t.end + 1, s0.size());
      Vec3 w = Vec3::Zero(), w_raw = Vec3::Zero();
      for (std::size_t n = a + 1; n < b; ++n) {
        const double dt = s0.t_s[n] - s0.t_s[n - 1];
        w += 0.5 * dt * (corr.rate(s0.gyr_b[n - 1], temp_at(n - 1)) + corr.rate(s0.gyr_b[n], temp_at(n)));
        w_raw += 0.5 * dt * (s0.gyr_b[n - 1] + s0.gyr_b[n]);
      }
      turn_ss += std::pow(w.norm() - std::abs(t.angle_rad), 2);
      raw_ss += std::pow(w_raw.norm() - std::abs(t.angle_rad), 2);
      ++n_turns;
    }
    const double nt = static_cast<double>(n_turns);
    const ParamErrors pe = parameter_errors(r.model, truth.gyr);
    const auto& id = r.model.identified;
    const bool scale = id[0] || id[1] || id[2], nonorth = id[3] || id[4] || id[5], mis = id[6] || id[7] || id[8];
    std::vector<MetricValue> all{{"turn_err_deg", n_turns ? rad2deg(std::sqrt(turn_ss / nt)) : NAN},
                                 {"turn_err_raw_deg", n_turns && si ? rad2deg(std::sqrt(raw_ss / nt)) : NAN},
                                 {"bias_err_dps", s0.size() ? rad2deg(std::sqrt(bias_ss / static_cast<double>(s0.size()))) : NAN},
                                 {"scale_err_pct", scale ? pe.scale_rel * 100.0 : NAN},
                                 {"nonorth_err_deg", nonorth ? rad2deg(pe.nonorth_rad) : NAN},
                                 {"misalign_err_deg", mis ? rad2deg(pe.misalign_rad) : NAN}};
    auto head = std::find_if(all.begin(), all.end(), [&](const MetricValue& m) { return m.name == metric_; });
    if (head == all.end()) {
      ev.status = Status::failed("bad_metric", "metric '" + metric_ + "' is not a gyroscope score");
      return ev;
    }
    ev.metrics.push_back(*head);
    for (const auto& m : all)
      if (m.name != metric_) ev.metrics.push_back(m);
    if (!std::isfinite(ev.metrics.front().value) && !ev.status.is_failed())
      ev.status = Status::failed("not_identified", e.name + " does not identify the headline parameter " + metric_);
    return ev;
  }

  std::vector<std::pair<double, double>> coverage_thresholds_;  ///< metric.coverage_thresholds (none: reported, not compared)
  std::string aiding_;                                          ///< metric.aiding: the calibrator of the aiding triads
  std::string metric_;
  SensorKind kind_ = SensorKind::acc;
  Score score_ = Score::auto_;
  ElementMetric element_ = ElementMetric::per_sample;
  double ref_norm_ = 0.0;
  std::size_t folds_ = 5;
  bool fold_intervals_ = false;  ///< folds = every folds_-th detected interval, not contiguous blocks
  bool param_errors_ = false;
};

}  // namespace

std::unique_ptr<Study> make_calibration_study(const ExperimentConfig& cfg, const NeededRuns& needs) {
  return std::make_unique<CalibrationStudy>(cfg, needs);
}

}  // namespace imubench::engine
