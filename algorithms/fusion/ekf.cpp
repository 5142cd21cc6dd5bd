#include "algorithms/fusion/ekf.hpp"

namespace imubench {

const ParamTable<Ekf::Params>& Ekf::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_EKF_COMMON_FIELDS(Params),
      real<Params>("sigma_w", &Params::sigma_w, 1e-9, 1e6, "rad/s", "gyro noise; default 0.02"),
      real<Params>("sigma_obs", &Params::sigma_obs, 1e-9, 1e6, "", "unit-vector measurement noise; default 0.01")};
  return t;
}

Ekf::Ekf(const Params& p) : Filter3D(p), p_(p), ekf_(p, EkfAttitude::Measurement::vectors) {}

}  // namespace imubench
