#include "algorithms/calibration/static_detector.hpp"

#include <algorithm>
#include <cmath>

#include "algorithms/calibration/common.hpp"

namespace imubench {

namespace {

// Unbiased per-axis variance over [a, b) from prefix sums.
Vec3 window_var(const std::vector<Vec3>& s1, const std::vector<Vec3>& s2, std::size_t a, std::size_t b) {
  const double n = static_cast<double>(b - a);
  const Vec3 m = (s1[b] - s1[a]) / n;
  return ((s2[b] - s2[a]) - n * m.cwiseProduct(m)) / (n - 1.0);
}

}  // namespace

double static_tau(const std::vector<Vec3>& y, std::size_t init_rest) {
  const std::size_t n = std::min(init_rest, y.size());
  if (n < 2) return 0.0;
  Vec3 m = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) m += y[i];
  m /= static_cast<double>(n);
  Vec3 v = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) v += (y[i] - m).cwiseAbs2();
  return (v / static_cast<double>(n - 1)).norm();
}

std::vector<StaticPose> detect_static_intervals(const std::vector<Vec3>& y, const StaticDetectorParams& p) {
  std::vector<StaticPose> out;
  const int w = std::max(11, p.window | 1);
  const std::size_t h = static_cast<std::size_t>(w / 2);
  if (y.size() < static_cast<std::size_t>(w)) return out;
  // Mean-centred prefix sums keep the variance numerically exact on raw counts.
  const Vec3 c = y[0];
  std::vector<Vec3> s1(y.size() + 1, Vec3::Zero()), s2(y.size() + 1, Vec3::Zero());
  for (std::size_t i = 0; i < y.size(); ++i) {
    const Vec3 d = y[i] - c;
    s1[i + 1] = s1[i] + d;
    s2[i + 1] = s2[i] + d.cwiseAbs2();
  }
  const double thr = p.k * static_tau(y, p.init_rest);
  bool open = false;
  std::size_t start = 0;
  auto close = [&](std::size_t end) {
    if (end - start >= p.min_length) {
      StaticPose ps;
      ps.begin = start;
      ps.end = p.use_means ? end : start + p.min_length;
      ps.mean = calib::pose_mean(y, ps);
      ps.cov = calib::pose_cov(y, ps);
      out.push_back(ps);
    }
  };
  for (std::size_t i = h; i + h < y.size(); ++i) {
    const bool st = window_var(s1, s2, i - h, i + h + 1).norm() < thr;
    if (st && !open) {
      open = true;
      start = i;
    } else if (!st && open) {
      open = false;
      close(i);
    }
  }
  if (open) close(y.size() - h - 1);
  return out;
}

}  // namespace imubench
