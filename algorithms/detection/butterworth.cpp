#include "algorithms/detection/butterworth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "algorithms/core/conventions.hpp"

namespace imubench::detection {

std::vector<Sos> butterworth_sos(int order, double fc_hz, double fs_hz, Pass pass) {
  if (order < 1) throw std::invalid_argument("butterworth: order must be >= 1");
  if (!(fs_hz > 0.0) || !(fc_hz > 0.0) || !(fc_hz < 0.5 * fs_hz))
    throw std::invalid_argument("butterworth: cut-off must lie in (0, fs/2)");
  const bool low = pass == Pass::low;
  const double fs2 = 2.0 * fs_hz;
  const double warped = fs2 * std::tan(kPi * fc_hz / fs_hz);
  std::vector<Sos> out;
  // Analog prototype poles -exp(i pi m / (2N)), m = -N+1, -N+3, ..., N-1; take the upper half plane
  // ones (m < 0 gives Im > 0) in conjugate pairs, the real pole (m = 0) alone.
  for (int m = -order + 1; m <= 0; m += 2) {
    const std::complex<double> proto = -std::exp(std::complex<double>(0.0, kPi * m / (2.0 * order)));
    const std::complex<double> pa = low ? warped * proto : warped / proto;
    const std::complex<double> pd = (fs2 + pa) / (fs2 - pa);
    Sos s;
    if (m == 0) {  // real pole: first-order section
      s.a1 = -pd.real();
      s.a2 = 0.0;
      s.b0 = 1.0;
      s.b1 = low ? 1.0 : -1.0;
      s.b2 = 0.0;
    } else {
      s.a1 = -2.0 * pd.real();
      s.a2 = std::norm(pd);
      s.b0 = 1.0;
      s.b1 = low ? 2.0 : -2.0;
      s.b2 = 1.0;
    }
    // Unit gain at DC (low-pass) or Nyquist (high-pass), where the Butterworth response is 1.
    const double z = low ? 1.0 : -1.0;
    const double g = (1.0 + s.a1 * z + s.a2) / (s.b0 + s.b1 * z + s.b2);
    s.b0 *= g;
    s.b1 *= g;
    s.b2 *= g;
    out.push_back(s);
  }
  return out;
}

std::complex<double> sos_response(const std::vector<Sos>& sos, double f_hz, double fs_hz) {
  const std::complex<double> zi = std::exp(std::complex<double>(0.0, -2.0 * kPi * f_hz / fs_hz));  // z^-1
  std::complex<double> h = 1.0;
  for (const auto& s : sos) h *= (s.b0 + s.b1 * zi + s.b2 * zi * zi) / (1.0 + s.a1 * zi + s.a2 * zi * zi);
  return h;
}

namespace {

// Steady-state state of each section for a unit step (scipy sosfilt_zi).
std::vector<std::array<double, 2>> sos_zi(const std::vector<Sos>& sos) {
  std::vector<std::array<double, 2>> zi(sos.size());
  double scale = 1.0;
  for (std::size_t i = 0; i < sos.size(); ++i) {
    const auto& s = sos[i];
    const double B0 = s.b1 - s.a1 * s.b0, B1 = s.b2 - s.a2 * s.b0;
    const double z0 = (B0 + B1) / (1.0 + s.a1 + s.a2);
    zi[i] = {scale * z0, scale * (B1 - s.a2 * z0)};
    scale *= (s.b0 + s.b1 + s.b2) / (1.0 + s.a1 + s.a2);
  }
  return zi;
}

void sos_filter(const std::vector<Sos>& sos, std::vector<double>& x, const std::vector<std::array<double, 2>>& zi,
                double x0) {
  for (std::size_t i = 0; i < sos.size(); ++i) {
    const auto& s = sos[i];
    double z0 = zi[i][0] * x0, z1 = zi[i][1] * x0;
    for (double& v : x) {
      const double y = s.b0 * v + z0;
      z0 = s.b1 * v - s.a1 * y + z1;
      z1 = s.b2 * v - s.a2 * y;
      v = y;
    }
  }
}

}  // namespace

std::vector<double> sos_filtfilt(const std::vector<Sos>& sos, const std::vector<double>& x) {
  const std::size_t len = x.size();
  if (len == 0) return {};
  std::size_t ntaps = 2 * sos.size() + 1;
  const std::size_t zb = static_cast<std::size_t>(std::count_if(sos.begin(), sos.end(), [](const Sos& s) { return s.b2 == 0.0; }));
  const std::size_t za = static_cast<std::size_t>(std::count_if(sos.begin(), sos.end(), [](const Sos& s) { return s.a2 == 0.0; }));
  ntaps -= std::min(zb, za);
  const std::size_t pad = std::min(3 * ntaps, len - 1);
  std::vector<double> e;
  e.reserve(len + 2 * pad);
  for (std::size_t k = pad; k >= 1; --k) e.push_back(2.0 * x[0] - x[k]);
  e.insert(e.end(), x.begin(), x.end());
  for (std::size_t k = 1; k <= pad; ++k) e.push_back(2.0 * x[len - 1] - x[len - 1 - k]);
  const auto zi = sos_zi(sos);
  sos_filter(sos, e, zi, e.front());
  std::reverse(e.begin(), e.end());
  sos_filter(sos, e, zi, e.front());
  std::reverse(e.begin(), e.end());
  return std::vector<double>(e.begin() + static_cast<std::ptrdiff_t>(pad), e.begin() + static_cast<std::ptrdiff_t>(pad + len));
}

}  // namespace imubench::detection
