// ekf_quest_gated — ekf_quest with two (σ_w, σ_obs) sets switched by the gating marker
// (docs/studies/orientation.md#gated-fusion-inmed-2014): the INMED 2014 "G-EKF (QUEST)" row
// (Olivares et al.). RECONSTRUCTION of the defaults: smooth = ekf_quest's (0.1, 0.01), intense =
// (0.1, 0.1). Without prepare() the smooth set is used.
#pragma once

#include "algorithms/fusion/ekf_gated_common.hpp"

namespace imubench {

class EkfQuestGated : public EkfGatedBase {
 public:
  struct Params : EkfCommonParams, MarkerParams, EkfGatedSets {
    /// QUEST accelerometer weight a1, default 0.3 (INMED start).
    double a1 = 0.3;
    /// QUEST magnetometer weight a2, default 0.9 (INMED start).
    double a2 = 0.9;
    Params() { sigma_w1 = 0.1, sigma_obs1 = 0.01, sigma_w2 = 0.1, sigma_obs2 = 0.1; }
  };
  static const ParamTable<Params>& param_table();
  EkfQuestGated(const Params& p, const DetectorFactory& detectors)
      : EkfGatedBase(p, p, p, EkfAttitude::Measurement::quest, p.a1, p.a2, detectors) {}
  std::vector<SharedInput> shared_inputs() override { return {EkfGatedBase::shared_inputs().front(), attitude().quest_input(uses_mag())}; }
};

}  // namespace imubench
