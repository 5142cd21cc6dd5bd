// ekf_gated — the ekf of docs/studies/orientation.md#quaternion-ekf with two (σ_w, σ_obs) sets,
// smooth and intense, switched per sample by the gating marker
// (docs/studies/orientation.md#gated-fusion-inmed-2014; default fsd, γ = 6 dB, align = "authors";
// or "oracle"): the INMED 2014 "G-EKF" row (Olivares et al., "Using frequency analysis to improve
// the precision of human body posture algorithms"). RECONSTRUCTION of the defaults: smooth = ekf's
// (0.02, 0.01), intense = (0.02, 0.1); the tuner sets both. Without prepare() the smooth set is
// used.
#pragma once

#include "algorithms/fusion/ekf_gated_common.hpp"

namespace imubench {

class EkfGated : public EkfGatedBase {
 public:
  struct Params : EkfCommonParams, MarkerParams, EkfGatedSets {};
  static const ParamTable<Params>& param_table();
  EkfGated(const Params& p, const DetectorFactory& detectors)
      : EkfGatedBase(p, p, p, EkfAttitude::Measurement::vectors, 0.3, 0.9, detectors) {}
};

}  // namespace imubench
