#include "algorithms/detection/spectral_common.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "algorithms/core/conventions.hpp"
#include "algorithms/detection/detection_input.hpp"
#include "algorithms/detection/detection_kernels.hpp"
#include "algorithms/detection/real_fft.hpp"

namespace imubench::detection {

namespace {

float max_of(const float* x, std::size_t n) {
  float lane[8];
  for (std::size_t k = 0; k < 8; ++k) lane[k] = x[0];
  std::size_t l = 0;
  for (; l + 8 <= n; l += 8)
    for (std::size_t k = 0; k < 8; ++k) lane[k] = lane[k] > x[l + k] ? lane[k] : x[l + k];
  float m = x[0];
  for (; l < n; ++l) m = m > x[l] ? m : x[l];
  for (float v : lane) m = m > v ? m : v;
  return m;
}

}  // namespace

// E(l, f) = max of X(l, j) over j in [f - order, f] (causal) or [f - order, f + order] (symmetric),
// clipped to the frames: van Herk / Gil-Werman running maxima in blocks of the window length, so each
// element costs three max operations whatever the order (max is exact: same values as a direct max).
void SpectralFrames::envelope(std::size_t order, bool symmetric) {
  const std::size_t k = symmetric ? 2 * order + 1 : order + 1, nb = bins_;
  env_.reset(new float[frames_ * nb]);
  // Block prefix maxima straight into env_ (row f is read, at hi >= f, before row f is overwritten
  // below); block suffix maxima only for the block holding lo, in a small k-row buffer, because a
  // fresh large array costs more in page faults than the maxima themselves.
  const auto max_rows = detection_kernels().max_rows;
  for (std::size_t f = 0; f < frames_; ++f) {
    const float* x = &x_[f * nb];
    float* p = &env_[f * nb];
    if (f % k == 0) {
      std::copy(x, x + nb, p);
    } else {
      max_rows(&env_[(f - 1) * nb], x, p, nb);
    }
  }
  std::vector<float> suf(k * nb);
  std::size_t block = SIZE_MAX;
  for (std::size_t f = 0; f < frames_; ++f) {
    const std::size_t lo = f >= order ? f - order : 0;
    const std::size_t hi = symmetric ? std::min(frames_ - 1, f + order) : f;
    float* e = &env_[f * nb];
    const float* p = &env_[hi * nb];
    if (lo % k == 0) {  // [lo, hi] starts a block: the prefix maximum of hi
      if (hi != f) std::copy(p, p + nb, e);
      continue;
    }
    if (lo / k != block) {  // suffix maxima of lo's block, rows [b k, min(b k + k, F) - 1]
      block = lo / k;
      const std::size_t b0 = block * k, b1 = std::min(b0 + k, frames_) - 1;
      std::copy(&x_[b1 * nb], &x_[b1 * nb] + nb, &suf[(b1 - b0) * nb]);
      for (std::size_t r = b1; r-- > b0;) {
        const float* x = &x_[r * nb];
        const float* next = &suf[(r + 1 - b0) * nb];
        float* q = &suf[(r - b0) * nb];
        max_rows(next, x, q, nb);
      }
    }
    const float* q = &suf[(lo - block * k) * nb];
    if (lo / k == hi / k) {  // inside one block that ends at hi (the last, partial block)
      std::copy(q, q + nb, e);
    } else {
      max_rows(q, p, e, nb);
    }
  }
}

SpectralFrames::SpectralFrames(const std::vector<double>& x, const SpectralConfig& c) : c_(c), len_(x.size()) {
  if (c.window < 2) throw std::invalid_argument("spectral detector: window must be >= 2");
  if (c.hop < 1 || c.hop > c.window) throw std::invalid_argument("spectral detector: hop must be in [1, window]");
  if (c.nfft < c.window || c.nfft % 2 != 0) throw std::invalid_argument("spectral detector: nfft must be even and >= window");
  if (c.align == Align::block) throw std::invalid_argument("spectral detector: align must be centre or authors");
  if (len_ == 0) return;
  w_ = std::min(c.window, len_);
  frames_ = (len_ - w_) / c.hop + 1;
  bins_ = c.nfft / 2;
  // Symmetric Hamming window.
  std::vector<double> h(w_);
  for (std::size_t n = 0; n < w_; ++n)
    h[n] = w_ > 1 ? 0.54 - 0.46 * std::cos(2.0 * kPi * static_cast<double>(n) / static_cast<double>(w_ - 1)) : 1.0;
  // Our real FFT (real_fft.hpp: no GPL dependency). The input is only read, so the zero padding
  // is written once and each frame rewrites the first W values; one transform object per call.
  RealFft fft(c.nfft);
  const auto magnitudes = detection_kernels().magnitudes;
  std::vector<double> in(c.nfft, 0.0), out(c.nfft);
  x_.reset(new float[frames_ * bins_]);
  for (std::size_t f = 0; f < frames_; ++f) {
    const std::size_t s0 = f * c.hop;
    for (std::size_t n = 0; n < w_; ++n) in[n] = h[n] * x[s0 + n];
    fft.forward(in.data(), out.data());
    magnitudes(out.data(), &x_[f * bins_], bins_);
  }
  if (c.order > 0) envelope(c.order, c.symmetric);
  // Frame of each sample.
  sample_frame_.assign(len_, -1);
  if (c.align == Align::centre) {
    // nearest frame centre f H + (W-1)/2, ties to the earlier frame
    const double hh = static_cast<double>(c.hop), half = 0.5 * static_cast<double>(w_ - 1);
    for (std::size_t n = 0; n < len_; ++n) {
      const double u = (static_cast<double>(n) - half) / hh;
      double f = std::ceil(u - 0.5);  // round half down
      f = std::clamp(f, 0.0, static_cast<double>(frames_ - 1));
      sample_frame_[n] = static_cast<std::int64_t>(f);
    }
  } else {
    for (std::size_t f = 0; f < frames_; ++f)
      for (std::size_t n = f * c.hop; n < f * c.hop + w_; ++n) sample_frame_[n] = static_cast<std::int64_t>(f);
  }
}

template <class Above>
void SpectralFrames::recursion(Above&& above) const {
  if (frames_ == 0) return;
  const std::size_t fi = std::min(c_.init_frames, frames_);
  std::vector<float> noise(bins_, 0.0f), floored(bins_);
  for (std::size_t f = 0; f < fi; ++f)
    for (std::size_t l = 0; l < bins_; ++l) noise[l] += x_[f * bins_ + l];
  for (std::size_t l = 0; l < bins_; ++l) noise[l] /= static_cast<float>(std::max<std::size_t>(fi, 1));
  const float a = static_cast<float>(c_.alpha), b = 1.0f - a;
  const DetectionKernels& k = detection_kernels();
  bool dirty = true;
  float nmax = max_of(noise.data(), bins_);
  for (std::size_t f = fi; f < frames_; ++f) {
    if (dirty) {
      const float floor = 1e-12f * nmax + 1e-30f;
      k.inverse_floored(noise.data(), floor, floored.data(), bins_);
      dirty = false;
    }
    const float* e = env_ ? &env_[f * bins_] : &x_[f * bins_];
    const float acc = k.sum_sq_ratio(e, floored.data(), bins_);
    const double mean_ratio = std::max(static_cast<double>(acc) / static_cast<double>(bins_), 1e-30);
    if (!above(f, mean_ratio) && c_.gated) {
      nmax = k.update_noise(noise.data(), &x_[f * bins_], a, b, bins_);
      dirty = true;
    }
  }
}

std::vector<double> SpectralFrames::frame_scores(double threshold) const {
  std::vector<double> v(frames_, 0.0);
  recursion([&](std::size_t f, double mean_ratio) {
    v[f] = 10.0 * std::log10(mean_ratio);
    return v[f] > threshold;
  });
  return v;
}

std::vector<std::uint8_t> SpectralFrames::frame_decisions(double threshold) const {
  std::vector<std::uint8_t> d(frames_, 0.0 > threshold ? 1 : 0);  // the init frames score 0 dB
  // 10 log10(m) > t <=> m > 10^(t/10); away from the boundary by more than the roundings of log10
  // and pow (a few ulp), the comparison of m decides, otherwise V itself as frame_scores has it.
  const double m_t = std::pow(10.0, threshold / 10.0), hi = m_t * (1.0 + 1e-9), lo = m_t * (1.0 - 1e-9);
  recursion([&](std::size_t f, double mean_ratio) {
    const bool up = mean_ratio > hi || (!(mean_ratio < lo) && 10.0 * std::log10(mean_ratio) > threshold);
    d[f] = up ? 1 : 0;
    return up;
  });
  return d;
}

std::vector<double> SpectralFrames::to_samples(const std::vector<double>& v) const {
  std::vector<double> out(len_, 0.0);
  for (std::size_t n = 0; n < len_; ++n)
    if (sample_frame_[n] >= 0) out[n] = v[static_cast<std::size_t>(sample_frame_[n])];
  return out;
}

std::vector<Confusion> SpectralCache::sweep(const std::vector<std::uint8_t>& reference,
                                            const std::vector<double>& thresholds) const {
  const auto& sf = f_.sample_frame();
  if (reference.size() != sf.size()) throw std::invalid_argument("spectral sweep: reference length differs from the signal");
  // Per-frame counts of covered samples and positives; uncovered samples score 0 (inactive).
  std::vector<std::uint32_t> n_in(f_.frames(), 0), pos_in(f_.frames(), 0);
  std::uint32_t pos_out = 0, n_out = 0;
  for (std::size_t n = 0; n < sf.size(); ++n) {
    if (sf[n] < 0) {
      ++n_out;
      pos_out += reference[n] ? 1u : 0u;
    } else {
      ++n_in[static_cast<std::size_t>(sf[n])];
      pos_in[static_cast<std::size_t>(sf[n])] += reference[n] ? 1u : 0u;
    }
  }
  std::vector<Confusion> out;
  out.reserve(thresholds.size());
  for (double t : thresholds) {
    const auto up = f_.frame_decisions(t);
    Confusion c;
    const bool out_active = 0.0 > t;
    if (out_active) {
      c.tp += pos_out;
      c.fp += n_out - pos_out;
    } else {
      c.fn += pos_out;
      c.tn += n_out - pos_out;
    }
    for (std::size_t f = 0; f < up.size(); ++f) {
      if (up[f] != 0) {
        c.tp += pos_in[f];
        c.fp += n_in[f] - pos_in[f];
      } else {
        c.fn += pos_in[f];
        c.tn += n_in[f] - pos_in[f];
      }
    }
    out.push_back(c);
  }
  return out;
}

SpectralDetector::SpectralDetector(const char* name, const SpectralParams& p, int window, int hop, double threshold,
                                   int order, bool symmetric)
    : name_(name), input_(p.input), units_(p.units), threshold_(threshold) {
  if (hop > window) throw ParamError(std::string(name) + ": hop must not exceed window");
  if (p.nfft < window || p.nfft % 2 != 0) throw ParamError(std::string(name) + ": nfft must be even and >= window");
  c_.window = static_cast<std::size_t>(window);
  c_.hop = static_cast<std::size_t>(hop);
  c_.nfft = static_cast<std::size_t>(p.nfft);
  c_.init_frames = static_cast<std::size_t>(p.init_frames);
  c_.order = static_cast<std::size_t>(order);
  c_.symmetric = symmetric;
  c_.gated = p.noise_update == SpectralParams::NoiseUpdate::gated;
  c_.alpha = p.alpha;
  c_.align = p.align;
}

std::unique_ptr<SpectralCache> SpectralDetector::cache(const ImuSeries& series) const {
  const auto s = to_detector_units(series, units_, name_);
  return std::make_unique<SpectralCache>(scalar_input(s, input_), c_);
}

std::vector<double> SpectralDetector::score(const ImuSeries& series) const { return cache(series)->score_at(threshold_); }

std::vector<Confusion> SpectralDetector::sweep(const ImuSeries& series, const std::vector<std::uint8_t>& reference,
                                               const std::vector<double>& thresholds) const {
  return cache(series)->sweep(reference, thresholds);
}

std::unique_ptr<ScoreCache> SpectralDetector::prepare(const ImuSeries& series) const { return cache(series); }

}  // namespace imubench::detection
