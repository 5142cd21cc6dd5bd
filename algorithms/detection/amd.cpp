#include "algorithms/detection/amd.hpp"

#include "algorithms/core/conventions.hpp"
#include "algorithms/detection/magnitude_window.hpp"

namespace imubench {

Descriptor Amd::describe() {
  return detection::magnitude_descriptor();
}

const ParamTable<Amd::Params>& Amd::param_table() {
  static const ParamTable<Params> t{
      integer("window", &Params::window, 2, 1e6, "samples", "moving-window length W (default 86, thesis real optimum)"),
      real("var_acc", &Params::var_acc, 1e-30, 1e30, "g^2 | (m/s^2)^2", "accelerometer variance sigma_a^2 (default 0.009 g^2)"),
      real("threshold", &Params::threshold, -1.0, 1e30, "score",
           "decision threshold; -1 = form default (sum 1.0, olivares2015 0.0011)"),
      real("gravity_m_s2", &Params::gravity_m_s2, 0.0, 100.0, "m/s^2", "gravity magnitude g (default 9.80665)"),
      choice("form", &Params::form, {"sum", "olivares2015"}, "sum: Skog windowed sum; olivares2015: authors' per-sample form"),
      choice("align", &Params::align, {"centre", "authors", "block"}, "window-to-sample mapping (spec-detection §2.1)"),
      choice("units", &Params::units, {"g_dps", "si"}, "detector units: g and deg/s, or m/s^2 and rad/s")};
  return t;
}

Amd::Amd(const Params& p) : p_(p) {}

double Amd::threshold() const {
  if (p_.threshold >= 0.0) return p_.threshold;
  return p_.form == "olivares2015" ? 0.0011 : 1.0;
}

std::vector<double> Amd::score(const ImuSeries& series) const {
  const auto s = detection::to_detector_units(series, p_.units, "amd");
  detection::MagnitudeConfig c;
  c.kind = detection::MagnitudeKind::amd;
  c.window = static_cast<std::size_t>(p_.window);
  c.form = p_.form;
  c.align = p_.align;
  c.var_acc = p_.var_acc;
  c.gravity = detection::gravity_in_units(p_.gravity_m_s2, p_.units);
  c.g_unit = detection::gravity_in_units(kStandardGravity, p_.units);
  return detection::magnitude_score(s, c);
}

}  // namespace imubench
