#include "algorithms/detection/amvd.hpp"

#include "algorithms/detection/magnitude_window.hpp"

namespace imubench {

const ParamTable<Amvd::Params>& Amvd::param_table() {
  static const ParamTable<Params> t{
      integer<Params, int>("window", &Params::window, 2, 1e6, "samples", "moving-window length W (default 16, thesis real optimum)"),
      real<Params>("var_acc", &Params::var_acc, 1e-30, 1e30, "g^2 | (m/s^2)^2", "accelerometer variance sigma_a^2 (default 1)"),
      real<Params>("threshold", &Params::threshold, 0.0, 1e30, "score", "decision threshold (default 0.0173, thesis real optimum)"),
      IMUBENCH_MAGNITUDE_FORM_FIELDS(Params)};
  return t;
}

}  // namespace imubench
