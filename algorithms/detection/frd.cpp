#include "algorithms/detection/frd.hpp"

#include <cmath>

#include "algorithms/detection/butterworth.hpp"
#include "algorithms/detection/detection_input.hpp"

namespace imubench {

Descriptor Frd::describe() {
  Descriptor d;
  d.bench = {{"rect=square", {{"rect", std::string("square")}}}};
  // Filter-rectify-detect has no window to align with the bouts: its edges lag by the filters' delay.
  d.tests.min_accuracy = 0.85;
  return d;
}

const ParamTable<Frd::Params>& Frd::param_table() {
  static const ParamTable<Params> t{
      integer("hp_order", &Params::hp_order, 1, 20, "", "high-pass Butterworth order (default 4)"),
      real("hp_hz", &Params::hp_hz, 1e-6, 1e6, "Hz", "high-pass cut-off, < fs/2 (default 0.3)"),
      integer("lp_order", &Params::lp_order, 1, 20, "", "low-pass Butterworth order (default 2)"),
      real("lp_hz", &Params::lp_hz, 1e-6, 1e6, "Hz", "low-pass cut-off, < fs/2 (default 1.0)"),
      choice<Params>("rect", &Params::rect, {{"abs", Rect::abs}, {"square", Rect::square}}, "full-wave rectification"),
      real("threshold", &Params::threshold, -1e30, 1e30, "input units", "decision threshold (default 0.05, reconstruction)"),
      detection::input_choice<Params>(&Params::input),
      detection::units_choice<Params>(&Params::units)};
  return t;
}

Frd::Frd(const Params& p) : p_(p) {}

std::vector<double> Frd::score(const ImuSeries& series) const {
  const auto s = detection::to_detector_units(series, p_.units, "frd");
  auto x = detection::scalar_input(s, p_.input);
  if (x.empty()) return x;
  const auto hp = detection::butterworth_sos(p_.hp_order, p_.hp_hz, series.fs_hz, detection::Pass::high);
  const auto lp = detection::butterworth_sos(p_.lp_order, p_.lp_hz, series.fs_hz, detection::Pass::low);
  x = detection::sos_filtfilt(hp, x);
  for (double& v : x) v = p_.rect == Rect::square ? v * v : std::abs(v);
  return detection::sos_filtfilt(lp, x);
}

}  // namespace imubench
