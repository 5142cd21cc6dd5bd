#include "algorithms/fusion/quest.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace imubench {

Quat quest_attitude(const Vec3& a, const Vec3& m, const Vec3& g_e, const Vec3& m_e, double a1, double a2) {
  // Attitude matrix A (earth -> body, b = A r): B = Σ a_i b_i r_iᵀ; K = [[S − σI, z], [zᵀ, σ]].
  const Vec3 b1 = a.normalized(), b2 = m.normalized();
  const Mat3 B = a1 * b1 * g_e.transpose() + a2 * b2 * m_e.transpose();
  const Mat3 S = B + B.transpose();
  const double sigma = B.trace();
  const Vec3 z = a1 * b1.cross(g_e) + a2 * b2.cross(m_e);
  Eigen::Matrix4d K;
  K.topLeftCorner<3, 3>() = S - sigma * Mat3::Identity();
  K.topRightCorner<3, 1>() = z;
  K.bottomLeftCorner<1, 3>() = z.transpose();
  K(3, 3) = sigma;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(K);
  const Eigen::Vector4d v = es.eigenvectors().col(3);  // largest eigenvalue (ascending order)
  // Shuster's q = [q_vec, q4] of A equals the Hamilton q_eb = (w = q4, xyz = q_vec), since A = R(q_eb)ᵀ.
  return Quat(v[3], v[0], v[1], v[2]).normalized();
}

const ParamTable<Quest::Params>& Quest::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_3D_COMMON_FIELDS(Params),
      real<Params>("a1", &Params::a1, 0.0, 1e6, "", "accelerometer weight; default 0.3"),
      real<Params>("a2", &Params::a2, 0.0, 1e6, "", "magnetometer weight; default 0.9"),
      real<Params>("dip_deg", &Params::dip_deg, -90.0, 90.0, "deg", "magnetic dip; NaN = estimated"),
      real<Params>("dip_window_s", &Params::dip_window_s, 0.0, 1e6, "s", "dip estimation window; default 1")};
  return t;
}

void Quest::reset(double /*fs_hz*/, const Quat* initial) {
  q_ = initial ? initial->normalized() : Quat::Identity();
  t_ = 0.0, dip_sum_ = 0.0, dip_n_ = 0;
}

void Quest::update(const Vec3& /*gyr_b*/, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  if (acc_b.squaredNorm() == 0.0) return;
  const Vec3* m = mag_or_null(mag_b);
  if (m == nullptr) {
    q_ = sign_aligned(quat_from_acc_mag(acc_b, nullptr), q_);
    return;
  }
  double dip = deg2rad(p_.dip_deg);
  if (std::isnan(p_.dip_deg)) {
    if (t_ < p_.dip_window_s || dip_n_ == 0) {
      const double ang = std::acos(std::clamp(acc_b.normalized().dot(m->normalized()), -1.0, 1.0));
      dip_sum_ += ang - 0.5 * kPi, ++dip_n_;
    }
    dip = dip_sum_ / dip_n_;
  }
  t_ += dt;
  const Vec3 m_e(0.0, std::cos(dip), -std::sin(dip));
  q_ = sign_aligned(quest_attitude(acc_b, *m, Vec3::UnitZ(), m_e, p_.a1, p_.a2), q_);
}

}  // namespace imubench
