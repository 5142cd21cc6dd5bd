#include "algorithms/detection/ared.hpp"

#include "algorithms/detection/magnitude_window.hpp"

namespace imubench {

Descriptor Ared::describe() {
  return detection::magnitude_descriptor();
}

const ParamTable<Ared::Params>& Ared::param_table() {
  static const ParamTable<Params> t{
      integer("window", &Params::window, 2, 1e6, "samples", "moving-window length W (default 8, thesis real optimum)"),
      real("var_gyr", &Params::var_gyr, 1e-30, 1e30, "(deg/s)^2 | (rad/s)^2", "gyroscope variance sigma_w^2 (default 1)"),
      real("threshold", &Params::threshold, 0.0, 1e30, "score", "decision threshold (default 38.3, thesis real optimum)"),
      choice("form", &Params::form, {"sum", "olivares2015"}, "sum: Skog windowed sum; olivares2015: authors' per-sample form"),
      choice("align", &Params::align, {"centre", "authors", "block"}, "window-to-sample mapping (spec-detection §2.1)"),
      choice("units", &Params::units, {"g_dps", "si"}, "detector units: g and deg/s, or m/s^2 and rad/s")};
  return t;
}

Ared::Ared(const Params& p) : p_(p) {}

std::vector<double> Ared::score(const ImuSeries& series) const {
  const auto s = detection::to_detector_units(series, p_.units, "ared");
  detection::MagnitudeConfig c;
  c.kind = detection::MagnitudeKind::ared;
  c.window = static_cast<std::size_t>(p_.window);
  c.form = p_.form;
  c.align = p_.align;
  c.var_gyr = p_.var_gyr;
  return detection::magnitude_score(s, c);
}

}  // namespace imubench
