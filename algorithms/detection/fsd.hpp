// FSD: frame spectral divergence (thesis proposal of A. Olivares, after the spectral-divergence
// voice activity detectors of Ramírez et al., Speech Communication 42, 2004), spec-detection §2.4:
// V(f) = 10 log10((2/NFFT) sum_l X^2(l,f) / N^2(l)) on Hamming frames of the scalar input, with the
// noise spectrum N gated-updated on inactive frames (default; the score then depends on the
// threshold, see prepare()/sweep()) or frozen.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "algorithms/core/detector.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Fsd final : public MotionDetector {
 public:
  struct Params {
    /// Frame length W (samples, >= 2). Default 20 (authors' 2015 setting = thesis real optimum).
    int window = 20;
    /// Frame advance H (samples, 1..W): the thesis's "Overlap". Default 19.
    int hop = 19;
    /// Decision threshold (dB). Default 3.24, the thesis's real-data optimum.
    double threshold = 3.24;
    /// Scalar input: "acc" |a|, "sum" |a|+|w|, "prod" |a||w|, "gyr" |w| (detector units). Default acc.
    std::string input = "acc";
    /// FFT size (zero padding, even, >= W). Default 512.
    int nfft = 512;
    /// Frames averaged into the initial noise spectrum (scored 0 dB, inactive). Default 1.
    int init_frames = 1;
    /// Noise update factor alpha of N <- alpha N + (1-alpha) X. Default 0.98.
    double alpha = 0.98;
    /// "gated" (update on inactive frames, default, as the authors) or "frozen".
    std::string noise_update = "gated";
    /// Frame -> sample: "centre" (nearest frame centre, default) or "authors" (last frame covering).
    std::string align = "centre";
    /// "g_dps" (default) or "si": units of the input magnitudes.
    std::string units = "g_dps";
  };
  static const ParamTable<Params>& param_table();
  explicit Fsd(const Params& p);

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
