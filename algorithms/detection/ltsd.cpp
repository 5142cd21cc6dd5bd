#include "algorithms/detection/ltsd.hpp"

#include "algorithms/detection/detection_input.hpp"
#include "algorithms/detection/spectral_common.hpp"

namespace imubench {

const ParamTable<Ltsd::Params>& Ltsd::param_table() {
  static const ParamTable<Params> t{
      integer("window", &Params::window, 2, 1e6, "samples", "frame length W (default 14)"),
      integer("hop", &Params::hop, 1, 1e6, "samples", "frame advance H, 1..W: the thesis's Overlap (default 2)"),
      real("threshold", &Params::threshold, -1e3, 1e3, "dB", "decision threshold (default 5.42, thesis real optimum)"),
      integer("order", &Params::order, 0, 1000, "frames", "long-term envelope order (default 8)"),
      choice("envelope", &Params::envelope, {"causal", "symmetric"}, "envelope frames [f-order, f] or [f-order, f+order]"),
      choice("input", &Params::input, {"acc", "sum", "prod", "gyr"}, "scalar input |a|, |a|+|w|, |a||w|, |w|"),
      integer("nfft", &Params::nfft, 2, 1 << 20, "bins", "FFT size, even, >= W (default 512)"),
      integer("init_frames", &Params::init_frames, 1, 1e6, "frames", "initial noise frames (default 1)"),
      real("alpha", &Params::alpha, 0.0, 1.0, "", "noise update factor (default 0.98)"),
      choice("noise_update", &Params::noise_update, {"gated", "frozen"}, "noise update on inactive frames, or none"),
      choice("align", &Params::align, {"centre", "authors"}, "frame-to-sample mapping (spec-detection §2.4)"),
      choice("units", &Params::units, {"g_dps", "si"}, "detector units: g and deg/s, or m/s^2 and rad/s")};
  return t;
}

Ltsd::Ltsd(const Params& p) : p_(p) {
  if (p_.hop > p_.window) throw ParamError("ltsd: hop must not exceed window");
  if (p_.nfft < p_.window || p_.nfft % 2 != 0) throw ParamError("ltsd: nfft must be even and >= window");
}

namespace {

detection::SpectralConfig config(const Ltsd::Params& p_) {
  detection::SpectralConfig c;
  c.window = static_cast<std::size_t>(p_.window);
  c.hop = static_cast<std::size_t>(p_.hop);
  c.nfft = static_cast<std::size_t>(p_.nfft);
  c.init_frames = static_cast<std::size_t>(p_.init_frames);
  c.order = static_cast<std::size_t>(p_.order);
  c.symmetric = p_.envelope == "symmetric";
  c.gated = p_.noise_update == "gated";
  c.alpha = p_.alpha;
  c.align = p_.align;
  return c;
}

std::unique_ptr<detection::SpectralCache> make_cache(const ImuSeries& series, const Ltsd::Params& p) {
  const auto s = detection::to_detector_units(series, p.units, "ltsd");
  return std::make_unique<detection::SpectralCache>(detection::scalar_input(s, p.input), config(p));
}

}  // namespace

std::vector<double> Ltsd::score(const ImuSeries& series) const { return make_cache(series, p_)->score_at(p_.threshold); }

std::vector<Confusion> Ltsd::sweep(const ImuSeries& series, const std::vector<std::uint8_t>& reference,
                                  const std::vector<double>& thresholds) const {
  return make_cache(series, p_)->sweep(reference, thresholds);
}

std::unique_ptr<ScoreCache> Ltsd::prepare(const ImuSeries& series) const { return make_cache(series, p_); }

}  // namespace imubench
