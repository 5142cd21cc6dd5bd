// Common engine of the spectral proposals fsd and ltsd (thesis of A. Olivares, after Ramírez et
// al.'s long-term spectral divergence VAD, Speech Communication 42, 2004),
// docs/studies/detection.md#spectral-detectors-fsd-and-ltsd:
// Hamming-windowed frames, NFFT-point magnitude spectra (real_fft.hpp), a noise spectrum initialised on
// the first frames and, with `gated` update, adapted on every inactive frame, so the score depends
// on the threshold: the spectra (and the ltsd envelope) are cached once per signal and only the
// O(F NFFT/2) recursion runs per threshold.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/core/detector.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/core/types.hpp"
#include "algorithms/detection/detector_choices.hpp"

namespace imubench::detection {

struct SpectralConfig {
  std::size_t window = 20;      ///< frame length W (samples)
  std::size_t hop = 19;         ///< frame advance H (the thesis's "Overlap")
  std::size_t nfft = 512;       ///< FFT size (zero padding)
  std::size_t init_frames = 1;  ///< frames averaged into the initial noise spectrum
  std::size_t order = 0;        ///< ltsd envelope order (0 = fsd)
  bool symmetric = false;       ///< ltsd envelope over [f-order, f+order] instead of [f-order, f]
  bool gated = true;            ///< noise update on inactive frames (else frozen)
  double alpha = 0.98;          ///< noise update factor
  Align align = Align::centre;  ///< frame -> sample: centre or authors
};

/// Magnitude spectra (NFFT/2 bins per frame) of the frames of x, and the envelope used by V(f).
class SpectralFrames {
 public:
  SpectralFrames(const std::vector<double>& x, const SpectralConfig& c);
  std::size_t frames() const { return frames_; }
  std::size_t bins() const { return bins_; }
  /// V(f) in dB for every frame when deciding at `threshold` (0 dB for the init frames).
  std::vector<double> frame_scores(double threshold) const;
  /// V(f) > threshold for every frame: the decisions of frame_scores, exactly, with a log only for
  /// frames whose mean ratio lies within 1e-9 (relative) of the threshold's (a sweep needs no V).
  std::vector<std::uint8_t> frame_decisions(double threshold) const;
  /// Per-sample score from the frame scores (alignment of the config; uncovered samples 0).
  std::vector<double> to_samples(const std::vector<double>& v) const;
  /// Frame index of each sample, or -1 when no frame covers it (authors' tail).
  const std::vector<std::int64_t>& sample_frame() const { return sample_frame_; }

 private:
  void envelope(std::size_t order, bool symmetric);
  /// The gated recursion: above(f, mean ratio) decides frame f (and may record its V).
  template <class Above>
  void recursion(Above&& above) const;
  SpectralConfig c_;
  std::size_t len_ = 0, w_ = 0, frames_ = 0, bins_ = 0;
  // X(l, f) and, for ltsd, E(l, f) (a direct max over <= 2 order + 1 cached frames), frame-major:
  // default-initialised arrays (large for small hops; every element is written, so no zero fill).
  // E is cached because a sweep runs the recursion for many thresholds.
  std::unique_ptr<float[]> x_, env_;
  std::vector<std::int64_t> sample_frame_;
};

/// ScoreCache over SpectralFrames: one recursion per threshold, confusion counts per frame.
class SpectralCache final : public ScoreCache {
 public:
  SpectralCache(const std::vector<double>& x, const SpectralConfig& c) : f_(x, c) {}
  std::vector<double> score_at(double threshold) const override { return f_.to_samples(f_.frame_scores(threshold)); }
  std::vector<Confusion> sweep(const std::vector<std::uint8_t>& reference,
                               const std::vector<double>& thresholds) const override;

 private:
  SpectralFrames f_;
};

/// The parameters fsd and ltsd share (their window, hop and threshold defaults differ and live in
/// each detector's Params).
struct SpectralParams {
  /// Scalar input: acc |a|, sum |a|+|w|, prod |a||w|, gyr |w| (detector units). Default acc.
  ScalarInput input = ScalarInput::acc;
  /// FFT size (zero padding, even, >= W). Default 512.
  int nfft = 512;
  /// Frames averaged into the initial noise spectrum (scored 0 dB, inactive). Default 1.
  int init_frames = 1;
  /// Noise update factor alpha of N <- alpha N + (1-alpha) X. Default 0.98.
  double alpha = 0.98;
  /// gated (update on inactive frames, default, as the authors) or frozen.
  enum class NoiseUpdate { gated, frozen } noise_update = NoiseUpdate::gated;
  /// Frame -> sample: centre (nearest frame centre, default) or authors (last frame covering).
  Align align = Align::centre;
  /// g_dps (default) or si: units of the input magnitudes.
  Units units = Units::g_dps;
};

/// The ParamTable fields of SpectralParams, for a Params struct P derived from it.
#define IMUBENCH_SPECTRAL_FIELDS(P)                                                                                                   \
  detection::input_choice<P>(&P::input), integer<P, int>("nfft", &P::nfft, 2, 1 << 20, "bins", "FFT size, even, >= W (default 512)"), \
      integer<P, int>("init_frames", &P::init_frames, 1, 1e6, "frames", "initial noise frames (default 1)"),                          \
      real<P>("alpha", &P::alpha, 0.0, 1.0, "", "noise update factor (default 0.98)"),                                                \
      choice<P>("noise_update", &P::noise_update, {{"gated", P::NoiseUpdate::gated}, {"frozen", P::NoiseUpdate::frozen}},             \
                "noise update on inactive frames, or none"),                                                                          \
      detection::align_choice<P>(&P::align, "frame"), detection::units_choice<P>(&P::units)

/// fsd and ltsd: one engine, configured by window, hop, envelope order and the shared parameters.
class SpectralDetector : public MotionDetector {
 public:
  std::vector<double> score(const ImuSeries& series) const override;
  double threshold() const override { return threshold_; }
  bool threshold_dependent() const override { return c_.gated; }
  std::vector<Confusion> sweep(const ImuSeries& series, const std::vector<std::uint8_t>& reference,
                               const std::vector<double>& thresholds) const override;
  std::unique_ptr<ScoreCache> prepare(const ImuSeries& series) const override;

 protected:
  /// Checks hop <= window and the FFT size (ParamError naming `name`).
  SpectralDetector(const char* name, const SpectralParams& p, int window, int hop, double threshold, int order,
                   bool symmetric);

 private:
  std::unique_ptr<SpectralCache> cache(const ImuSeries& series) const;
  const char* name_;
  SpectralConfig c_;
  ScalarInput input_;
  Units units_;
  double threshold_;
};

}  // namespace imubench::detection
