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
      choice<Params>("norm", &Params::norm, {{"sum", Norm::sum}, {"mean", Norm::mean}, {"pyshoe", Norm::pyshoe}},
                     "unnormalised sum, normalised C_ij, or pyshoe's form"),
      choice<Params>("space", &Params::space, {{"scalar", Space::scalar}, {"vec3", Space::vec3}},
                     "distances on the scalar input or on the acceleration vector"),
      detection::input_choice<Params>(&Params::input),
      detection::align_choice<Params>(&Params::align, "buffer"),
      detection::units_choice<Params>(&Params::units)};
  return t;
}

Mbgtd::Mbgtd(const Params& p) : p_(p) {}

std::vector<double> Mbgtd::score(const ImuSeries& series) const {
  const auto s = detection::to_detector_units(series, p_.units, "mbgtd");
  const std::size_t n = static_cast<std::size_t>(p_.window);
  const auto v = p_.space == Space::vec3 ? detection::mbgtd_statistic(s.acc, n, p_.norm)
                                         : detection::mbgtd_statistic(detection::scalar_input(s, p_.input), n, p_.norm);
  using detection::BufferMap;
  if (p_.align == detection::Align::centre) return detection::map_buffers(v, n, s.size(), BufferMap::centre);
  if (p_.norm == Norm::pyshoe) return detection::map_buffers(v, n, s.size(), BufferMap::start, 1.0);
  return detection::map_buffers(v, n, s.size(), BufferMap::end, 0.0);
}

}  // namespace imubench
