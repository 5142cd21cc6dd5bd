// The two (σ_w, σ_obs) sets and the marker of ekf_gated and ekf_quest_gated: two (σ_w, σ_obs) sets
// switched by the gating marker (docs/studies/orientation.md#gated-fusion-inmed-2014). Not an
// algorithm itself (no registry line).
#pragma once

#include "algorithms/fusion/ekf_common.hpp"
#include "algorithms/fusion/gated_marker.hpp"

namespace imubench {

struct EkfGatedSets {
  /// Smooth-motion gyro noise σ_w1 (rad/s).
  double sigma_w1 = 0.02;
  /// Smooth-motion measurement noise σ_obs1.
  double sigma_obs1 = 0.01;
  /// Intense-motion gyro noise σ_w2 (rad/s).
  double sigma_w2 = 0.02;
  /// Intense-motion measurement noise σ_obs2 (larger: the accelerometer carries linear acceleration).
  double sigma_obs2 = 0.1;
};

#define IMUBENCH_EKF_GATED_FIELDS(P)                                                                \
  real<P>("sigma_w1", &P::sigma_w1, 1e-9, 1e6, "rad/s", "smooth-motion gyro noise"),               \
      real<P>("sigma_obs1", &P::sigma_obs1, 1e-9, 1e6, "", "smooth-motion measurement noise"),     \
      real<P>("sigma_w2", &P::sigma_w2, 1e-9, 1e6, "rad/s", "intense-motion gyro noise"),          \
      real<P>("sigma_obs2", &P::sigma_obs2, 1e-9, 1e6, "", "intense-motion measurement noise")

/// Base of the gated EKFs: the marker runs in prepare(); each sample uses the set it selects.
class EkfGatedBase : public Filter3D {
 public:
  EkfGatedBase(const EkfCommonParams& c, const MarkerParams& m, const EkfGatedSets& s, EkfAttitude::Measurement meas, double a1, double a2,
               const DetectorFactory& detectors)
      : Filter3D(c), sets_(s), marker_(m, detectors), ekf_(c, meas, a1, a2) {}
  void prepare(const ImuSeries& series) override { marker_.prepare(series); }
  void reset(double /*fs_hz*/, const Quat* initial) override {
    ekf_.reset(initial);
    marker_.reset();
  }
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override {
    const EkfNoise n = marker_.next() != 0 ? EkfNoise{sets_.sigma_w2, sets_.sigma_obs2} : EkfNoise{sets_.sigma_w1, sets_.sigma_obs1};
    ekf_.update(gyr_b, acc_b, mag_or_null(mag_b), dt, n);
  }
  Quat q_eb() const override { return ekf_.q_eb(); }
  std::vector<SharedInput> shared_inputs() override { return {marker_.shared_input()}; }
  /// The EKF's state and the marker's.
  struct Internals : EkfInternals {
    MarkerInternals marker;
    template <class F>
    void each(F&& f) const {
      EkfInternals::each(f), marker.each(f);
    }
  };
  Internals internals() const { return {{ekf_.p_trace()}, marker_.internals()}; }
  Diagnostics diagnostics() const override { return diagnostics_of(internals()); }

 protected:
  EkfAttitude& attitude() { return ekf_; }

 private:
  EkfGatedSets sets_;
  GatedMarker marker_;
  EkfAttitude ekf_;
};

}  // namespace imubench
