#include "algorithms/detection/amd.hpp"

#include "algorithms/core/conventions.hpp"
#include "algorithms/detection/magnitude_window.hpp"

namespace imubench {

const ParamTable<Amd::Params>& Amd::param_table() {
  static const ParamTable<Params> t{
      integer<Params, int>("window", &Params::window, 2, 1e6, "samples", "moving-window length W (default 86, thesis real optimum)"),
      real<Params>("var_acc", &Params::var_acc, 1e-30, 1e30, "g^2 | (m/s^2)^2", "accelerometer variance sigma_a^2 (default 0.009 g^2)"),
      real<Params>("threshold", &Params::threshold, -1.0, 1e30, "score",
                   "decision threshold; -1 = form default (sum 1.0, olivares2015 0.0011)"),
      real<Params>("gravity_m_s2", &Params::gravity_m_s2, 0.0, 100.0, "m/s^2", "gravity magnitude g (default 9.80665)"),
      IMUBENCH_MAGNITUDE_FORM_FIELDS(Params)};
  return t;
}

double Amd::threshold() const {
  if (p_.threshold >= 0.0) return p_.threshold;
  return p_.form == detection::MagnitudeForm::olivares2015 ? 0.0011 : 1.0;
}

}  // namespace imubench
