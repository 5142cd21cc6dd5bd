#include "algorithms/calibration/gyro_aided.hpp"

#include <ceres/ceres.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>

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

/// p ⊗ (0, u): a quaternion times a pure one.
template <class T>
Eigen::Quaternion<T> times_pure(const Eigen::Quaternion<T>& p, const Eigen::Matrix<T, 3, 1>& u) {
  const Eigen::Matrix<T, 3, 1> v = p.w() * u + p.vec().cross(u);
  return Eigen::Quaternion<T>(-p.vec().dot(u), v.x(), v.y(), v.z());
}

/// One RK4 step of q̇ = ½ q ⊗ (0, ω) over h with ω linear from w0 to w1 (wm at the midpoint),
/// written as q ⊗ r: every RK4 stage is q times a quaternion that does not depend on q (k_i = q ⊗ A_i),
/// so r is built from the rates alone, and the norm can be restored once at the end of the gap.
template <class T>
Eigen::Quaternion<T> rk4_step(const Eigen::Matrix<T, 3, 1>& w0, const Eigen::Matrix<T, 3, 1>& wm, const Eigen::Matrix<T, 3, 1>& w1,
                              const T& h) {
  const Eigen::Matrix<T, 3, 1> a1 = T(0.5) * w0, hm = T(0.5) * wm;  // A1 = (0, a1)
  auto one_plus = [](const T& c, const Eigen::Quaternion<T>& A) {
    return Eigen::Quaternion<T>(T(1.0) + c * A.w(), c * A.x(), c * A.y(), c * A.z());
  };
  const Eigen::Quaternion<T> A1(T(0.0), a1.x(), a1.y(), a1.z());
  const Eigen::Quaternion<T> A2 = times_pure(one_plus(T(0.5) * h, A1), hm);
  const Eigen::Quaternion<T> A3 = times_pure(one_plus(T(0.5) * h, A2), hm);
  const Eigen::Quaternion<T> A4 = times_pure(one_plus(h, A3), Eigen::Matrix<T, 3, 1>(T(0.5) * w1));
  const T c = h / T(6.0);
  return Eigen::Quaternion<T>(
      T(1.0) + c * (T(2.0) * A2.w() + T(2.0) * A3.w() + A4.w()), c * (A1.x() + T(2.0) * A2.x() + T(2.0) * A3.x() + A4.x()),
      c * (A1.y() + T(2.0) * A2.y() + T(2.0) * A3.y() + A4.y()), c * (A1.z() + T(2.0) * A2.z() + T(2.0) * A3.z() + A4.z()));
}

/// One gap between consecutive static poses: the samples [a, b) it integrates over, the unit
/// reference direction of the pose before (r0) and after it (r1), the bias of every sample.
struct Gap {
  const CalibSession& s;
  std::size_t a, b;
  Vec3 r0, r1;
  const std::vector<Vec3>& bias;

  /// R_{p,p+1}ᵀ r0 - r1, the gyro integrated over the gap with ω = T_g K_g (y - bias - db).
  template <class T>
  void residual(const T* m, const Eigen::Matrix<T, 3, 1>& db, T* res) const {
    const Eigen::Matrix<T, 3, 3> G = gyro_matrix(m);
    auto rate = [&](std::size_t n) { return Eigen::Matrix<T, 3, 1>(G * (s.y[n].template cast<T>() - bias[n].template cast<T>() - db)); };
    Eigen::Quaternion<T> q(T(1.0), T(0.0), T(0.0), T(0.0));
    Eigen::Matrix<T, 3, 1> w1 = rate(a);
    for (std::size_t n = a + 1; n < b; ++n) {  // RK4, rate linear between samples
      const Eigen::Matrix<T, 3, 1> w0 = w1;
      w1 = rate(n);
      q = q * rk4_step(w0, Eigen::Matrix<T, 3, 1>(T(0.5) * (w0 + w1)), w1, T(s.t_s[n] - s.t_s[n - 1]));
    }
    q.normalize();
    // r_{p+1} = R_{p,p+1}ᵀ r_p (R body p -> body p+1 relative orientation).
    const Eigen::Matrix<T, 3, 1> pred = q.conjugate() * r0.template cast<T>();
    for (int i = 0; i < 3; ++i) res[i] = pred(i) - T(r1(i));
  }
};

/// The gap residual with the bias offset db as a parameter block (refine_bias).
struct RefinedBiasResidual {
  Gap gap;
  template <class T>
  bool operator()(const T* m, const T* db, T* res) const {
    gap.residual(m, Eigen::Matrix<T, 3, 1>(db[0], db[1], db[2]), res);
    return true;
  }
};

/// The gap residual at the given bias: 9 derivatives per sample instead of 12.
struct FixedBiasResidual {
  Gap gap;
  template <class T>
  bool operator()(const T* m, T* res) const {
    gap.residual(m, Eigen::Matrix<T, 3, 1>::Zero().eval(), res);
    return true;
  }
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
  // Bias from the initial rest (the first pose), or b(T) over every static pose (temp_order > 0).
  std::optional<TempBias> temp;
  if (Status st = temp_bias_model(s, o.temp_order, who, temp); st.is_failed()) return failed(st.code, st.message);
  const Vec3 bias = temp ? temp->b0 : pose_mean(s.y, poses.front());
  const std::vector<Vec3> bias_n = per_sample_bias(s, bias, temp);
  double nominal = o.nominal_sensitivity > 0.0 ? o.nominal_sensitivity : (s.unit_in == "si" ? 1.0 : 0.0);
  if (!(nominal > 0.0)) {
    // Start from the first gap: the integrated raw rate over the rotation angle between its poses.
    for (std::size_t i = 0; i + 1 < poses.size() && !(nominal > 0.0); ++i) {
      const double ang = std::acos(std::clamp(dir[i].dot(dir[i + 1]), -1.0, 1.0));
      const Vec3 wint = integrate_trapezoid(s, poses[i].end - 1, poses[i + 1].begin + 1, bias_n);
      if (ang > 0.3) nominal = wint.norm() / ang;
    }
    if (!(nominal > 0.0)) nominal = 1.0;
  }
  double m[9] = {0, 0, 0, 0, 0, 0, 1.0 / nominal, 1.0 / nominal, 1.0 / nominal};
  double db[3] = {0, 0, 0};
  ceres::Problem problem;
  int used = 0;
  const double max_step = dropout_step(s);
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    if (!keep[i] || !keep[i + 1]) continue;
    const std::size_t a = poses[i].end - 1, b = poses[i + 1].begin + 1;
    if (has_dropout(s, a, b, max_step)) continue;  // the rotation across missing samples is unknown
    if (Status st = check_saturation(s, poses[i].end, poses[i + 1].begin); st.is_failed()) return failed(st.code, st.message);
    const Gap gap{s, a, b, dir[i], dir[i + 1], bias_n};
    if (o.refine_bias)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RefinedBiasResidual, 3, 9, 3>(new RefinedBiasResidual{gap}), nullptr, m, db);
    else
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<FixedBiasResidual, 3, 9>(new FixedBiasResidual{gap}), nullptr, m);
    ++used;
  }
  if (used < 11) return failed("too_few_poses", w + ": fewer than 11 usable gaps between poses");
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
  const Vec3 refined(db[0], db[1], db[2]);
  res.model = SensorModel::from_correction(G, bias + refined);
  if (temp) {
    temp->b0 += refined;
    res.extra.push_back({"temp_bias", temp->values()});
  }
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
  o.temp_order = p.temp_order;
  return aided_gyro_fit(s, mag ? s.mag_y : s.acc_y, o, who);
}

}  // namespace imubench::calib
