// Digital Butterworth filters in second-order sections and zero-phase filtering, for frd
// (docs/studies/detection.md#filter-rectify-detect-frd). Designed by the bilinear transform with
// pre-warping, like scipy.signal.butter(..., output="sos"); filtfilt like scipy.signal.sosfiltfilt
// (odd padding of 3 (2 sections + 1) samples, steady-state initial conditions scaled by the edge
// sample).
#pragma once

#include <array>
#include <complex>
#include <vector>

namespace imubench::detection {

/// One section: b0 b1 b2 / 1 a1 a2 (direct form II transposed).
struct Sos {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

enum class Pass { low, high };

/// Butterworth low- or high-pass of `order` at cut-off `fc_hz` (< fs/2); unit gain in the pass band.
std::vector<Sos> butterworth_sos(int order, double fc_hz, double fs_hz, Pass pass);

/// Complex frequency response of the cascade at f_hz.
std::complex<double> sos_response(const std::vector<Sos>& sos, double f_hz, double fs_hz);

/// Zero-phase forward-backward filtering (sosfiltfilt); padding shrinks to L-1 for short signals.
std::vector<double> sos_filtfilt(const std::vector<Sos>& sos, const std::vector<double>& x);

}  // namespace imubench::detection
