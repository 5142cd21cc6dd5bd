#include "algorithms/detection/ltsd.hpp"

namespace imubench {

Descriptor Ltsd::describe() {
  Descriptor d;
  d.bench = {{"noise_update=frozen", {{"noise_update", std::string("frozen")}}},
             {"envelope=symmetric", {{"envelope", std::string("symmetric")}}}};
  d.tests.min_daily_accuracy = 0.93;  // a proposal's best input sees the rotation-only bouts
  // The authors' one initial noise frame leaves a clean |a| signal's result to its noise draw
  // (docs/studies/detection.md#spectral-detectors-fsd-and-ltsd): the tests average five.
  d.tests.params = {{"init_frames", std::int64_t{5}}};
  return d;
}

const ParamTable<Ltsd::Params>& Ltsd::param_table() {
  static const ParamTable<Params> t{
      integer("window", &Params::window, 2, 1e6, "samples", "frame length W (default 14)"),
      integer("hop", &Params::hop, 1, 1e6, "samples", "frame advance H, 1..W: the thesis's Overlap (default 2)"),
      real("threshold", &Params::threshold, -1e3, 1e3, "dB", "decision threshold (default 5.42, thesis real optimum)"),
      integer("order", &Params::order, 0, 1000, "frames", "long-term envelope order (default 8)"),
      choice<Params>("envelope", &Params::envelope, {{"causal", Envelope::causal}, {"symmetric", Envelope::symmetric}},
                     "envelope frames [f-order, f] or [f-order, f+order]"),
      IMUBENCH_SPECTRAL_FIELDS(Params)};
  return t;
}

}  // namespace imubench
