#include "algorithms/detection/mbcd.hpp"

#include "algorithms/detection/detection_input.hpp"
#include "algorithms/detection/memory_common.hpp"

namespace imubench {

Descriptor Mbcd::describe() {
  Descriptor d;
  // The transfer to 200 Hz scales the synthetic optimum's buffer by 5 (W = 20 -> 100).
  d.bench = {{"window=100", {{"window", std::int64_t{100}}}}};
  d.tests.min_daily_accuracy = 0.93;  // a proposal's best input sees the rotation-only bouts
  return d;
}

const ParamTable<Mbcd::Params>& Mbcd::param_table() {
  static const ParamTable<Params> t{
      integer("window", &Params::window, 2, 1e5, "samples", "buffer length N (default 13)"),
      real("lambda", &Params::lambda, 1e-12, 1e12, "input units", "Gaussian kernel bandwidth (default 30)"),
      real("threshold", &Params::threshold, -1e30, 1e30, "nats", "decision threshold (default 3.5e-6, thesis MBCD-ACC)"),
      choice<Params>("form", &Params::form, {{"published", Form::published}, {"olivares2015", Form::olivares2015}},
                     "published CUSUM or the authors' 2015 variant"),
      detection::input_choice<Params>(&Params::input),
      detection::align_choice<Params>(&Params::align, "buffer"),
      detection::units_choice<Params>(&Params::units)};
  return t;
}

Mbcd::Mbcd(const Params& p) : p_(p) {}

std::vector<double> Mbcd::score(const ImuSeries& series) const {
  const auto s = detection::to_detector_units(series, p_.units, "mbcd");
  const auto x = detection::scalar_input(s, p_.input);
  const std::size_t n = static_cast<std::size_t>(p_.window);
  using detection::BufferMap;
  if (p_.form == Form::olivares2015)
    return detection::map_buffers(detection::mbcd_olivares2015(x, n, p_.lambda), n, x.size(), BufferMap::start, 0.0, true);
  const auto v = detection::mbcd_published(x, n, p_.lambda);
  const BufferMap map = p_.align == detection::Align::centre ? BufferMap::centre : BufferMap::start;
  return detection::map_buffers(v, n, x.size(), map, 0.0, true);
}

}  // namespace imubench
