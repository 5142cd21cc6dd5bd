// quest — QUEST single-frame attitude (Shuster & Oh, "Three-axis attitude determination from
// vector observations", J. Guidance Control 4(1) 1981), spec-orientation §3.9. Observations â, m̂
// (weights a1, a2), references e_z and m_e = [0, cos I, −sin I] (ENU), dip I estimated as the mean of
// angle(â, m̂) − 90° over the first second, or given. Davenport K; the largest eigenpair is taken
// with the symmetric eigen-solver (the spec's fallback path, used always: exact, and the cost is
// irrelevant at these sizes). 6d / no mag: TRIAD zero-heading attitude. Sign-aligned outputs.
#pragma once

#include <limits>

#include "algorithms/fusion/filter3d_common.hpp"

namespace imubench {

/// QUEST attitude q_eb (ENU) from unit body vectors and references; weights a1 (acc), a2 (mag).
Quat quest_attitude(const Vec3& acc_b, const Vec3& mag_b, const Vec3& g_e, const Vec3& m_e, double a1, double a2);

class Quest : public Filter3D {
 public:
  struct Params : Filter3DCommonParams {
    /// Accelerometer weight a1, default 0.3 (INMED 2014 start).
    double a1 = 0.3;
    /// Magnetometer weight a2, default 0.9 (INMED 2014 start).
    double a2 = 0.9;
    /// Magnetic dip I (deg); NaN (default) = estimated over the first dip_window_s.
    double dip_deg = std::numeric_limits<double>::quiet_NaN();
    /// Dip estimation window (s), default 1.
    double dip_window_s = 1.0;
  };
  static const ParamTable<Params>& param_table();
  explicit Quest(const Params& p) : Filter3D(p), p_(p) {}
  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override { return q_; }

 private:
  Params p_;
  Quat q_ = Quat::Identity();
  double t_ = 0.0, dip_sum_ = 0.0;
  int dip_n_ = 0;
};

}  // namespace imubench
