#include "algorithms/detection/amvd.hpp"

#include "algorithms/detection/magnitude_window.hpp"

namespace imubench {

Descriptor Amvd::describe() {
  return detection::magnitude_descriptor();
}

const ParamTable<Amvd::Params>& Amvd::param_table() {
  static const ParamTable<Params> t{
      integer("window", &Params::window, 2, 1e6, "samples", "moving-window length W (default 16, thesis real optimum)"),
      real("var_acc", &Params::var_acc, 1e-30, 1e30, "g^2 | (m/s^2)^2", "accelerometer variance sigma_a^2 (default 1)"),
      real("threshold", &Params::threshold, 0.0, 1e30, "score", "decision threshold (default 0.0173, thesis real optimum)"),
      choice("form", &Params::form, {"sum", "olivares2015"}, "sum: Skog windowed sum; olivares2015: authors' per-sample form"),
      choice("align", &Params::align, {"centre", "authors", "block"}, "window-to-sample mapping (spec-detection §2.1)"),
      choice("units", &Params::units, {"g_dps", "si"}, "detector units: g and deg/s, or m/s^2 and rad/s")};
  return t;
}

Amvd::Amvd(const Params& p) : p_(p) {}

std::vector<double> Amvd::score(const ImuSeries& series) const {
  const auto s = detection::to_detector_units(series, p_.units, "amvd");
  detection::MagnitudeConfig c;
  c.kind = detection::MagnitudeKind::amvd;
  c.window = static_cast<std::size_t>(p_.window);
  c.form = p_.form;
  c.align = p_.align;
  c.var_acc = p_.var_acc;
  return detection::magnitude_score(s, c);
}

}  // namespace imubench
