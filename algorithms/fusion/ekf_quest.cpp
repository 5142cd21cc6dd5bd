#include "algorithms/fusion/ekf_quest.hpp"

namespace imubench {

const ParamTable<EkfQuest::Params>& EkfQuest::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_EKF_COMMON_FIELDS(Params),
      real<Params>("sigma_w", &Params::sigma_w, 1e-9, 1e6, "rad/s", "gyro noise; default 0.1"),
      real<Params>("sigma_obs", &Params::sigma_obs, 1e-9, 1e6, "", "quaternion measurement noise; default 0.01"),
      real<Params>("a1", &Params::a1, 0.0, 1e6, "", "QUEST accelerometer weight; default 0.3"),
      real<Params>("a2", &Params::a2, 0.0, 1e6, "", "QUEST magnetometer weight; default 0.9")};
  return t;
}

}  // namespace imubench
