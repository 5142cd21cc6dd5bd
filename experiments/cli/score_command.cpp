// `imubench score ESTIMATE (--truth REF | --dataset D --recording R)`: the studies' metrics
// (algorithms/core/*_metrics) for an estimate made by any tool.
//   orientation  ESTIMATE has qw,qx,qy,qz: BROAD total / heading / inclination RMS (deg) over the
//                truth's movement mask (all samples without one); with angle_deg also the 1-D RMSE.
//   1-D angle    ESTIMATE has angle_deg: RMSE (deg) against the reference angle.
//   detection    ESTIMATE has active (0/1) and optionally score: accuracy, F1, TPR, FPR,
//                correlation against the reference marker; AUC (Mann-Whitney) of the score.
//   calibration  ESTIMATE is a MODEL.json, REF a static session (labelled or detected poses):
//                the norm error of the corrected poses, and the six-position element error.
// Truth columns of a REF file: quaternion qw,qx,qy,qz or true_q_eb_w..z (synth); angle angle_ref_deg,
// angle_deg or true_angle_rad; marker active_ref, active or true_active; mask movement. Rows are
// matched by time (or by position when either file has no t column).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "algorithms/calibration/session.hpp"
#include "algorithms/core/calibration_metrics.hpp"
#include "algorithms/core/conventions.hpp"
#include "algorithms/core/detection_metrics.hpp"
#include "algorithms/core/orientation_metrics.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/datasets/calibration_model.hpp"
#include "experiments/datasets/csv_reader.hpp"
#include "experiments/datasets/earth_frame.hpp"

