// kf_quest — the kf of docs/studies/orientation.md#kalman-filter with z = the limb angle of the
// QUEST attitude (docs/studies/orientation.md#triad-and-quest) instead of the accelerometer
// projection: the INMED 2014 "KF (QUEST)" row (Olivares et al., "Using frequency analysis to
// improve the precision of human body posture algorithms"). Record variances are those of the QUEST
// angle. In 6d mode (or without magnetometer data) QUEST reduces to the accelerometer tilt, so
// kf_quest equals kf. Unit exception: computes in deg and deg/s like kf; inputs/outputs SI.
#pragma once

#include "algorithms/fusion/kf.hpp"
#include "algorithms/fusion/quest_angle.hpp"

namespace imubench {

class KfQuest : public Kf {
 public:
  struct Params : KfCommonParams, QuestAngleParams {};
  static const ParamTable<Params>& param_table();
  explicit KfQuest(const Params& p);

  bool uses_mag() const override { return quest_.uses_mag(); }
  std::string limb_inputs_key() const override { return quest_.key(); }
  LimbInputs make_inputs(const ImuSeries& series) const override { return quest_.inputs(series); }
  void prepare(const ImuSeries& series) override;
  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;

 private:
  QuestAngle quest_;
};

}  // namespace imubench
