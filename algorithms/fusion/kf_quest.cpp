#include "algorithms/fusion/kf_quest.hpp"

namespace imubench {

const ParamTable<KfQuest::Params>& KfQuest::param_table() {
  static const ParamTable<Params> t{IMUBENCH_KF_COMMON_FIELDS(Params), IMUBENCH_QUEST_ANGLE_FIELDS(Params)};
  return t;
}

namespace {
Kf::Params kf_part(const KfCommonParams& c) {
  Kf::Params k;
  static_cast<KfCommonParams&>(k) = c;
  return k;
}
}  // namespace

KfQuest::KfQuest(const Params& p) : Kf(kf_part(p)), quest_(p, conv_) {}

void KfQuest::prepare(const ImuSeries& s) { var_.set_record(quest_.record_variances(s)); }

void KfQuest::reset(double fs_hz, const Quat* initial) {
  Kf::reset(fs_hz, initial);
  quest_.reset();
}

void KfQuest::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  step(limb_rate_dps(gyr_b, conv_), quest_.update(gyr_b, acc_b, mag_b, dt), dt, common_.alpha, common_.beta);
}

}  // namespace imubench
