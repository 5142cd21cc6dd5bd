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
      integer("window", &Params::window, 2, 1e6, "samples", "moving-window length W (default 19, thesis real optimum)"),
      real("var_acc", &Params::var_acc, 1e-30, 1e30, "g^2 | (m/s^2)^2", "accelerometer variance sigma_a^2 (default 0.009 g^2)"),
      real("var_gyr", &Params::var_gyr, 1e-30, 1e30, "(deg/s)^2 | (rad/s)^2", "gyroscope variance sigma_w^2 (default 5 (deg/s)^2)"),
      real("threshold", &Params::threshold, 0.0, 1e30, "score", "decision threshold (default 2.40, thesis real optimum)"),
      real("gravity_m_s2", &Params::gravity_m_s2, 0.0, 100.0, "m/s^2", "gravity magnitude g (default 9.80665)"),
      choice("form", &Params::form, {"sum", "olivares2015"}, "sum: Skog windowed sum; olivares2015: authors' per-sample form"),
      choice("align", &Params::align, {"centre", "authors", "block"}, "window-to-sample mapping (spec-detection §2.1)"),
      choice("units", &Params::units, {"g_dps", "si"}, "detector units: g and deg/s, or m/s^2 and rad/s")};
  return t;
}

Shod::Shod(const Params& p) : p_(p) {}

std::vector<double> Shod::score(const ImuSeries& series) const {
  const auto s = detection::to_detector_units(series, p_.units, "shod");
  detection::MagnitudeConfig c;
  c.kind = detection::MagnitudeKind::shod;
  c.window = static_cast<std::size_t>(p_.window);
  c.form = p_.form;
  c.align = p_.align;
  c.var_acc = p_.var_acc;
  c.var_gyr = p_.var_gyr;
  c.gravity = detection::gravity_in_units(p_.gravity_m_s2, p_.units);
  c.g_unit = detection::gravity_in_units(kStandardGravity, p_.units);
  return detection::magnitude_score(s, c);
}

}  // namespace imubench
