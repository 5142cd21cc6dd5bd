// extra_tilt — an example of an algorithm added outside algorithms/ (the proof test of
// tests/extra_algorithms/proof_test.sh): a first-order complementary filter of the attitude that
// integrates the gyroscope and pulls it towards the single-frame accelerometer/magnetometer attitude
// with gain k per second (Mahony, Hamel & Pflimlin, IEEE TAC 53(5), 2008, without the bias state).
#pragma once

#include "algorithms/core/filter.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/core/quaternion.hpp"

namespace imubench {

class ExtraTilt final : public OrientationFilter {
 public:
  struct Params {
    /// Correction gain (1/s): the attitude error decays as exp(-k t). Default 1.
    double k = 1.0;
  };
  static const ParamTable<Params>& param_table();
  explicit ExtraTilt(const Params& p) : p_(p) {}

  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override { return q_; }
  bool uses_mag() const override { return true; }

 private:
  Params p_;
  Quat q_ = Quat::Identity();
  bool started_ = false;
};

}  // namespace imubench
