// madgwick — Madgwick, Harrison & Vaidyanathan, "Estimation of IMU and MARG orientation using a
// gradient descent algorithm", ICORR 2011 (and the 2010 report). IMU and MARG forms,
// docs/studies/orientation.md#madgwick: q_eb in the filter's native NWU frame, output q_ENU =
// q_z(+90°) ⊗ q. Objective f = [R(q)ᵀe_z − â; R(q)ᵀb − m̂], b = [√(h_x² + h_y²), 0, h_z], h = R(q)
// m̂; ∇ = Jᵀf normalised; q̇ = ½ q ⊗ ω − β ∇/|∇|. mag_ref = "correct" (default) follows those
// equations; "xio2011" reproduces the widely copied C code, whose reference field is half its size
// (used only for the BROAD regression). precision = "float32" runs every operation in single
// precision in the C code's order (default double: the same equations rearranged for speed, see
// madgwick_step_d in madgwick.cpp — an unnormalised homogeneous state and the gradient Jᵀf in
// vector form; equal to the textbook step to round-off). `init` picks the start (XioInit below):
// init = broad_example, mag_ref = xio2011, precision = float32 and beta = 0.12 reproduce BROAD's
// published numbers (tests/fusion/test_broad_data.cpp).
#pragma once

#include "algorithms/fusion/filter3d_common.hpp"

namespace imubench {

/// How the x-io-style filters (madgwick, mahony) start when reset() gives no attitude (`init`):
///   triad          the first sample's TRIAD attitude (default; quat_from_acc_mag);
///   broad_example  the start of the BROAD example code (process_data.py, quatFromAccMag): the
///                  matrix with columns x = (â × −m) × â, y = â × x, z = â (normalised), whose
///                  quaternion is written into the filter's native state. That matrix holds the
///                  earth axes in body coordinates, i.e. it is the transpose of an attitude: a start
///                  4–13° off the truth on the BROAD trials, behind BROAD's published Mahony and
///                  Madgwick numbers (docs/orientation-references.md). Without a magnetometer sample it
///                  starts as triad (the example code has no 6D start);
///   identity       the C code's own start, q = (1, 0, 0, 0) in the native NWU frame.
enum class XioInit { triad, broad_example, identity };

/// Options the x-io-style filters share.
struct XioFilterParams : Filter3DCommonParams {
  enum class Precision { float64, float32 };
  /// "double" (float64, default) or "float32": single precision throughout in the C code's order (the
  /// BROAD regression's compatibility mode).
  Precision precision = Precision::float64;
  /// Start when reset() gives no attitude: "triad" (default), "broad_example" or "identity" (see XioInit).
  XioInit init = XioInit::triad;
};

#define IMUBENCH_XIO_COMMON_FIELDS(P)                                                                                                      \
  IMUBENCH_3D_COMMON_FIELDS(P),                                                                                                            \
      choice<P>("precision", &P::precision,                                                                                                \
                {{"double", XioFilterParams::Precision::float64}, {"float32", XioFilterParams::Precision::float32}},                       \
                "arithmetic precision"),                                                                                                   \
      choice<P>("init", &P::init, {{"triad", XioInit::triad}, {"broad_example", XioInit::broad_example}, {"identity", XioInit::identity}}, \
                "start without a given attitude: first-sample TRIAD (default), BROAD example "                                             \
                "code's (transposed) start, or the native identity")

/// The state the x-io-style filters share: the native-frame quaternion in both precisions (one is
/// used, per `precision`), initialised from reset() or, per `init`, from the first sample.
struct NativeAttitude {
  double d[4] = {1, 0, 0, 0};
  float f[4] = {1, 0, 0, 0};
  bool started = false;
  XioInit init = XioInit::triad;
  explicit NativeAttitude(XioInit how) : init(how) {}
  /// reset(): the given ENU attitude (normalised) or, without one, the identity (init = identity)
  /// or wait for the first sample.
  void reset(const Quat* initial_enu);
  /// First update(): start per `init` from (a, m) unless reset() gave an attitude.
  void start(const Vec3& a, const Vec3* m);
  /// Current attitude in ENU from the double or the float state.
  Quat enu(bool f32) const;

 private:
  void set(const Quat& q_enu);
  void set_native(const Quat& q_nwu);
};

/// madgwick's double state: n ∝ q_NWU, not renormalised step to step (q = r n), with N = |n|² and
/// r = 1/|n| formed when n is (the next step starts from them).
struct MadgwickDoubleState {
  double n[4] = {1, 0, 0, 0};
  double N = 1.0, r = 1.0;
};

class Madgwick : public Filter3D {
 public:
  struct Params : XioFilterParams {
    /// Gradient step β (rad/s), default 0.1 (BROAD TAGP 0.12).
    double beta = 0.1;
    enum class MagRef { correct, xio2011 };
    /// "correct" (default) or "xio2011" (half-size field reference of the C code; BROAD regression only).
    MagRef mag_ref = MagRef::correct;
  };
  static const ParamTable<Params>& param_table();
  explicit Madgwick(const Params& p);
  /// Its batch loop is benchmarked beside streaming, and its float32 BROAD form against BROAD's C.
  static Descriptor describe();

  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override;
  /// The gradient step, constant (the filter has no adaptive gain).
  struct Internals {
    double beta = 0.0;  ///< β (rad/s)
    template <class F>
    void each(F&& f) const {
      f("beta", beta);
    }
  };
  Internals internals() const { return {p_.beta}; }
  Diagnostics diagnostics() const override { return diagnostics_of(internals()); }

  /// The gradient Jᵀf (unnormalised) at q for unit a, m (MARG; m == nullptr: IMU), native frame.
  /// Exposed for the Jacobian test; b_scale = 1 (correct) or 0.5 (xio2011).
  static Eigen::Vector4d gradient(const Eigen::Vector4d& q, const Vec3& a, const Vec3* m, double b_scale);

 protected:
  /// A loop over the series calling the step directly; the same numbers as run_streaming.
  FilterOutput run_batch(const ImuSeries& series, bool with_q, bool with_angle) override;

 private:
  void step(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt);
  Params p_;
  double b_scale_;
  bool f32_;
  /// ds_ and qe_ from the start attitude st_.d.
  void start_double();
  NativeAttitude st_;  ///< the start attitude (TRIAD or reset) and the float32 state
  MadgwickDoubleState ds_;
  double qe_[4] = {1, 0, 0, 0};  ///< the double path's output, ENU [w x y z] (unit: r n rotated)
};

/// ENU <-> the native NWU frame of the x-io-style filters: q_ENU = q_z(+90°) ⊗ q_NWU, written out
/// (the products with the zero components dropped: the same bits as the quaternion product, inlined
/// into the filters' loops).
inline Quat nwu_to_enu(const Quat& q) {
  const double c = 0.70710678118654757;  // √½
  return Quat(c * q.w() - c * q.z(), c * q.x() - c * q.y(), c * q.y() + c * q.x(), c * q.z() + c * q.w());
}
inline Quat enu_to_nwu(const Quat& q) {
  const double c = 0.70710678118654757;
  return Quat(c * q.w() + c * q.z(), c * q.x() + c * q.y(), c * q.y() - c * q.x(), c * q.z() - c * q.w());
}

}  // namespace imubench