namespace imubench::cli {
namespace {

using datasets::CsvTable;

/// What a truth provides, per sample (empty when absent).
struct Truth {
  std::string origin;
  std::vector<double> t_s;
  std::vector<Quat> q_eb;
  std::vector<double> angle_rad;
  std::vector<std::uint8_t> active, movement;
  std::size_t skip = 0;  ///< the dataset's own warm-up rule, in samples
  std::size_t size() const { return std::max({t_s.size(), q_eb.size(), angle_rad.size(), active.size()}); }
};

struct Metric {
  std::string name, unit;
  double value;
};

std::string first_present(const CsvTable& t, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (t.has_column(n)) return n;
  return {};
}

std::vector<Quat> quaternions(const CsvTable& t, const std::string& prefix, const std::string& sep, datasets::EarthFrame f) {
  const auto w = t.numeric(prefix + sep + "w"), x = t.numeric(prefix + sep + "x"), y = t.numeric(prefix + sep + "y"),
             z = t.numeric(prefix + sep + "z");
  std::vector<Quat> q(w.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    const Quat r(w[k], x[k], y[k], z[k]);
    const double n = r.norm();
    if (std::isfinite(n) && std::abs(n - 1.0) > 1e-3)
      throw std::runtime_error(fmt::format("{}: quaternion norm {} is not 1 (w x y z order expected)", t.where(k), n));
    q[k] = datasets::to_enu(r, f);
  }
  return q;
}

std::vector<std::uint8_t> flags(const CsvTable& t, const std::string& name) {
  const auto v = t.numeric(name);
  std::vector<std::uint8_t> out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (v[k] != 0.0 && v[k] != 1.0)
      throw std::runtime_error(fmt::format("{}: column \"{}\" must be 0 or 1, found {}", t.where(k), name, v[k]));
    out[k] = v[k] != 0.0;
  }
  return out;
}

Truth truth_from_file(const std::string& path, datasets::EarthFrame frame) {
  const CsvTable t = CsvTable::read(path);
  Truth r;
  r.origin = path;
  if (t.has_column("t")) r.t_s = t.numeric("t");
  if (t.has_column("qw"))
    r.q_eb = quaternions(t, "q", "", frame);
  else if (t.has_column("true_q_eb_w"))
    r.q_eb = quaternions(t, "true_q_eb", "_", frame);
  if (const auto c = first_present(t, {"angle_ref_deg", "angle_deg"}); !c.empty()) {
    for (double x : t.numeric(c)) r.angle_rad.push_back(deg2rad(x));
  } else if (t.has_column("true_angle_rad")) {
    r.angle_rad = t.numeric("true_angle_rad");
  }
  if (const auto c = first_present(t, {"active_ref", "active", "true_active"}); !c.empty()) r.active = flags(t, c);
  if (t.has_column("movement")) r.movement = flags(t, "movement");
  return r;
}

Truth truth_from_dataset(const std::string& dataset, const std::string& recording) {
  const auto rec = load_dataset_recording(dataset, recording);
  Truth r;
  r.origin = dataset + ":" + rec.id;
  r.t_s = rec.series.t_s;
  if (const auto& T = rec.series.truth) {
    r.q_eb = T->q_eb;
    r.angle_rad = T->angle_rad;
    r.active = T->active;
    if (dataset == "broad") r.movement = T->active;  // BROAD's `movement` flag, the benchmark's mask
  }
  if (const auto it = rec.scalars.find("rmse_skip_samples"); it != rec.scalars.end()) r.skip = static_cast<std::size_t>(it->second);
  return r;
}

// The estimate's rows against the truth's: same count, and the same times when both have them.
void match_rows(const CsvTable& est, const std::vector<double>& est_t, const Truth& truth) {
  const std::size_t n = truth.size();
  if (est.rows() != n)
    throw std::runtime_error(fmt::format("{}: {} rows, but the truth {} has {} samples", est.file(), est.rows(), truth.origin, n));
  if (est_t.empty() || truth.t_s.size() != n) return;
  for (std::size_t k = 0; k < n; ++k)
    if (std::abs(est_t[k] - truth.t_s[k]) > 1e-6 + 1e-9 * std::abs(truth.t_s[k]))
      throw std::runtime_error(fmt::format("{}: t = {} does not match the truth's t = {} (sample {} of {})", est.where(k), est_t[k],
                                           truth.t_s[k], k + 1, truth.origin));
}

std::size_t first_scored(const std::vector<double>& t, double warmup_s, std::size_t dataset_skip) {
  if (warmup_s < 0.0) return dataset_skip;
  std::size_t k = 0;
  while (k < t.size() && t[k] - t.front() < warmup_s) ++k;
  return k;
}

std::vector<Metric> score_series(const CsvTable& est, const Truth& truth, const ScoreArgs& a, std::string& kind) {
  const bool orientation = est.has_column("qw") && !truth.q_eb.empty(), angle = est.has_column("angle_deg") && !truth.angle_rad.empty(),
             detection = est.has_column("active") && !truth.active.empty();
  if (!orientation && !angle && !detection)
    throw std::runtime_error(fmt::format(
        "{}:1: nothing to score against {}: the estimate needs qw,qx,qy,qz (orientation), angle_deg (1-D angle) or active (detection) "
        "columns, and the truth the matching reference (it has:{}{}{})",
        est.file(), truth.origin, truth.q_eb.empty() ? "" : " orientation", truth.angle_rad.empty() ? "" : " angle",
        truth.active.empty() ? "" : " marker"));
  const std::vector<double> est_t = est.has_column("t") ? est.numeric("t") : std::vector<double>{};
  match_rows(est, est_t, truth);
  const std::vector<double>& t = est_t.empty() ? truth.t_s : est_t;
  const std::size_t n0 = first_scored(t, a.warmup_s, truth.skip);
  // Each kind the estimate and the truth both carry is scored.
  std::vector<Metric> m;
  auto add_kind = [&](const char* k) { kind += (kind.empty() ? "" : "+") + std::string(k); };
  if (orientation) {
    add_kind("orientation");
    const auto q = quaternions(est, "q", "", datasets::parse_earth_frame(a.frame));
    const OrientationRmse e = broad_rmse(q, truth.q_eb, truth.movement, a.remove_heading_offset, n0);
    m.push_back({"total_rmse", "deg", e.total_deg});
    m.push_back({"heading_rmse", "deg", e.heading_deg});
    m.push_back({"inclination_rmse", "deg", e.inclination_deg});
    m.push_back({"scored_samples", "", static_cast<double>(e.samples)});
  }
  if (angle) {
    add_kind("angle");
    std::vector<double> ang;
    for (double x : est.numeric("angle_deg")) ang.push_back(deg2rad(x));
    m.push_back({"angle_rmse", "deg", angle_rmse_deg(ang, truth.angle_rad, n0)});
  }
  if (detection) {
    add_kind("detection");
    auto from_n0 = [&](std::vector<std::uint8_t> v) {
      v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(std::min(n0, v.size())));
      return v;
    };
    const auto act = from_n0(flags(est, "active")), ref = from_n0(truth.active);
    const DetectionMetrics d = detection_metrics(confusion(act, ref));
    m.push_back({"accuracy", "", d.accuracy});
    m.push_back({"f1", "", d.f1});
    m.push_back({"tpr", "", d.tpr});
    m.push_back({"fpr", "", d.fpr});
    m.push_back({"correlation", "", d.correlation});
    if (est.has_column("score")) {
      auto sc = est.numeric("score");
      sc.erase(sc.begin(), sc.begin() + static_cast<std::ptrdiff_t>(std::min(n0, sc.size())));
      m.push_back({"auc", "", auc_mann_whitney(sc, ref)});
    }
  }
  return m;
}

