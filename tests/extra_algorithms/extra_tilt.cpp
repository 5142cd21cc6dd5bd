#include "tests/extra_algorithms/extra_tilt.hpp"

#include <algorithm>

namespace imubench {

const ParamTable<ExtraTilt::Params>& ExtraTilt::param_table() {
  static const ParamTable<Params> t{real("k", &Params::k, 0.0, 1e3, "1/s", "correction gain towards the acc/mag attitude")};
  return t;
}

void ExtraTilt::reset(double /*fs_hz*/, const Quat* initial) {
  q_ = initial ? initial->normalized() : Quat::Identity();
  started_ = initial != nullptr;
}

void ExtraTilt::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  const Vec3* mag = mag_b != nullptr && mag_b->squaredNorm() > 0.0 ? mag_b : nullptr;
  const Quat measured = quat_from_acc_mag(acc_b, mag);
  if (!started_) {
    q_ = measured;
    started_ = true;
    return;
  }
  q_ = quat_integrate(q_, gyr_b, dt);
  // The body-frame rotation from the estimate to the measurement, a fraction k dt of it applied.
  const Vec3 err = quat_log(q_.conjugate() * quat_canonical(measured.coeffs().dot(q_.coeffs()) < 0 ? Quat(-measured.coeffs()) : measured));
  q_ = (q_ * quat_exp(std::min(1.0, p_.k * dt) * err)).normalized();
}

}  // namespace imubench
