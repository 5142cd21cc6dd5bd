// Options and base shared by the 3-D attitude filters (docs/studies/orientation.md#filters): `mode`
// 6d/9d and the 1-D angle convention their angle() uses (project the estimated gravity axis,
// docs/studies/orientation.md#common-conventions).
// Not an algorithm itself (no registry line).
#pragma once

#include <string>

#include "algorithms/core/filter.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/fusion/limb_common.hpp"

namespace imubench {

struct Filter3DCommonParams {
  /// "9d" (default: MARG, uses the magnetometer whenever the series has one) or "6d" (IMU only).
  std::string mode = "9d";
  /// Convention of angle(): "pitch" (thesis projection, default) or "rig" (Wagyromag).
  std::string convention = "pitch";
};

#define IMUBENCH_3D_COMMON_FIELDS(P)                                                            \
  choice<P>("mode", &P::mode, {"6d", "9d"}, "6d: IMU only; 9d: MARG when mag data are present"), \
      choice<P>("convention", &P::convention, limb_convention_choices(), "angle() convention: pitch or rig")

class Filter3D : public OrientationFilter {
 public:
  explicit Filter3D(const Filter3DCommonParams& p)
      : conv_(parse_limb_convention(p.convention)), mag_(p.mode == "9d") {}
  bool uses_mag() const override { return mag_; }
  double angle() const override { return deg2rad(limb_angle_of_quat_deg(q_eb(), conv_)); }

 protected:
  /// Magnetometer sample to use (nullptr in 6d mode or when absent / zero).
  const Vec3* mag_or_null(const Vec3* m) const { return (mag_ && m != nullptr && m->squaredNorm() > 0.0) ? m : nullptr; }
  LimbConvention conv_;
  bool mag_;
};

/// Returns q or −q, whichever is closer to ref (so successive outputs do not flip sign).
inline Quat sign_aligned(const Quat& q, const Quat& ref) {
  return q.coeffs().dot(ref.coeffs()) < 0.0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

}  // namespace imubench
