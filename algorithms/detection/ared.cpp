#include "algorithms/detection/ared.hpp"

#include "algorithms/detection/magnitude_window.hpp"

namespace imubench {

const ParamTable<Ared::Params>& Ared::param_table() {
  static const ParamTable<Params> t{
      integer<Params, int>("window", &Params::window, 2, 1e6, "samples", "moving-window length W (default 8, thesis real optimum)"),
      real<Params>("var_gyr", &Params::var_gyr, 1e-30, 1e30, "(deg/s)^2 | (rad/s)^2", "gyroscope variance sigma_w^2 (default 1)"),
      real<Params>("threshold", &Params::threshold, 0.0, 1e30, "score", "decision threshold (default 38.3, thesis real optimum)"),
      IMUBENCH_MAGNITUDE_FORM_FIELDS(Params)};
  return t;
}

}  // namespace imubench
