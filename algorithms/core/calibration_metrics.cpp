#include "algorithms/core/calibration_metrics.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <stdexcept>

namespace imubench {

bool six_position_reference(const std::string& label, Vec3& r) {
  if (label.size() != 3 || label[1] != '_' || (label[2] != 'p' && label[2] != 'a')) return false;
  const int axis = label[0] - 'x';
  if (axis < 0 || axis > 2) return false;
  r = Vec3::Zero();
  r[axis] = label[2] == 'p' ? 1.0 : -1.0;
  return true;
}

Vec3 ScoredPose::mean() const {
  if (u.empty()) return Vec3::Constant(NAN);
  Vec3 m = Vec3::Zero();
  for (const auto& v : u) m += v;
  return m / static_cast<double>(u.size());
}

ElementMetric element_metric_from(const std::string& name) {
  if (name == "per_sample") return ElementMetric::per_sample;
  if (name == "static_mean") return ElementMetric::static_mean;
  throw std::invalid_argument("'" + name + "' is not an element metric (per_sample, static_mean)");
}

std::vector<Vec3> calibrate_samples(const SensorModel& m, const std::vector<Vec3>& y, std::size_t begin, std::size_t end,
                                    double scale) {
  end = std::min(end, y.size());
  std::vector<Vec3> u;
  if (begin >= end) return u;
  const Mat3 C = m.A.inverse() * scale;  // one inverse for the whole range
  u.reserve(end - begin);
  for (std::size_t k = begin; k < end; ++k) u.push_back(C * (y[k] - m.b));
  return u;
}

Mat3 kabsch_rotation(const std::vector<Vec3>& from, const std::vector<Vec3>& to, bool* ok) {
  if (ok) *ok = false;
  const std::size_t n = std::min(from.size(), to.size());
  if (n < 2) return Mat3::Identity();
  Mat3 H = Mat3::Zero();  // H = Σ to·fromᵀ = UΣVᵀ, R = U diag(1, 1, det(UVᵀ)) Vᵀ
  for (std::size_t i = 0; i < n; ++i) H += to[i] * from[i].transpose();
  if (!H.allFinite()) return Mat3::Identity();
  Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat3 U = svd.matrixU(), V = svd.matrixV();
  Eigen::Vector3d d(1.0, 1.0, (U * V.transpose()).determinant() < 0 ? -1.0 : 1.0);
  const Eigen::Vector3d sv = svd.singularValues();
  if (ok) *ok = sv[0] > 0 && sv[1] > 1e-12 * sv[0];
  return U * d.asDiagonal() * V.transpose();
}

Mat3 six_position_alignment(const std::vector<ScoredPose>& training, bool* ok) {
  std::vector<Vec3> from, to;
  for (const auto& p : training) {
    Vec3 r;
    if (!six_position_reference(p.label, r) || p.u.empty()) continue;
    from.push_back(p.mean());
    to.push_back(r);
  }
  return kabsch_rotation(from, to, ok);
}

double element_error(const std::vector<ScoredPose>& poses, const Mat3& R, ElementMetric metric) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& p : poses) {
    Vec3 r;
    if (!six_position_reference(p.label, r) || p.u.empty()) continue;
    if (metric == ElementMetric::static_mean) {
      sum += (r - R * p.mean()).cwiseAbs().sum();
    } else {
      Vec3 sq = Vec3::Zero();
      for (const auto& u : p.u) sq += (r - R * u).cwiseAbs2();
      sum += (sq / static_cast<double>(p.u.size())).cwiseSqrt().sum();
    }
    n += 3;
  }
  return n ? sum / static_cast<double>(n) : NAN;
}

double norm_rms(const std::vector<Vec3>& u) {
  if (u.empty()) return NAN;
  double s = 0.0;
  for (const auto& v : u) {
    const double e = v.norm() - 1.0;
    s += e * e;
  }
  return std::sqrt(s / static_cast<double>(u.size()));
}

double norm_error(const std::vector<ScoredPose>& poses, ElementMetric metric) {
  double s = 0.0;
  std::size_t n = 0;
  for (const auto& p : poses) {
    if (p.u.empty()) continue;
    if (metric == ElementMetric::static_mean) {
      const double e = p.mean().norm() - 1.0;
      s += e * e;
      ++n;
      continue;
    }
    for (const auto& v : p.u) {
      const double e = v.norm() - 1.0;
      s += e * e;
    }
    n += p.u.size();
  }
  return n ? std::sqrt(s / static_cast<double>(n)) : NAN;
}

double normalised_radius_rms(const std::vector<Vec3>& u, double radius) {
  if (u.empty()) return NAN;
  if (!(radius > 0.0)) {
    radius = 0.0;
    for (const auto& v : u) radius += v.norm();
    radius /= static_cast<double>(u.size());
  }
  double s = 0.0;
  for (const auto& v : u) {
    const double e = v.norm() / radius - 1.0;
    s += e * e;
  }
  return std::sqrt(s / static_cast<double>(u.size()));
}

ParamErrors parameter_errors(const SensorModel& est, const SensorModel& truth) {
  ParamErrors e;
  SensorModel::Parts pe, pt;
  if (!est.valid || !truth.valid || est.parts(pe).is_failed() || truth.parts(pt).is_failed()) {
    e.ok = false;
    e.scale_rel = e.nonorth_rad = e.bias = e.A_rel = NAN;
    return e;
  }
  const auto& id = est.identified;
  for (int i = 0; i < 3; ++i)
    if (id[static_cast<std::size_t>(i)]) e.scale_rel = std::max(e.scale_rel, std::fabs(pe.s[i] - pt.s[i]) / pt.s[i]);
  const double de[3] = {pe.alpha - pt.alpha, pe.beta - pt.beta, pe.gamma - pt.gamma};
  for (int i = 0; i < 3; ++i)
    if (id[static_cast<std::size_t>(3 + i)]) e.nonorth_rad = std::max(e.nonorth_rad, std::fabs(de[i]));
  if (id[6] && id[7] && id[8]) {
    const Mat3 dR = pe.M * pt.M.transpose();
    e.misalign_rad = std::acos(std::clamp(0.5 * (dR.trace() - 1.0), -1.0, 1.0));
  }
  e.bias = (est.b - truth.b).norm();
  e.A_rel = (est.A - truth.A).norm() / truth.A.norm();
  return e;
}

}  // namespace imubench
