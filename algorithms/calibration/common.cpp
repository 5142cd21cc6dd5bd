#include "algorithms/calibration/common.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>

namespace imubench::calib {

CalibResult failed(const std::string& code, const std::string& message) {
  CalibResult r;
  r.status = Status::failed(code, message);
  r.model.A.setConstant(std::numeric_limits<double>::quiet_NaN());
  r.model.b.setConstant(std::numeric_limits<double>::quiet_NaN());
  r.model.valid = false;
  r.model.identified.fill(false);
  return r;
}

Vec3 pose_mean(const std::vector<Vec3>& y, const StaticPose& p) {
  if (p.end <= p.begin || p.end > y.size()) return p.mean;
  Vec3 m = Vec3::Zero();
  for (std::size_t i = p.begin; i < p.end; ++i) m += y[i];
  return m / static_cast<double>(p.end - p.begin);
}

Mat3 pose_cov(const std::vector<Vec3>& y, const StaticPose& p) {
  if (p.end <= p.begin + 1 || p.end > y.size()) return p.cov;
  const Vec3 m = pose_mean(y, p);
  Mat3 c = Mat3::Zero();
  for (std::size_t i = p.begin; i < p.end; ++i) c += (y[i] - m) * (y[i] - m).transpose();
  return c / static_cast<double>(p.end - p.begin - 1);
}

std::size_t pose_count(const StaticPose& p) { return p.end > p.begin ? p.end - p.begin : 1; }

const StaticPose* find_pose(const CalibSession& s, const std::string& label) {
  for (const auto& p : s.poses)
    if (p.label == label) return &p;
  return nullptr;
}

const RotationSection* find_rotation(const CalibSession& s, const std::string& label) {
  for (const auto& r : s.rotations)
    if (r.label == label) return &r;
  return nullptr;
}

const std::vector<std::string>& six_labels() {
  static const std::vector<std::string> l{"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"};
  return l;
}

bool has_six_labels(const CalibSession& s) {
  for (const auto& l : six_labels())
    if (find_pose(s, l) == nullptr) return false;
  return true;
}

Status check_finite(const std::vector<Vec3>& y, const char* who) {
  for (std::size_t i = 0; i < y.size(); ++i)
    if (!y[i].allFinite())
      return Status::failed("bad_input", std::string(who) + ": sample " + std::to_string(i) + " is not finite");
  return Status::ok_status();
}

std::vector<Vec3> norm_input(const CalibSession& s, bool pose_means) {
  std::vector<Vec3> out;
  if (pose_means && !s.poses.empty()) {
    out.reserve(s.poses.size());
    for (const auto& p : s.poses) out.push_back(pose_mean(s.y, p));
    return out;
  }
  return s.y;
}

SensorModel norm_only_model(const Mat3& C, const Vec3& b) {
  SensorModel m = SensorModel::from_correction(C, b);
  if (!m.A.allFinite()) return m;
  SensorModel::Parts p{};
  (void)m.parts(p);  // a reflection in Q is unobservable from norms: M is dropped, not forced
  m.A = p.S * p.T;
  m.valid = m.A.allFinite() && b.allFinite() && m.A.determinant() > 0.0;
  m.identified = {true, true, true, true, true, true, false, false, false, true, true, true};
  return m;
}

double cond3(const Mat3& C) {
  Eigen::JacobiSVD<Mat3> svd(C);
  const auto s = svd.singularValues();
  return s(2) > 0.0 ? s(0) / s(2) : std::numeric_limits<double>::infinity();
}

}  // namespace imubench::calib
