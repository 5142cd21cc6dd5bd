// LTSD: long-term spectral divergence (thesis proposal of A. Olivares, after Ramírez et al.,
// "Efficient voice activity detection algorithms using long-term speech information", Speech
// Communication 42, 2004), docs/studies/detection.md#spectral-detectors-fsd-and-ltsd: V(f) = 10
// log10((2/NFFT) sum_l E^2(l,f)/N^2(l)) with the long-term envelope E(l,f) = max_{j in J(f)} X(l,j)
// of order 8, causal J = [f-8, f] by default (the authors' no-delay choice), symmetric [f-8, f+8]
// (the thesis formula) as an option; gated noise update by default (the score depends on the
// threshold). The engine is shared with fsd.
#pragma once

#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/detection/spectral_common.hpp"

namespace imubench {

class Ltsd final : public detection::SpectralDetector {
 public:
  enum class Envelope { causal, symmetric };
  struct Params : detection::SpectralParams {
    /// Frame length W (samples, >= 2). Default 14 (authors' 2015 setting = thesis real optimum).
    int window = 14;
    /// Frame advance H (samples, 1..W): the thesis's "Overlap". Default 2.
    int hop = 2;
    /// Decision threshold (dB). Default 5.42, the thesis's real-data optimum.
    double threshold = 5.42;
    /// Envelope order (frames). Default 8; 0 makes ltsd equal fsd.
    int order = 8;
    /// causal (J = [f-order, f], default) or symmetric (J = [f-order, f+order]).
    Envelope envelope = Envelope::causal;
  };
  static const ParamTable<Params>& param_table();
  static Descriptor describe();
  explicit Ltsd(const Params& p) : SpectralDetector("ltsd", p, p.window, p.hop, p.threshold, p.order, p.envelope == Envelope::symmetric) {}
};

}  // namespace imubench
