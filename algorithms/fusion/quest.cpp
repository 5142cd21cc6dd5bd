#include "algorithms/fusion/quest.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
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

double inmed2014_quest_pitch_deg(const Vec3& acc_b, const Vec3& mag_b, double a1, double a2) {
  // The author's constants: local gravity (m/s²) and the references in the rig's body axes.
  constexpr double kGravity = 9.797024, kGaussPerUt = 0.01;
  const Vec3 v1(-1.0, 0.0, 0.0), v2(0.27195, -0.00634, -0.33741);
  const Vec3 w1 = acc_b / kGravity, w2 = mag_b * kGaussPerUt;
  const Vec3 c = v1.cross(v2);
  const double a = 1.0 / c.squaredNorm();
  const Vec3 b = v1.cwiseProduct(v2) * a;
  // His expression term by term; every product of two vectors in it is elementwise.
  const Vec3 y = 0.5 * (a1 * w1.cross(v1) + a2 * w2.cross(v2) + a1 * (b.cwiseProduct(w1) - a * w2).cwiseProduct(c).cwiseProduct(v1) +
                        a2 * (a * w1 - b.cwiseProduct(w2)).cwiseProduct(c).cwiseProduct(v2));
  // q = [Y1, Y2, Y3, 1] / √(1 + |Y|²) as (q0, q1, q2, q3); pitch = −asin(2 (q0 q2 − q3 q1)), whose
  // argument is within [−1, 1] up to rounding (clamped: the real part his code keeps).
  const double n2 = 1.0 + y.squaredNorm();
  return -rad2deg(std::asin(std::clamp(2.0 * (y.x() * y.z() - y.y()) / n2, -1.0, 1.0)));
}

Quest::Quest(const Params& p) : Filter3D(p), p_(p), inmed_(p.form == QuestForm::inmed2014) {
  if (inmed_ && !mag_) throw ParamError("quest: form = \"inmed2014\" needs the magnetometer (mode = \"9d\")");
  // Davenport's weights are weights; the author's search leaves his anywhere on the real line.
  if (!inmed_ && !(p.a1 >= 0.0 && p.a2 >= 0.0))
    throw ParamError("quest: a1 and a2 must be >= 0 (negative only with form = \"inmed2014\", the author's unconstrained search)");
}

const ParamTable<Quest::Params>& Quest::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_3D_COMMON_FIELDS(Params),
      choice<Params>("form", &Params::form, quest_form_names(),
                     "davenport (Shuster & Oh) or inmed2014 (the author's closed form, rig recordings only)"),
      real<Params>("a1", &Params::a1, -1e6, 1e6, "", "accelerometer weight, >= 0 (any in form inmed2014); default 0.3"),
      real<Params>("a2", &Params::a2, -1e6, 1e6, "", "magnetometer weight, >= 0 (any in form inmed2014); default 0.9"),
      real<Params>("dip_deg", &Params::dip_deg, -90.0, 90.0, "deg", "magnetic dip; NaN = estimated"),
      real<Params>("dip_window_s", &Params::dip_window_s, 0.0, 1e6, "s", "dip estimation window; default 1")};
  return t;
}

double Quest::limb_angle_deg(LimbConvention c) const {
  if (!inmed_) return limb_angle_of_quat_deg(q_, c);
  return c == LimbConvention::rig ? inmed_rig_deg_ : 90.0 - inmed_rig_deg_;
}

void Quest::reset(double /*fs_hz*/, const Quat* initial) {
  q_ = initial ? initial->normalized() : Quat::Identity();
  inmed_rig_deg_ = inmed_ ? limb_angle_of_quat_deg(q_, LimbConvention::rig) : 0.0;
  t_ = 0.0, dip_sum_ = 0.0, dip_n_ = 0;
}

void Quest::update(const Vec3& /*gyr_b*/, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  if (acc_b.squaredNorm() == 0.0) return;
  const Vec3* m = mag_or_null(mag_b);
  if (inmed_ && m != nullptr) {
    inmed_rig_deg_ = inmed2014_quest_pitch_deg(acc_b, *m, p_.a1, p_.a2);
    q_ = limb_quat(inmed_rig_deg_, LimbConvention::rig);
    return;
  }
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
