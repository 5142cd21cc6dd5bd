// kf_quest_dynamic — kf_dynamic (docs/studies/orientation.md#gated-fusion-inmed-2014) with z = the
// limb angle of the QUEST attitude: the INMED 2014 "G-KF (QUEST)" row (Olivares et al., INMED
// 2014). Marker, switch and sets as kf_dynamic; QUEST weights and dip as kf_quest.
// Unit exception: computes in deg and deg/s like kf; inputs/outputs SI.
#pragma once

#include "algorithms/fusion/kf_dynamic.hpp"
#include "algorithms/fusion/quest_angle.hpp"

namespace imubench {

class KfQuestDynamic : public KfDynamic {
 public:
  struct Params : KfDynamic::Params, QuestAngleParams {};
  static const ParamTable<Params>& param_table();
  KfQuestDynamic(const Params& p, const DetectorFactory& detectors) : KfDynamic(p, detectors), quest_(p, conv_) {}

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
