// FSD: frame spectral divergence (thesis proposal of A. Olivares, after the spectral-divergence
// voice activity detectors of Ramírez et al., Speech Communication 42, 2004),
// docs/studies/detection.md#spectral-detectors-fsd-and-ltsd:
// V(f) = 10 log10((2/NFFT) sum_l X^2(l,f) / N^2(l)) on Hamming frames of the scalar input, with the
// noise spectrum N gated-updated on inactive frames (default; the score then depends on the
// threshold, see prepare()/sweep()) or frozen. The engine is shared with ltsd (spectral_common).
#pragma once

#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/detection/spectral_common.hpp"

namespace imubench {

class Fsd final : public detection::SpectralDetector {
 public:
  struct Params : detection::SpectralParams {
    /// Frame length W (samples, >= 2). Default 20 (authors' 2015 setting = thesis real optimum).
    int window = 20;
    /// Frame advance H (samples, 1..W): the thesis's "Overlap". Default 19.
    int hop = 19;
    /// Decision threshold (dB). Default 3.24, the thesis's real-data optimum.
    double threshold = 3.24;
  };
  static const ParamTable<Params>& param_table();
  static Descriptor describe();
  explicit Fsd(const Params& p) : SpectralDetector("fsd", p, p.window, p.hop, p.threshold, 0, false) {}
};

}  // namespace imubench
