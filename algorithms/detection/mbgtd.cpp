#include "algorithms/detection/mbgtd.hpp"

#include "algorithms/detection/detection_input.hpp"
#include "algorithms/detection/memory_common.hpp"

namespace imubench {

Descriptor Mbgtd::describe() {
  Descriptor d;
  d.bench = {{"norm=mean", {{"norm", std::string("mean")}}},
             {"norm=pyshoe,space=vec3", {{"norm", std::string("pyshoe")}, {"space", std::string("vec3")}}},
             {"space=vec3", {{"space", std::string("vec3")}}}};
  d.tests.min_daily_accuracy = 0.93;  // a proposal's best input sees the rotation-only bouts
  return d;
}

const ParamTable<Mbgtd::Params>& Mbgtd::param_table() {
  static const ParamTable<Params> t{
      integer("window", &Params::window, 2, 1e5, "samples", "buffer length N (default 13)"),
      real("threshold", &Params::threshold, 0.0, 1e30, "input units (x samples^2 for sum)",
           "decision threshold (default 1.55, thesis MBGTD-ACC)"),
      choice("norm", &Params::norm, {"sum", "mean", "pyshoe"}, "unnormalised sum, normalised C_ij, or pyshoe's form"),
      choice("space", &Params::space, {"scalar", "vec3"}, "distances on the scalar input or on the acceleration vector"),
      choice("input", &Params::input, {"acc", "sum", "prod", "gyr"}, "scalar input |a|, |a|+|w|, |a||w|, |w|"),
      choice("align", &Params::align, {"centre", "authors"}, "buffer-to-sample mapping (docs/studies/detection.md)"),
      choice("units", &Params::units, {"g_dps", "si"}, "detector units: g and deg/s, or m/s^2 and rad/s")};
  return t;
}

Mbgtd::Mbgtd(const Params& p) : p_(p) {}

std::vector<double> Mbgtd::score(const ImuSeries& series) const {
  const auto s = detection::to_detector_units(series, p_.units, "mbgtd");
  const std::size_t n = static_cast<std::size_t>(p_.window);
  std::vector<double> v;
  if (p_.space == "vec3") {
    v = p_.norm == "sum" ? detection::mbgtd_sum(s.acc, n) : detection::mbgtd_normalised(s.acc, n, p_.norm);
  } else {
    const auto x = detection::scalar_input(s, p_.input);
    v = p_.norm == "sum" ? detection::mbgtd_sum(x, n) : detection::mbgtd_normalised(x, n, p_.norm);
  }
  if (p_.align == "centre") return detection::map_buffers(v, n, s.size(), "centre");
  if (p_.norm == "pyshoe") return detection::map_buffers(v, n, s.size(), "start", 1.0);
  return detection::map_buffers(v, n, s.size(), "end", 0.0);
}

}  // namespace imubench
