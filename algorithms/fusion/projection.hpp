// projection — accelerometer/magnetometer projection angles (thesis "Acc-Mag";
// docs/studies/orientation.md#projections).
// 1-D angle: the thesis projection (pitch atan2(−u_x, √(u_y² + u_z²)), or the rig form 90° − pitch);
// 3-D output: the TRIAD attitude of (acc, mag) (6d: zero heading). No parameters beyond mode/convention.
#pragma once

#include "algorithms/fusion/filter3d_common.hpp"

namespace imubench {

class Projection : public Filter3D {
 public:
  struct Params : Filter3DCommonParams {};
  static const ParamTable<Params>& param_table();
  explicit Projection(const Params& p) : Filter3D(p) {}

  void reset(double /*fs_hz*/, const Quat* /*initial*/) override { q_ = Quat::Identity(), angle_deg_ = 0.0; }
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override { return q_; }
  double angle() const override { return deg2rad(angle_deg_); }

 private:
  Quat q_ = Quat::Identity();
  double angle_deg_ = 0.0;
};

}  // namespace imubench
