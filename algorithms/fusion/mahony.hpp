// mahony — Mahony, Hamel & Pflimlin, "Nonlinear complementary filters on the special orthogonal
// group", IEEE TAC 53(5) 2008, explicit complementary filter with bias (the MARG form of the
// widely used C implementation): native NWU frame and output rotation as madgwick;
// e = â × v̂ + m̂ × ŵ (v̂ = R(q)ᵀe_z, ŵ = R(q)ᵀb, b from h = R(q)m̂); I ← I + Ki e dt (Ki > 0);
// ω ← ω + I + Kp e; q ← normalise(q + ½ q ⊗ ω dt). precision = "float32" as madgwick, with the C
// code's fixed sample period 1/fs from reset(). `init` as madgwick (XioInit): init = broad_example,
// precision = float32, Kp = 0.74, Ki = 0.0012 reproduce BROAD's published numbers; the integral
// term (time constant Kp/Ki ≈ 600 s) keeps the bias it winds up while converging from that start.
#pragma once

#include "algorithms/fusion/madgwick.hpp"

namespace imubench {

class Mahony : public Filter3D {
 public:
  struct Params : XioFilterParams {
    /// Proportional gain Kp (rad/s), default 0.5 (BROAD TAGP 0.74).
    double kp = 0.5;
    /// Integral gain Ki (rad/s²), default 0.1 (BROAD TAGP 0.0012). Ki = 0.1 rather than 0:
    /// without the integral term a constant gyro bias b leaves an error ≈ |b|/Kp (2.7 deg at
    /// 0.5 deg/s per axis, the static scenario of docs/studies/orientation.md#tests); Ki = 0.1
    /// cancels it (error dynamics s² + Kp s + Ki: decay time 2/Kp = 4 s at Kp = 0.5).
    double ki = 0.1;
  };
  static const ParamTable<Params>& param_table();
  explicit Mahony(const Params& p) : Filter3D(p), p_(p), f32_(p.precision == Params::Precision::float32), st_(p.init) {}
  static Descriptor describe();

  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override;
  /// The integral feedback after the last sample: the filter's estimate of minus the gyro bias.
  struct Internals {
    Vec3 integral = Vec3::Zero();  ///< I (rad/s, body axes; float32: the single-precision state)
    template <class F>
    void each(F&& f) const {
      f("bias_x", integral.x()), f("bias_y", integral.y()), f("bias_z", integral.z());
    }
  };
  Internals internals() const;
  Diagnostics diagnostics() const override { return diagnostics_of(internals()); }
  /// Parameter lanes over kp and ki (double precision; float32 runs each lane alone).
  std::vector<FilterOutput> run_lanes(const std::vector<OrientationFilter*>& lanes, const ImuSeries& series, bool with_q,
                                      bool with_angle) override;

 protected:
  /// A loop over the series with the state in locals; the same numbers as run_streaming.
  FilterOutput run_batch(const ImuSeries& series, bool with_q, bool with_angle) override;

 private:
  /// True when `o` runs the same double-precision loop as this filter but for kp and ki.
  bool shares_lanes_with(const Mahony& o) const;
  Params p_;
  bool f32_;
  NativeAttitude st_;
  double i_[3] = {0, 0, 0};
  float if_[3] = {0, 0, 0};
  float dt_f32_ = 0.0f;
};

}  // namespace imubench
