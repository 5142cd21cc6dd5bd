// Options and base shared by the 3-D attitude filters (docs/studies/orientation.md#filters): `mode`
// 6d/9d and the 1-D angle convention their angle() uses (project the estimated gravity axis,
// docs/studies/orientation.md#common-conventions).
// Not an algorithm itself (no registry line).
#pragma once

#include "algorithms/core/filter.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/fusion/limb_common.hpp"

namespace imubench {

/// The sensors a filter fuses: "6d" (IMU: gyroscope and accelerometer) or "9d" (MARG: and the
/// magnetometer whenever the series has one).
enum class SensorMode { six_d, nine_d };
inline const ChoiceNames<SensorMode>& sensor_mode_names() {
  static const ChoiceNames<SensorMode> n{{"6d", SensorMode::six_d}, {"9d", SensorMode::nine_d}};
  return n;
}

struct Filter3DCommonParams {
  /// "9d" (default) or "6d" (SensorMode).
  SensorMode mode = SensorMode::nine_d;
  /// Convention of angle(): "pitch" (thesis projection, default) or "rig" (Wagyromag).
  LimbConvention convention = LimbConvention::pitch;
};

#define IMUBENCH_3D_COMMON_FIELDS(P)                                                                    \
  choice<P>("mode", &P::mode, sensor_mode_names(), "6d: IMU only; 9d: MARG when mag data are present"), \
      choice<P>("convention", &P::convention, limb_convention_names(), "angle() convention: pitch or rig")

class Filter3D : public OrientationFilter {
 public:
  explicit Filter3D(const Filter3DCommonParams& p) : conv_(p.convention), mag_(p.mode == SensorMode::nine_d) {}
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
