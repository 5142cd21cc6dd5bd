#include "algorithms/detection/fsd.hpp"

namespace imubench {

Descriptor Fsd::describe() {
  Descriptor d;
  d.bench = {{"noise_update=frozen", {{"noise_update", std::string("frozen")}}}};
  d.tests.min_daily_accuracy = 0.93;  // a proposal's best input sees the rotation-only bouts
  // The authors' one initial noise frame leaves a clean |a| signal's result to its noise draw
  // (docs/studies/detection.md#spectral-detectors-fsd-and-ltsd): the tests average five.
  d.tests.params = {{"init_frames", std::int64_t{5}}};
  return d;
}

const ParamTable<Fsd::Params>& Fsd::param_table() {
  static const ParamTable<Params> t{
      integer("window", &Params::window, 2, 1e6, "samples", "frame length W (default 20)"),
      integer("hop", &Params::hop, 1, 1e6, "samples", "frame advance H, 1..W: the thesis's Overlap (default 19)"),
      real("threshold", &Params::threshold, -1e3, 1e3, "dB", "decision threshold (default 3.24, thesis real optimum)"),
      IMUBENCH_SPECTRAL_FIELDS(Params)};
  return t;
}

}  // namespace imubench
