// Forward FFT of a real frame for the spectral detectors (fsd, ltsd): a power-of-two size by a
// half-size complex radix-2 transform (decimation in frequency, pruned where a zero-padded frame is
// still zero; the even samples as real parts, the odd as imaginary) and
// the usual split into the real input's spectrum; any other even size through Eigen's FFT module
// (kissfft). Our own code, so that the detectors link no GPL library (FFTW3): on the 512-point
// frames of the studies it takes about half the time of Eigen's kissfft and 2.7 times FFTW's
// (1.29 / 2.59 / 0.47 us of CPU time here).
// Plain scalar IEEE arithmetic (no FMA contraction): the same bits on every x86-64.
#pragma once

#include <complex>
#include <cstddef>
#include <memory>
#include <vector>

namespace imubench::detection {

class RealFft {
 public:
  /// n even, >= 2.
  explicit RealFft(std::size_t n);
  ~RealFft();
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  /// Bins 0 .. n/2 - 1 of the DFT X[k] = sum_j in[j] e^{-2 pi i j k / n} of the n real inputs,
  /// written to out as interleaved (re, im) pairs (out holds n values).
  void forward(const double* in, double* out);

 private:
  std::size_t n_, m_;             ///< real size, complex size n / 2
  std::vector<std::size_t> rev_;  ///< bit reversal of 0 .. m - 1
  std::vector<double> wr_, wi_;   ///< twiddles e^{-2 pi i j / len}, j < len / 2, for len = 2, 4, ..., m (at offset len/2 - 1)
  std::vector<double> sr_, si_;   ///< split twiddles e^{-2 pi i k / n}, k < m
  std::vector<double> re_, im_;   ///< work arrays
  struct Fallback;
  std::unique_ptr<Fallback> fallback_;  ///< n / 2 not a power of two
};

}  // namespace imubench::detection
