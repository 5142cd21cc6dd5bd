#include "algorithms/fusion/gyro_integration.hpp"

namespace imubench {

const ParamTable<GyroIntegration::Params>& GyroIntegration::param_table() {
  static const ParamTable<Params> t{IMUBENCH_3D_COMMON_FIELDS(Params),
                                    choice<Params>("init", &Params::init, {{"acc", Params::Init::acc}, {"truth", Params::Init::truth}},
                                                   "initial condition: first acc/mag sample or the given truth")};
  return t;
}

void GyroIntegration::reset(double /*fs_hz*/, const Quat* initial) {
  started_ = false;
  have_initial_ = initial != nullptr && p_.init == Params::Init::truth;
  if (have_initial_) initial_ = initial->normalized();
  q_ = Quat::Identity();
  angle_deg_ = 0.0;
}

void GyroIntegration::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  if (!started_) {
    q_ = have_initial_ ? initial_ : quat_from_acc_mag(acc_b, mag_or_null(mag_b));
    angle_deg_ = have_initial_ ? limb_angle_of_quat_deg(initial_, conv_) : limb_projection_deg(acc_b, conv_);
    started_ = true;
  }
  q_ = quat_integrate(q_, gyr_b, dt);
  angle_deg_ += limb_rate_dps(gyr_b, conv_) * dt;
}

}  // namespace imubench
