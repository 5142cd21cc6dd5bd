// LTSD: long-term spectral divergence (thesis proposal of A. Olivares, after Ramírez et al.,
// "Efficient voice activity detection algorithms using long-term speech information", Speech
// Communication 42, 2004), spec-detection §2.4: V(f) = 10 log10((2/NFFT) sum_l E^2(l,f)/N^2(l)) with
// the long-term envelope E(l,f) = max_{j in J(f)} X(l,j) of order 8, causal J = [f-8, f] by default
// (the authors' no-delay choice), symmetric [f-8, f+8] (the thesis formula) as an option; gated
// noise update by default (the score depends on the threshold).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "algorithms/core/detector.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Ltsd final : public MotionDetector {
 public:
  struct Params {
    /// Frame length W (samples, >= 2). Default 14 (authors' 2015 setting = thesis real optimum).
    int window = 14;
    /// Frame advance H (samples, 1..W): the thesis's "Overlap". Default 2.
    int hop = 2;
    /// Decision threshold (dB). Default 5.42, the thesis's real-data optimum.
    double threshold = 5.42;
    /// Envelope order (frames). Default 8; 0 makes ltsd equal fsd.
    int order = 8;
    /// "causal" (J = [f-order, f], default) or "symmetric" (J = [f-order, f+order]).
    std::string envelope = "causal";
    /// Scalar input: "acc", "sum", "prod", "gyr" (detector units). Default acc.
    std::string input = "acc";
    /// FFT size (zero padding, even, >= W). Default 512.
    int nfft = 512;
    /// Frames averaged into the initial noise spectrum (scored 0 dB, inactive). Default 1.
    int init_frames = 1;
    /// Noise update factor alpha. Default 0.98.
    double alpha = 0.98;
    /// "gated" (default) or "frozen".
    std::string noise_update = "gated";
    /// Frame -> sample: "centre" (default) or "authors".
    std::string align = "centre";
    /// "g_dps" (default) or "si".
    std::string units = "g_dps";
  };
  static const ParamTable<Params>& param_table();
  explicit Ltsd(const Params& p);

  std::vector<double> score(const ImuSeries& series) const override;
  double threshold() const override { return p_.threshold; }
  bool threshold_dependent() const override { return p_.noise_update == "gated"; }
  std::vector<Confusion> sweep(const ImuSeries& series, const std::vector<std::uint8_t>& reference,
                               const std::vector<double>& thresholds) const override;
  std::unique_ptr<ScoreCache> prepare(const ImuSeries& series) const override;

 private:
  Params p_;
};

}  // namespace imubench
