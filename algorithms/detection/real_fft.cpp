#include "algorithms/detection/real_fft.hpp"

#include <unsupported/Eigen/FFT>

#include <cmath>
#include <stdexcept>

#include "algorithms/core/conventions.hpp"

namespace imubench::detection {

struct RealFft::Fallback {
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> out;
};

RealFft::RealFft(std::size_t n) : n_(n), m_(n / 2) {
  if (n < 2 || n % 2 != 0) throw std::invalid_argument("RealFft: the size must be even and >= 2");
  if ((m_ & (m_ - 1)) != 0) {
    fallback_ = std::make_unique<Fallback>();
    fallback_->fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
    fallback_->out.resize(m_ + 1);
    return;
  }
  std::size_t bits = 0;
  while ((std::size_t{1} << bits) < m_) ++bits;
  rev_.resize(m_);
  for (std::size_t k = 0; k < m_; ++k) {
    std::size_t r = 0;
    for (std::size_t b = 0; b < bits; ++b) r |= ((k >> b) & 1u) << (bits - 1 - b);
    rev_[k] = r;
  }
  for (std::size_t len = 2; len <= m_; len <<= 1)
    for (std::size_t j = 0; j < len / 2; ++j) {
      const double a = -2.0 * kPi * static_cast<double>(j) / static_cast<double>(len);
      wr_.push_back(std::cos(a));
      wi_.push_back(std::sin(a));
    }
  sr_.resize(m_);
  si_.resize(m_);
  for (std::size_t k = 0; k < m_; ++k) {
    const double a = -2.0 * kPi * static_cast<double>(k) / static_cast<double>(n_);
    sr_[k] = std::cos(a);
    si_[k] = std::sin(a);
  }
  re_.resize(m_);
  im_.resize(m_);
}

RealFft::~RealFft() = default;

void RealFft::forward(const double* in, double* out) {
  if (fallback_) {
    fallback_->fft.fwd(fallback_->out.data(), in, static_cast<Eigen::Index>(n_));
    for (std::size_t k = 0; k < m_; ++k) {
      out[2 * k] = fallback_->out[k].real();
      out[2 * k + 1] = fallback_->out[k].imag();
    }
    return;
  }
  double* re = re_.data();
  double* im = im_.data();
  // z[j] = in[2j] + i in[2j+1] in natural order, then decimation in frequency, whose output is in
  // bit-reversed order. A zero-padded frame (the detectors' W samples in an NFFT frame) has only a
  // prefix of `nz` non-zero values in each group while a group's second half is empty: those stages
  // are a' = a, b' = a w over the prefix alone (the rest stays zero).
  std::size_t nz = m_;
  while (nz > 0 && in[2 * nz - 2] == 0.0 && in[2 * nz - 1] == 0.0) --nz;
  for (std::size_t j = 0; j < m_; ++j) {
    re[j] = in[2 * j];
    im[j] = in[2 * j + 1];
  }
  std::size_t half = m_ / 2;
  for (; half >= 1; half >>= 1) {
    if (half == 2 && nz > 2) break;              // the last two stages as one pass, below
    const double* wr = wr_.data() + (half - 1);  // e^{-2 pi i j / (2 half)}
    const double* wi = wi_.data() + (half - 1);
    const bool pruned = nz <= half;
    for (std::size_t i = 0; i < m_; i += 2 * half) {
      double* ar = re + i;
      double* ai = im + i;
      double* br = re + i + half;
      double* bi = im + i + half;
      if (pruned) {
        for (std::size_t j = 0; j < nz; ++j) {
          br[j] = ar[j] * wr[j] - ai[j] * wi[j];
          bi[j] = ar[j] * wi[j] + ai[j] * wr[j];
        }
        continue;
      }
      for (std::size_t j = 0; j < half; ++j) {  // contiguous: the compiler vectorises it
        const double dr = ar[j] - br[j], di = ai[j] - bi[j];
        ar[j] = ar[j] + br[j];
        ai[j] = ai[j] + bi[j];
        br[j] = dr * wr[j] - di * wi[j];
        bi[j] = dr * wi[j] + di * wr[j];
      }
    }
    if (!pruned) nz = half;
  }
  if (half == 2) {  // stages 2 and 1 on groups of four; their twiddles are 1 and -i, applied exactly
    for (std::size_t i = 0; i < m_; i += 4) {
      double* r = re + i;
      double* q = im + i;
      const double a0r = r[0] + r[2], a0i = q[0] + q[2], a1r = r[1] + r[3], a1i = q[1] + q[3];
      const double b0r = r[0] - r[2], b0i = q[0] - q[2], b1r = q[1] - q[3], b1i = r[3] - r[1];  // b1 = (e1 - e3)(-i)
      r[0] = a0r + a1r, q[0] = a0i + a1i, r[1] = a0r - a1r, q[1] = a0i - a1i;
      r[2] = b0r + b1r, q[2] = b0i + b1i, r[3] = b0r - b1r, q[3] = b0i - b1i;
    }
  }
  // X[k] = E[k] + e^{-2 pi i k / n} O[k], with E = (Z[k] + conj Z[m-k]) / 2 the even samples'
  // spectrum and O = -i (Z[k] - conj Z[m-k]) / 2 the odd samples'; Z[k] sits at rev[k].
  for (std::size_t k = 0; k < m_; ++k) {
    const std::size_t a = rev_[k], c = rev_[k == 0 ? 0 : m_ - k];
    const double er = 0.5 * (re[a] + re[c]), ei = 0.5 * (im[a] - im[c]);
    const double or_ = 0.5 * (im[a] + im[c]), oi = -0.5 * (re[a] - re[c]);
    out[2 * k] = er + (sr_[k] * or_ - si_[k] * oi);
    out[2 * k + 1] = ei + (sr_[k] * oi + si_[k] * or_);
  }
}

}  // namespace imubench::detection
