#include "algorithms/fusion/ukf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "algorithms/core/quaternion.hpp"

namespace imubench {

const ParamTable<Ukf::Params>& Ukf::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_EKF_COMMON_FIELDS(Params),
      real<Params>("sigma_w", &Params::sigma_w, 1e-9, 1e6, "rad/s", "gyro noise; default 0.02"),
      real<Params>("sigma_obs", &Params::sigma_obs, 1e-9, 1e6, "", "unit-vector measurement noise; default 0.01"),
      real<Params>("alpha", &Params::alpha, 1e-6, 1.0, "", "sigma-point spread of the scaled UT; default 1e-3"),
      real<Params>("beta", &Params::beta, 0.0, 10.0, "", "prior-distribution factor; default 2"),
      real<Params>("kappa", &Params::kappa, 0.0, 10.0, "", "secondary scaling; default 0")};
  return t;
}

Ukf::Ukf(const Params& p) : Filter3D(p), p_(p), dip_(p.dip_deg, p.dip_window_s) {
  constexpr double n = 3.0;
  const double lambda = p.alpha * p.alpha * (n + p.kappa) - n;
  spread_ = n + lambda;
  wm0_ = lambda / spread_;
  wc0_ = wm0_ + 1.0 - p.alpha * p.alpha + p.beta;
  wi_ = 0.5 / spread_;
}

void Ukf::reset(double /*fs_hz*/, const Quat* initial) {
  started_ = initial != nullptr;
  if (initial) q_ = initial->normalized();
  P_ = Eigen::Matrix3d::Identity() * p_.p0;
  dip_.reset();
}

Eigen::Matrix<double, 3, 6> Ukf::sigma_offsets(const Eigen::Matrix3d& P) const {
  const Eigen::Matrix3d S = spread_ * P;
  Eigen::Matrix3d L;
  Eigen::LLT<Eigen::Matrix3d> llt(S);
  if (llt.info() == Eigen::Success) {
    L = llt.matrixL();
  } else {
    // Rounding can leave P marginally indefinite: use the symmetric square root of its PSD part.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
    L = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  Eigen::Matrix<double, 3, 6> X;
  X << L, -L;
  return X;
}

Eigen::Matrix<double, 6, 1> Ukf::measure(const Quat& q, const Vec3* m_e) {
  Eigen::Matrix<double, 6, 1> z = Eigen::Matrix<double, 6, 1>::Zero();
  const Quat qc = q.conjugate();
  z.head<3>() = qc * Vec3::UnitZ();
  if (m_e != nullptr) z.tail<3>() = qc * (*m_e);
  return z;
}

void Ukf::predict(const Vec3& gyr_b, double dt) {
  const Eigen::Matrix<double, 3, 6> X = sigma_offsets(P_);
  const Quat dq = quat_exp(gyr_b * dt);
  // Each sigma point q ⊗ exp(χ_i) propagated by the gyro is (q ⊗ dq) ⊗ exp(R(dq)ᵀ χ_i): its error
  // rotation about the propagated centre is R(dq)ᵀ χ_i exactly. Working with these (rather than
  // composing and taking logs, whose 1e-16 rounding the weights 1/(2(n+λ)) ≈ 2e5 amplify) the
  // iterative manifold average needs one pass and its correction is zero up to rounding.
  const Eigen::Matrix<double, 3, 6> E = dq.conjugate().toRotationMatrix() * X;
  const Vec3 ebar = wi_ * E.rowwise().sum();
  Eigen::Matrix3d P = wc0_ * ebar * ebar.transpose();
  for (int i = 0; i < 6; ++i) P += wi_ * (E.col(i) - ebar) * (E.col(i) - ebar).transpose();
  const double g = p_.sigma_w * dt;
  P.diagonal().array() += g * g;
  q_ = (q_ * dq * quat_exp(ebar)).normalized();
  P_ = 0.5 * (P + P.transpose());
}

Ukf::Moments Ukf::measurement_moments(const Quat& q, const Eigen::Matrix3d& P, const Vec3* m_e) const {
  const Eigen::Matrix<double, 3, 6> X = sigma_offsets(P);
  Eigen::Matrix<double, 6, 7> Z;
  Z.col(0) = measure(q, m_e);
  for (int i = 0; i < 6; ++i) Z.col(i + 1) = measure(q * quat_exp(X.col(i)), m_e);
  Moments out;
  out.dim = m_e != nullptr ? 6 : 3;
  // Σ Wm = 1, so z̄ = z_0 + Σ_{i>0} W_i (z_i − z_0): no cancellation against the large central weight.
  Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 1; i < 7; ++i) d += wi_ * (Z.col(i) - Z.col(0));
  out.z_mean = Z.col(0) + d;
  const Eigen::Matrix<double, 6, 1> r0 = Z.col(0) - out.z_mean;
  out.Pzz = wc0_ * r0 * r0.transpose();
  out.Pxz.setZero();
  for (int i = 1; i < 7; ++i) {
    const Eigen::Matrix<double, 6, 1> r = Z.col(i) - out.z_mean;
    out.Pzz += wi_ * r * r.transpose();
    out.Pxz += wi_ * X.col(i - 1) * r.transpose();
  }
  return out;
}

void Ukf::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  const Vec3* m = mag_or_null(mag_b);
  const double an = acc_b.norm();
  if (!started_) {
    if (an == 0.0) return;
    q_ = quat_from_acc_mag(acc_b, m);
    P_ = Eigen::Matrix3d::Identity() * p_.p0;
    started_ = true;
  }
  predict(gyr_b, dt);
  if (an == 0.0) return;
  const Vec3 a = acc_b / an;
  Vec3 mu, m_e;
  if (m != nullptr) {
    mu = m->normalized();
    m_e = dip_.update(a, mu, dt);
  }
  const Moments mo = measurement_moments(q_, P_, m ? &m_e : nullptr);
  const double r = p_.sigma_obs * p_.sigma_obs;
  Eigen::Matrix<double, 6, 1> z;
  z << a, (m ? mu : Vec3::Zero());
  Vec3 dtheta;
  if (mo.dim == 6) {
    Eigen::Matrix<double, 6, 6> S = mo.Pzz;
    S.diagonal().array() += r;
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(S);
    const Eigen::Matrix<double, 3, 6> K = ldlt.solve(mo.Pxz.transpose()).transpose();
    dtheta = K * (z - mo.z_mean);
    P_ -= K * mo.Pxz.transpose();
  } else {
    Eigen::Matrix3d S = mo.Pzz.topLeftCorner<3, 3>();
    S.diagonal().array() += r;
    const Eigen::Matrix3d Pxz = mo.Pxz.leftCols<3>();
    const Eigen::Matrix3d K = S.ldlt().solve(Pxz.transpose()).transpose();
    dtheta = K * (z.head<3>() - mo.z_mean.head<3>());
    P_ -= K * Pxz.transpose();
  }
  P_ = 0.5 * (P_ + P_.transpose());
  q_ = (q_ * quat_exp(dtheta)).normalized();
}

}  // namespace imubench
