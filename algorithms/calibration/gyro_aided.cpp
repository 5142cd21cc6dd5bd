#include "algorithms/calibration/gyro_aided.hpp"

#include <ceres/ceres.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/gyro_common.hpp"

namespace imubench::calib {

namespace {

template <class T>
Eigen::Matrix<T, 3, 3> gyro_matrix(const T* m) {  // m = [m_yz, m_zy, m_xz, m_zx, m_xy, m_yx, k_x, k_y, k_z]
  Eigen::Matrix<T, 3, 3> Tg;
  Tg << T(1.0), -m[0], m[1], m[2], T(1.0), -m[3], -m[4], m[5], T(1.0);
  return Tg * Eigen::Matrix<T, 3, 1>(m[6], m[7], m[8]).asDiagonal();
}

template <class T>
Eigen::Quaternion<T> qdot(const Eigen::Quaternion<T>& q, const Eigen::Matrix<T, 3, 1>& w) {
  const Eigen::Quaternion<T> p = q * Eigen::Quaternion<T>(T(0.0), w.x(), w.y(), w.z());
  return Eigen::Quaternion<T>(T(0.5) * p.w(), T(0.5) * p.x(), T(0.5) * p.y(), T(0.5) * p.z());
}

template <class T>
Eigen::Quaternion<T> add(const Eigen::Quaternion<T>& a, const Eigen::Quaternion<T>& d, T h) {
  return Eigen::Quaternion<T>(a.w() + h * d.w(), a.x() + h * d.x(), a.y() + h * d.y(), a.z() + h * d.z());
}

struct GapResidual {
  GapResidual(const CalibSession& s, std::size_t a, std::size_t b, const Vec3& r0, const Vec3& r1, const Vec3& bias)
      : s_(s), a_(a), b_(b), r0_(r0), r1_(r1), bias_(bias) {}
  template <class T>
  bool operator()(const T* m, const T* db, T* res) const {
    const Eigen::Matrix<T, 3, 3> G = gyro_matrix(m);
    auto rate = [&](std::size_t n) {
      const Eigen::Matrix<T, 3, 1> raw = s_.y[n].template cast<T>() - bias_.template cast<T>() -
                                         Eigen::Matrix<T, 3, 1>(db[0], db[1], db[2]);
      return Eigen::Matrix<T, 3, 1>(G * raw);
    };
    Eigen::Quaternion<T> q(T(1.0), T(0.0), T(0.0), T(0.0));
    for (std::size_t n = a_ + 1; n < b_; ++n) {  // RK4, rate linear between samples
      const T h(s_.t_s[n] - s_.t_s[n - 1]);
      const Eigen::Matrix<T, 3, 1> w0 = rate(n - 1), w1 = rate(n), wm = T(0.5) * (w0 + w1);
      const auto k1 = qdot(q, w0);
      const auto k2 = qdot(add(q, k1, T(0.5) * h), wm);
      const auto k3 = qdot(add(q, k2, T(0.5) * h), wm);
      const auto k4 = qdot(add(q, k3, h), w1);
      q = Eigen::Quaternion<T>(q.w() + h / T(6.0) * (k1.w() + T(2.0) * k2.w() + T(2.0) * k3.w() + k4.w()),
                               q.x() + h / T(6.0) * (k1.x() + T(2.0) * k2.x() + T(2.0) * k3.x() + k4.x()),
                               q.y() + h / T(6.0) * (k1.y() + T(2.0) * k2.y() + T(2.0) * k3.y() + k4.y()),
                               q.z() + h / T(6.0) * (k1.z() + T(2.0) * k2.z() + T(2.0) * k3.z() + k4.z()));
      q.normalize();
    }
    // r_{p+1} = R_{p,p+1}ᵀ r_p (R body p -> body p+1 relative orientation).
    const Eigen::Matrix<T, 3, 1> pred = q.conjugate() * r0_.template cast<T>();
    for (int i = 0; i < 3; ++i) res[i] = pred(i) - T(r1_(i));
    return true;
  }
  const CalibSession& s_;
  std::size_t a_, b_;
  Vec3 r0_, r1_, bias_;
};

}  // namespace

CalibResult aided_gyro_fit(const CalibSession& s, const std::vector<Vec3>& ref, const AidedOptions& o, const char* who) {
  const std::string w(who);
  if (s.aiding == nullptr || !s.aiding->valid)
    return failed("bad_input", w + ": needs a valid calibrated model of the aiding triad (session.aiding)");
  if (ref.size() != s.y.size() || s.t_s.size() != s.y.size())
    return failed("bad_input", w + ": the aiding triad and t_s need one value per gyro sample");
  if (Status st = check_finite(s.y, who); st.is_failed()) return failed(st.code, st.message);
  std::vector<StaticPose> poses = s.poses;
  std::sort(poses.begin(), poses.end(), [](const auto& a, const auto& b) { return a.begin < b.begin; });
  if (poses.size() < 12) return failed("too_few_poses", w + ": needs >= 12 static poses, got " + std::to_string(poses.size()));
  // Unit calibrated reference direction per pose, optionally gated on its norm (magnetic disturbances).
  std::vector<Vec3> dir(poses.size());
  std::vector<double> nrm(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Vec3 u = s.aiding->invert(pose_mean(ref, poses[i]));
    nrm[i] = u.norm();
    dir[i] = u / u.norm();
  }
  std::vector<bool> keep(poses.size(), true);
  if (o.norm_gate > 0.0) {
    std::vector<double> tmp = nrm;
    std::nth_element(tmp.begin(), tmp.begin() + tmp.size() / 2, tmp.end());
    const double med = tmp[tmp.size() / 2];
    for (std::size_t i = 0; i < poses.size(); ++i) keep[i] = std::abs(nrm[i] / med - 1.0) <= o.norm_gate;
  }
  // Bias from the initial rest (the first pose).
  const Vec3 bias = pose_mean(s.y, poses.front());
  double nominal = o.nominal_sensitivity > 0.0 ? o.nominal_sensitivity : (s.unit_in == "si" ? 1.0 : 0.0);
  if (!(nominal > 0.0)) {
    // Start from the first gap: the integrated raw rate over the rotation angle between its poses.
    for (std::size_t i = 0; i + 1 < poses.size() && !(nominal > 0.0); ++i) {
      const double ang = std::acos(std::clamp(dir[i].dot(dir[i + 1]), -1.0, 1.0));
      const Vec3 wint = integrate_trapezoid(s, poses[i].end - 1, poses[i + 1].begin + 1, bias);
      if (ang > 0.3) nominal = wint.norm() / ang;
    }
    if (!(nominal > 0.0)) nominal = 1.0;
  }
  double m[9] = {0, 0, 0, 0, 0, 0, 1.0 / nominal, 1.0 / nominal, 1.0 / nominal};
  double db[3] = {0, 0, 0};
  ceres::Problem problem;
  int used = 0;
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    if (!keep[i] || !keep[i + 1]) continue;
    if (Status st = check_saturation(s, poses[i].end, poses[i + 1].begin); st.is_failed()) return failed(st.code, st.message);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GapResidual, 3, 9, 3>(
                                 new GapResidual(s, poses[i].end - 1, poses[i + 1].begin + 1, dir[i], dir[i + 1], bias)),
                             nullptr, m, db);
    ++used;
  }
  if (used < 11) return failed("too_few_poses", w + ": fewer than 11 usable gaps between poses");
  if (!o.refine_bias) problem.SetParameterBlockConstant(db);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = so.parameter_tolerance = so.gradient_tolerance = 1e-12;
  so.max_num_iterations = 200;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  if (sum.termination_type != ceres::CONVERGENCE) return failed("no_convergence", w + ": Ceres: " + sum.message);
  const Mat3 G = gyro_matrix(m);  // ω = G (ω_raw - b)  ->  A = G^-1
  CalibResult res;
  res.model = SensorModel::from_correction(G, bias + Vec3(db[0], db[1], db[2]));
  res.model.unit_in = s.unit_in;
  res.model.unit_out = "rad_s";
  res.iterations = static_cast<int>(sum.iterations.size());
  res.cost = sum.final_cost;
  res.cond = cond3(G);
  if (!res.model.valid) return failed("improper_axes", w + ": the fitted gyro matrix is singular or improper");
  // Jacobian conditioning: rotations about the reference direction are invisible.
  ceres::CRSMatrix J;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &J);
  Eigen::MatrixXd Jd = Eigen::MatrixXd::Zero(J.num_rows, J.num_cols);
  for (int r = 0; r < J.num_rows; ++r)
    for (int k = J.rows[static_cast<std::size_t>(r)]; k < J.rows[static_cast<std::size_t>(r) + 1]; ++k)
      Jd(r, J.cols[static_cast<std::size_t>(k)]) = J.values[static_cast<std::size_t>(k)];
  std::vector<Eigen::Index> live;  // constant blocks come back as zero columns
  for (Eigen::Index c = 0; c < Jd.cols(); ++c)
    if (Jd.col(c).norm() > 0) live.push_back(c);
  Eigen::MatrixXd Jl(Jd.rows(), static_cast<Eigen::Index>(live.size()));
  for (std::size_t c = 0; c < live.size(); ++c) Jl.col(static_cast<Eigen::Index>(c)) = Jd.col(live[c]).normalized();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jl);
  const auto sv = svd.singularValues();
  const double ratio = sv(0) > 0 ? sv(sv.size() - 1) / sv(0) : 0.0;
  res.status = ratio < 1e-8 ? Status::warning("ill_conditioned", w + ": Jacobian sigma ratio " + std::to_string(ratio))
                            : Status::ok_status();
  return res;
}

CalibResult aided_calibrate(const CalibSession& s, const AidedParams& p, bool mag, const char* who) {
  AidedOptions o;
  o.refine_bias = p.refine_bias;
  o.nominal_sensitivity = p.nominal_sensitivity;
  o.norm_gate = p.norm_gate;
  return aided_gyro_fit(s, mag ? s.mag_y : s.acc_y, o, who);
}

}  // namespace imubench::calib
