#include "algorithms/detection/shod.hpp"

#include "algorithms/core/conventions.hpp"
#include "algorithms/detection/magnitude_window.hpp"

namespace imubench {

Descriptor Shod::describe() {
  Descriptor d = detection::magnitude_descriptor();
  d.tests.min_daily_accuracy = 0.95;  // acc and gyro: the stance hypothesis sees every bout
  return d;
}

const ParamTable<Shod::Params>& Shod::param_table() {
  static const ParamTable<Params> t{
      integer<Params, int>("window", &Params::window, 2, 1e6, "samples", "moving-window length W (default 19, thesis real optimum)"),
      real<Params>("var_acc", &Params::var_acc, 1e-30, 1e30, "g^2 | (m/s^2)^2", "accelerometer variance sigma_a^2 (default 0.009 g^2)"),
      real<Params>("var_gyr", &Params::var_gyr, 1e-30, 1e30, "(deg/s)^2 | (rad/s)^2", "gyroscope variance sigma_w^2 (default 5 (deg/s)^2)"),
      real<Params>("threshold", &Params::threshold, 0.0, 1e30, "score", "decision threshold (default 2.40, thesis real optimum)"),
      real<Params>("gravity_m_s2", &Params::gravity_m_s2, 0.0, 100.0, "m/s^2", "gravity magnitude g (default 9.80665)"),
      IMUBENCH_MAGNITUDE_FORM_FIELDS(Params)};
  return t;
}

}  // namespace imubench