// A MODEL.json against a static session: the corrected poses' norm error and, with six-position
// labels, the element error (plain and after the Kabsch alignment of a norm-only model).
std::vector<Metric> score_model(const ScoreArgs& a, std::string& kind) {
  kind = "calibration";
  const auto model = datasets::read_calibration_model(a.estimate);
  ImuSeries s;
  if (!a.dataset.empty()) {
    s = load_dataset_recording(a.dataset, a.recording).series;
  } else {
    datasets::RecordingOptions o = a.in.options();
    o.need_gyr = model.sensor == SensorKind::gyr;
    o.need_acc = model.sensor != SensorKind::mag;
    o.need_mag = model.sensor == SensorKind::mag;
    const auto rec = datasets::read_recording(a.truth, o);
    for (const auto& w : rec.warnings) std::fprintf(stderr, "imubench: warning: %s\n", w.c_str());
    s = rec.series;
  }
  const CalibSession session = session_from_series(s, model.sensor);
  if (session.poses.empty()) throw std::runtime_error(a.truth + ": no static pose found to score the model on");
  const std::vector<Vec3>& y = session.y;
  std::vector<ScoredPose> poses;
  const double scale = model.sensor == SensorKind::gyr ? kRadToDeg : 1.0 / session.ref_norm;
  std::vector<Vec3> all;
  for (const auto& p : session.poses) {
    ScoredPose sp{p.label, {}};
    for (std::size_t k = p.begin; k < p.end; ++k) {
      sp.u.push_back(model.correct(y[k], session.acc_y.empty() ? Vec3::Zero() : session.acc_y[k]) * scale);
      all.push_back(sp.u.back());
    }
    poses.push_back(std::move(sp));
  }
  std::vector<Metric> m;
  m.push_back({"poses", "", static_cast<double>(poses.size())});
  if (model.sensor == SensorKind::gyr) {  // at rest the corrected rate is zero
    double ss = 0.0;
    for (const auto& u : all) ss += u.squaredNorm();
    m.push_back({"static_rate_rms", "deg/s", std::sqrt(ss / static_cast<double>(all.size()))});
    return m;
  }
  if (model.sensor == SensorKind::mag) {  // the local field's magnitude is unknown: the fitted radius is the reference
    m.push_back({"normalised_radius_rms", "", normalised_radius_rms(all)});
    return m;
  }
  const char* unit = "g";
  m.push_back({"norm_rms", unit, norm_error(poses, ElementMetric::per_sample)});
  bool aligned = false;
  const Mat3 R = six_position_alignment(poses, &aligned);
  const double plain = element_error(poses, Mat3::Identity(), ElementMetric::per_sample);
  if (std::isfinite(plain)) {
    m.push_back({"element_error", unit, plain});
    if (aligned) m.push_back({"element_error_aligned", unit, element_error(poses, R, ElementMetric::per_sample)});
  }
  return m;
}

}  // namespace

int cmd_score(const ScoreArgs& a) {
  if (a.truth.empty() == a.dataset.empty()) throw std::invalid_argument("score: give either --truth REF or --dataset D --recording R");
  if (!a.dataset.empty() && a.recording.empty()) throw std::invalid_argument("score: --dataset needs --recording");
  std::string kind;
  std::vector<Metric> metrics;
  const bool model = a.estimate.size() > 5 && a.estimate.compare(a.estimate.size() - 5, 5, ".json") == 0;
  std::string truth_name = a.truth;
  if (model) {
    metrics = score_model(a, kind);
    if (!a.dataset.empty()) truth_name = a.dataset + ":" + a.recording;
  } else {
    const CsvTable est = CsvTable::read(a.estimate);
    const Truth truth = a.dataset.empty() ? truth_from_file(a.truth, datasets::parse_earth_frame(a.truth_frame))
                                          : truth_from_dataset(a.dataset, a.recording);
    truth_name = truth.origin;
    metrics = score_series(est, truth, a, kind);
  }
  std::string table = fmt::format("# {} of {} against {}\n", kind, a.estimate, truth_name);
  nlohmann::json j;
  j["estimate"] = a.estimate;
  j["truth"] = truth_name;
  j["kind"] = kind;
  for (const auto& m : metrics) {
    table += fmt::format("{:<24} {:>14.6g} {}\n", m.name, m.value, m.unit);
    j["metrics"][m.name] = std::isfinite(m.value) ? nlohmann::json(m.value) : nlohmann::json(nullptr);
  }
  std::fwrite(table.data(), 1, table.size(), stdout);
  if (!a.json_out.empty()) write_output(a.json_out == "-" ? "" : a.json_out, j.dump(2) + "\n");
  return 0;
}

}  // namespace imubench::cli
