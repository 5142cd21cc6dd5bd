#include "experiments/datasets/reference_rules.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace imubench::datasets {

std::vector<double> central_difference_rate(const std::vector<double>& x, double fs_hz) {
  const std::size_t n = x.size();
  std::vector<double> r(n, std::numeric_limits<double>::quiet_NaN());
  if (n < 2) return r;
  r[0] = (x[1] - x[0]) * fs_hz;
  r[n - 1] = (x[n - 1] - x[n - 2]) * fs_hz;
  for (std::size_t k = 1; k + 1 < n; ++k) r[k] = (x[k + 1] - x[k - 1]) * 0.5 * fs_hz;
  return r;
}

std::vector<double> centred_rms(const std::vector<double>& x, std::size_t window) {
  if (window % 2 == 0) throw std::invalid_argument("centred_rms: the window must be odd");
  const std::size_t n = x.size(), h = window / 2;
  // Prefix sums of squares and counts of finite samples: O(n) for any window.
  std::vector<double> s(n + 1, 0.0);
  std::vector<std::size_t> c(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const bool ok = std::isfinite(x[k]);
    s[k + 1] = s[k] + (ok ? x[k] * x[k] : 0.0);
    c[k + 1] = c[k] + (ok ? 1 : 0);
  }
  std::vector<double> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k >= h ? k - h : 0, b = std::min(n, k + h + 1);
    const std::size_t cnt = c[b] - c[a];
    out[k] = cnt == 0 ? std::numeric_limits<double>::quiet_NaN() : std::sqrt(std::max(0.0, s[b] - s[a]) / static_cast<double>(cnt));
  }
  return out;
}

std::vector<double> rig_rate_rms_deg_s(const std::vector<double>& angle_deg, double fs_hz, std::size_t window) {
  return centred_rms(central_difference_rate(angle_deg, fs_hz), window);
}

std::vector<std::uint8_t> above(const std::vector<double>& r, double threshold) {
  std::vector<std::uint8_t> out(r.size());
  for (std::size_t k = 0; k < r.size(); ++k) out[k] = r[k] > threshold ? 1 : 0;
  return out;
}

std::vector<double> vicon_speed(const std::vector<Vec3>& gt, const std::vector<double>& ts) {
  const std::size_t L = gt.size();
  if (ts.size() != L) throw std::invalid_argument("vicon_speed: gt and ts lengths differ");
  if (L < 8) throw std::invalid_argument("vicon_speed: needs at least 8 samples");
  std::vector<Vec3> m(L);
  for (std::size_t k = 3; k + 4 <= L; ++k) {
    Vec3 acc = Vec3::Zero();
    for (std::size_t j = k - 3; j <= k + 1; ++j) acc += gt[j];
    m[k] = acc / 5.0;
  }
  for (std::size_t k = 0; k < 3; ++k) m[k] = m[3];
  for (std::size_t k = L - 3; k < L; ++k) m[k] = m[L - 4];
  std::vector<double> v(L);
  for (std::size_t k = 0; k + 1 < L; ++k) v[k] = (m[k + 1] - m[k]).norm() / (ts[k + 1] - ts[k]);
  v[L - 1] = v[L - 2];
  return v;
}

}  // namespace imubench::datasets
