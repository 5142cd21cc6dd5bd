#include "algorithms/fusion/complementary.hpp"

#include <algorithm>
#include <cmath>

namespace imubench {

const ParamTable<Complementary::Params>& Complementary::param_table() {
  static const ParamTable<Params> t{IMUBENCH_3D_COMMON_FIELDS(Params),
                                    real<Params>("tau", &Params::tau, 0.0, 1e6, "s", "time constant; default 1 s")};
  return t;
}

void Complementary::reset(double /*fs_hz*/, const Quat* initial) {
  started_ = initial != nullptr;
  q_ = initial ? initial->normalized() : Quat::Identity();
}

void Complementary::update(const Vec3& g, const Vec3& a, const Vec3* mag_b, double dt) {
  const Vec3* m = mag_or_null(mag_b);
  if (!started_) {
    q_ = quat_from_acc_mag(a, m);
    started_ = true;
  }
  const Quat qp = quat_integrate(q_, g, dt);
  const double k = p_.tau / (p_.tau + dt);
  if (a.squaredNorm() == 0.0) {
    q_ = qp;
    return;
  }
  if (m != nullptr) {
    const Quat qt = sign_aligned(quat_from_acc_mag(a, m), qp);
    q_ = qp.slerp(1.0 - k, qt).normalized();
  } else {
    const Vec3 v = qp.conjugate() * Vec3::UnitZ();
    const Vec3 an = a.normalized();
    const Vec3 axis = an.cross(v);  // rotation taking â onto v, applied in body axes
    const double s = axis.norm();
    if (s < 1e-12) {
      q_ = qp;
      return;
    }
    const double angle = std::atan2(s, an.dot(v));
    q_ = (qp * quat_exp(axis / s * ((1.0 - k) * angle))).normalized();
  }
}

}  // namespace imubench
