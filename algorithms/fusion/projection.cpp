#include "algorithms/fusion/projection.hpp"

namespace imubench {

const ParamTable<Projection::Params>& Projection::param_table() {
  static const ParamTable<Params> t{IMUBENCH_3D_COMMON_FIELDS(Params)};
  return t;
}

void Projection::update(const Vec3& /*gyr_b*/, const Vec3& acc_b, const Vec3* mag_b, double /*dt*/) {
  if (acc_b.squaredNorm() == 0.0) return;  // no direction: keep the last output
  q_ = sign_aligned(quat_from_acc_mag(acc_b, mag_or_null(mag_b)), q_);
  angle_deg_ = limb_projection_deg(acc_b, conv_);
}

}  // namespace imubench
