// The quaternion EKF shared by ekf, ekf_quest, ekf_gated and ekf_quest_gated
// (docs/studies/orientation.md#quaternion-ekf): state q = [w x y z] (q_eb, ENU), covariance P
// (4×4). Not an algorithm itself (no registry line). Predict q⁻ = Φ q with the exact rotation Φ =
// cos(|ω|dt/2) I4 + sin(|ω|dt/2)/|ω| Ω(ω), Q = σ_w² (dt/2)² Ξ(q)Ξ(q)ᵀ; measurement either the unit
// vectors [â; m̂] with h(q) = [R(q)ᵀe_z; R(q)ᵀm_e] and its analytic Jacobian, or a QUEST quaternion
// with H = I4; after each update q is normalised and P ← J P Jᵀ with the normalisation Jacobian J =
// (I − q̂q̂ᵀ)/|q|.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <limits>
#include <string>

#include "algorithms/core/types.hpp"
#include "algorithms/fusion/filter3d_common.hpp"

namespace imubench {

/// R(q)ᵀ v in the homogeneous quadratic form (equals the rotation for unit q) and its 3×4 Jacobian.
Vec3 ekf_rotate_t(const Eigen::Vector4d& q, const Vec3& v);
Eigen::Matrix<double, 3, 4> ekf_rotate_t_jacobian(const Eigen::Vector4d& q, const Vec3& v);

struct QuatEkf {
  Eigen::Vector4d q{1.0, 0.0, 0.0, 0.0};
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity() * 0.1;

  void init(const Quat& q0, double p0);
  void predict(const Vec3& omega_b, double dt, double sigma_w);
  /// Vector update: a (unit, body), optional m (unit, body) against references e_z and m_e.
  void update_vectors(const Vec3& a, const Vec3* m, const Vec3& m_e, double sigma_obs);
  /// Quaternion update with H = I4 (z is sign-aligned with q here).
  void update_quat(const Quat& z, double sigma_obs);
  Quat quat() const { return Quat(q[0], q[1], q[2], q[3]); }

 private:
  void normalise();
};

/// Options of every EKF variant (docs/studies/orientation.md#quaternion-ekf).
struct EkfCommonParams : Filter3DCommonParams {
  /// Initial covariance P0 = p0 I4 (ukf: p0 I3 in rad² of the error rotation), default 0.1
  /// (docs/studies/orientation.md#quaternion-ekf).
  double p0 = 0.1;
  /// Magnetic dip I (deg); NaN (default) = mean of angle(â, m̂) − 90° over the first dip_window_s.
  double dip_deg = std::numeric_limits<double>::quiet_NaN();
  /// Dip estimation window (s), default 1 (docs/studies/orientation.md#triad-and-quest).
  double dip_window_s = 1.0;
};

#define IMUBENCH_EKF_COMMON_FIELDS(P)                                                                   \
  IMUBENCH_3D_COMMON_FIELDS(P),                                                                         \
      real<P>("p0", &P::p0, 1e-12, 1e6, "", "initial covariance P0 = p0 I (I4; ukf: I3 rad^2); default 0.1"), \
      real<P>("dip_deg", &P::dip_deg, -90.0, 90.0, "deg", "magnetic dip; NaN = estimated"),            \
      real<P>("dip_window_s", &P::dip_window_s, 0.0, 1e6, "s", "dip estimation window; default 1")

/// Earth-frame field reference m_e = [0, cos I, −sin I] (ENU) for the vector measurements: the dip I
/// given, or (NaN) the running mean of angle(â, m̂) − 90° over the first window_s seconds
/// (docs/studies/orientation.md#triad-and-quest).
class DipReference {
 public:
  DipReference(double dip_deg, double window_s) : dip_deg_(dip_deg), window_s_(window_s) {}
  void reset() { t_ = 0.0, sum_ = 0.0, n_ = 0; }
  /// a, m: unit vectors of this sample; dt its period. Returns m_e.
  Vec3 update(const Vec3& a, const Vec3& m, double dt);

 private:
  double dip_deg_, window_s_;
  double t_ = 0.0, sum_ = 0.0;
  int n_ = 0;
};

/// The state the EKF variants and ukf report.
struct EkfInternals {
  double p_trace = 0.0;  ///< trace of the covariance P (ekf: of q, 4×4; ukf: of the error rotation, 3×3, rad²)
  template <class F>
  void each(F&& f) const {
    f("p_trace", p_trace);
  }
};

/// One (σ_w, σ_obs) set.
struct EkfNoise {
  double sigma_w, sigma_obs;
};

/// The EKF with its initialisation (first acc/mag triad, or the given attitude), dip estimate and
/// measurement choice: what each registered EKF variant runs per sample with its noise set.
class EkfAttitude {
 public:
  enum class Measurement { vectors, quest };
  EkfAttitude(const EkfCommonParams& p, Measurement meas, double a1 = 0.3, double a2 = 0.9);
  void reset(const Quat* initial);
  /// m: magnetometer sample or nullptr (6d / none).
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* m, double dt, const EkfNoise& n);
  Quat q_eb() const { return ekf_.quat(); }
  double p_trace() const { return ekf_.P.trace(); }

  /// Quest measurement: the QUEST attitudes of a series' samples as update() computes them (with a
  /// field; other samples hold identity and are not read), use_mag as the filter passes m. They do
  /// not depend on the noise parameters or the state, so many parameter sets can share them.
  std::shared_ptr<const std::vector<Quat>> quest_measurements(const ImuSeries& s, bool use_mag) const;
  /// Names what quest_measurements depends on (weights, dip settings).
  std::string quest_key() const;
  /// The run after the next reset() takes its QUEST attitudes from z (of the same series) instead of
  /// solving QUEST per sample.
  void preset_quest(std::shared_ptr<const std::vector<Quat>> z) { preset_ = std::move(z); }
  /// The QUEST attitudes as a filter's shared input (OrientationFilter::shared_inputs).
  SharedInput quest_input(bool use_mag);

 private:
  EkfCommonParams p_;
  Measurement meas_;
  double a1_, a2_;
  QuatEkf ekf_;
  DipReference dip_;
  bool started_ = false;
  std::shared_ptr<const std::vector<Quat>> preset_, quest_z_;  // preset_ -> quest_z_ at reset()
  std::size_t k_ = 0;                                           // sample index since reset()
};

}  // namespace imubench
