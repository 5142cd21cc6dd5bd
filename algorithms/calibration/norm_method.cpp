#include "algorithms/calibration/norm_method.hpp"

#include <cmath>

#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"
#include "algorithms/core/conventions.hpp"

namespace imubench::calib {

std::size_t distinct_directions(const std::vector<Vec3>& y) {
  if (y.empty()) return 0;
  Vec3 m = Vec3::Zero();
  for (const auto& v : y) m += v;
  m /= static_cast<double>(y.size());
  const double cos_sep = std::cos(deg2rad(kDirectionSeparationDeg));
  std::vector<Vec3> reps;
  for (const auto& v : y) {
    const Vec3 d = v - m;
    if (!(d.norm() > 0.0)) continue;
    const Vec3 u = d.normalized();
    bool seen = false;
    for (const auto& r : reps)
      if (u.dot(r) > cos_sep) {
        seen = true;
        break;
      }
    if (!seen) {
      reps.push_back(u);
      if (reps.size() >= kDirectionCap) break;
    }
  }
  return reps.size();
}

const ParamTable<NormCommon>& norm_param_table() {
  static const ParamTable<NormCommon> t{IMUBENCH_NORM_COMMON_FIELDS(NormCommon)};
  return t;
}

SensorKind norm_sensor(const NormCommon& c) { return c.sensor == NormSensor::mag ? SensorKind::mag : SensorKind::acc; }

bool prepare_norm(const CalibSession& s, const NormCommon& c, const char* who, bool acc_only, std::size_t min_points,
                  Prepared& out, CalibResult& fail) {
  const std::string w(who);
  out.kind = c.sensor == NormSensor::session ? s.kind : c.sensor == NormSensor::mag ? SensorKind::mag : SensorKind::acc;
  if (out.kind == SensorKind::gyr) {
    fail = failed("bad_input", w + ": a norm method calibrates acc or mag, not gyr");
    return false;
  }
  if (acc_only && out.kind == SensorKind::mag) {
    fail = failed("bad_input", w + ": accelerometer-only method (needs static poses under gravity), sensor = mag refused");
    return false;
  }
  if (Status st = check_finite(s.y, who); st.is_failed()) {
    fail = failed(st.code, st.message);
    return false;
  }
  const bool pose_means = c.input == NormInput::by_sensor ? out.kind == SensorKind::acc : c.input == NormInput::pose_means;
  out.pose_means = pose_means && !s.poses.empty();
  out.y = norm_input(s, pose_means);
  for (const auto& v : out.y)
    if (!v.allFinite()) {
      fail = failed("bad_input", w + ": a pose mean is not finite");
      return false;
    }
  out.ref = c.ref_norm > 0.0 ? c.ref_norm : s.ref_norm;
  if (!(out.ref > 0.0)) {
    fail = failed("bad_input", w + ": ref_norm must be > 0");
    return false;
  }
  if (out.y.size() < min_points) {
    fail = failed("too_few_poses", w + ": needs >= " + std::to_string(min_points) + " points, got " +
                                       std::to_string(out.y.size()));
    return false;
  }
  if (planarity(out.y) < 1e-8) {
    fail = failed("degenerate_geometry", w + ": the points lie on one plane (rank-deficient design)");
    return false;
  }
  out.directions = distinct_directions(out.y);
  // Coverage (docs/studies/calibration.md#plug-in-policy): skipped for labelled six-position data,
  // and when switched off.
  if (c.coverage_policy != CoveragePolicy::off && !has_six_labels(s)) {
    CoverageParams cp;
    // A threshold set on the method wins over the session's tuned buckets; pose means (a few dozen
    // points, below every bucket) are reported, not judged.
    if (!out.pose_means) {
      if (c.coverage_threshold > 0.0) cp.thresholds = {{1.0, c.coverage_threshold}};
      else cp.thresholds = s.coverage_thresholds;
    }
    out.coverage = coverage(out.y, cp);
    if (!out.coverage.passed && c.coverage_policy == CoveragePolicy::refuse) {
      fail = failed("poor_coverage", w + ": " + std::to_string(out.coverage.bins_empty) + " of 8000 bins empty (threshold " +
                                         std::to_string(out.coverage.threshold) + ")");
      fail.coverage = out.coverage;
      return false;
    }
  }
  return true;
}

CalibResult finish_norm(const Prepared& pr, const CalibSession& s, const MethodFit& f, const char* who,
                        std::size_t n_params) {
  if (f.status.is_failed()) {
    CalibResult r = failed(f.status.code, std::string(who) + ": " + f.status.message);
    r.coverage = pr.coverage;
    r.iterations = f.iterations;
    return r;
  }
  CalibResult r;
  r.model = norm_only_model(f.C, f.b);
  r.model.unit_in = s.unit_in;
  r.model.unit_out = pr.kind == SensorKind::mag ? (pr.ref == 1.0 ? "normalised" : "ut") : "m_s2";
  r.iterations = f.iterations;
  r.cost = f.cost;
  r.cond = cond3(f.C);
  r.coverage = pr.coverage;
  if (!r.model.valid) {
    CalibResult fr = failed("improper_axes", std::string(who) + ": the fitted correction is singular or not finite");
    fr.coverage = pr.coverage;
    return fr;
  }
  r.status = f.status;
  if (r.status.is_ok() && pr.directions < n_params)
    r.status = Status::warning("ill_conditioned", "points in " + std::to_string(pr.directions) + " distinct directions for " +
                                                      std::to_string(n_params) + " parameters (N-point methods need more than six positions)");
  if (r.status.is_ok() && pr.coverage.computed && !pr.coverage.passed)
    r.status = Status::warning("poor_coverage", std::to_string(pr.coverage.bins_empty) + " of 8000 bins empty (threshold " +
                                                    std::to_string(pr.coverage.threshold) + ")");
  if (!f.start.empty()) r.status.message += (r.status.message.empty() ? "" : "; ") + std::string("start: ") + f.start;
  return r;
}

MethodFit iterative_fit(const Prepared& pr, const CalibSession& s, const NormCommon& c, CForm form, NormCost cost,
                        const std::vector<Mat3>& cov_over_n, const Start* start) {
  const Start st = start ? *start : common_start(pr.y, s, pr.ref);
  NormData d{pr.y, pr.ref, cov_over_n};
  NormFitOptions o;
  o.form = form;
  o.cost = cost;
  o.solver = c.solver;
  const NormFit nf = norm_fit(d, st.C, st.b, o);
  MethodFit f;
  f.C = nf.C;
  f.b = nf.b;
  f.status = nf.status;
  f.iterations = nf.iterations;
  f.cost = nf.cost;
  f.start = st.which;
  return f;
}

}  // namespace imubench::calib
