#include "algorithms/fusion/kf_quest_dynamic.hpp"

namespace imubench {

const ParamTable<KfQuestDynamic::Params>& KfQuestDynamic::param_table() {
  static const ParamTable<Params> t{IMUBENCH_KF_GATED_FIELDS(Params), IMUBENCH_MARKER_FIELDS(Params),
                                    IMUBENCH_KF_RUN_FIELDS(Params), IMUBENCH_QUEST_ANGLE_FIELDS(Params)};
  return t;
}

void KfQuestDynamic::prepare(const ImuSeries& s) {
  marker_.prepare(s);
  var_.set_record(quest_.record_variances(s));
}

void KfQuestDynamic::reset(double fs_hz, const Quat* initial) {
  KfDynamic::reset(fs_hz, initial);
  quest_.reset();
}

void KfQuestDynamic::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  gated_step(limb_rate_dps(gyr_b, conv_), quest_.update(gyr_b, acc_b, mag_b, dt), dt);
}

}  // namespace imubench
