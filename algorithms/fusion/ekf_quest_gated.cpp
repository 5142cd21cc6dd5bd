#include "algorithms/fusion/ekf_quest_gated.hpp"

namespace imubench {

const ParamTable<EkfQuestGated::Params>& EkfQuestGated::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_EKF_COMMON_FIELDS(Params), IMUBENCH_EKF_GATED_FIELDS(Params), IMUBENCH_MARKER_FIELDS(Params),
      real<Params>("a1", &Params::a1, 0.0, 1e6, "", "QUEST accelerometer weight; default 0.3"),
      real<Params>("a2", &Params::a2, 0.0, 1e6, "", "QUEST magnetometer weight; default 0.9")};
  return t;
}

}  // namespace imubench
