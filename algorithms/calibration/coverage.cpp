#include "algorithms/calibration/coverage.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "algorithms/core/conventions.hpp"

namespace imubench {

namespace {

Vec3 sphere_centre(const std::vector<Vec3>& y) {
  // ‖y‖² = 2 yᵀc + d, linear in (c, d).
  Eigen::MatrixXd A(static_cast<Eigen::Index>(y.size()), 4);
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(y.size()));
  Vec3 lo = y[0], hi = y[0];
  for (std::size_t k = 0; k < y.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    A.row(i) << 2 * y[k].x(), 2 * y[k].y(), 2 * y[k].z(), 1.0;
    rhs(i) = y[k].squaredNorm();
    lo = lo.cwiseMin(y[k]);
    hi = hi.cwiseMax(y[k]);
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() == 4) {
    const Eigen::Vector4d sol = qr.solve(rhs);
    if (sol.allFinite()) return sol.head<3>();
  }
  return 0.5 * (lo + hi);
}

double bin_area_fraction(int row, const CoverageParams& p) {
  if (p.equal_area) return 1.0 / (p.rows * p.cols);
  const double t0 = -kPi / 2 + kPi * row / p.rows, t1 = -kPi / 2 + kPi * (row + 1) / p.rows;
  return (std::sin(t1) - std::sin(t0)) / (2.0 * p.cols);
}

}  // namespace

double expected_empty_bins(std::size_t n, const CoverageParams& p) {
  double e = 0.0;
  for (int r = 0; r < p.rows; ++r) e += p.cols * std::pow(1.0 - bin_area_fraction(r, p), static_cast<double>(n));
  return e;
}

CoverageRoc coverage_roc(const std::vector<double>& empty, const std::vector<bool>& positive) {
  CoverageRoc r;
  std::vector<std::size_t> idx(empty.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return empty[a] > empty[b]; });
  for (std::size_t i = 0; i < positive.size() && i < empty.size(); ++i) (positive[i] ? r.n_pos : r.n_neg)++;
  if (r.n_pos == 0 || r.n_neg == 0) return r;
  // Walk the thresholds from the largest score down; a tie group moves TPR and FPR together, which
  // is the trapezoid that gives ties half credit.
  std::size_t tp = 0, fp = 0;
  double area = 0.0, best_j = -INFINITY;
  for (std::size_t k = 0; k < idx.size();) {
    const double t = empty[idx[k]];
    const std::size_t tp0 = tp, fp0 = fp;
    for (; k < idx.size() && empty[idx[k]] == t; ++k) (positive[idx[k]] ? tp : fp)++;
    area += static_cast<double>(fp - fp0) * 0.5 * static_cast<double>(tp + tp0);
    const double tpr = static_cast<double>(tp) / r.n_pos, fpr = static_cast<double>(fp) / r.n_neg;
    r.curve.push_back({t, tpr, fpr});
    if (tpr - fpr > best_j) {  // strict: among equal J the first (largest) t wins
      best_j = tpr - fpr;
      r.threshold = t;
      r.tpr = tpr;
      r.fpr = fpr;
    }
  }
  r.auc = area / (static_cast<double>(r.n_pos) * static_cast<double>(r.n_neg));
  return r;
}

CoverageReport coverage(const std::vector<Vec3>& y, const CoverageParams& p) {
  CoverageReport rep;
  rep.computed = true;
  rep.bins_total = p.rows * p.cols;
  rep.equal_area = p.equal_area;
  rep.histogram.assign(static_cast<std::size_t>(rep.bins_total), 0);
  rep.n_points = y.size();
  if (y.size() >= 4) {
    rep.centre = sphere_centre(y);
    for (const auto& s : y) {
      const Vec3 v = s - rep.centre;
      const double n = v.norm();
      if (!(n > 0.0) || !std::isfinite(n)) continue;
      const double phi = std::atan2(v.y(), v.x());
      const double theta = std::asin(std::clamp(v.z() / n, -1.0, 1.0));
      const double rf = p.equal_area ? (std::sin(theta) + 1.0) / 2.0 : (theta + kPi / 2) / kPi;
      const int row = std::min(p.rows - 1, std::max(0, static_cast<int>(std::floor(rf * p.rows))));
      const int col = std::min(p.cols - 1, std::max(0, static_cast<int>(std::floor((phi + kPi) / (2 * kPi) * p.cols))));
      ++rep.histogram[static_cast<std::size_t>(row * p.cols + col)];
    }
  }
  rep.bins_empty = static_cast<int>(std::count(rep.histogram.begin(), rep.histogram.end(), 0u));
  rep.empty_fraction = static_cast<double>(rep.bins_empty) / rep.bins_total;
  rep.expected_empty = expected_empty_bins(y.size(), p);
  rep.empty_excess = rep.bins_empty - rep.expected_empty;
  // Nearest bucket in log N; below the smallest bucket nothing is enforced.
  if (!p.thresholds.empty() && static_cast<double>(y.size()) >= p.thresholds.front().first) {
    const double ln = std::log(static_cast<double>(y.size()));
    double best = INFINITY;
    for (const auto& [n, thr] : p.thresholds) {
      const double d = std::abs(std::log(n) - ln);
      if (d < best) {
        best = d;
        rep.threshold = thr;
      }
    }
    rep.passed = rep.bins_empty < rep.threshold;
  }
  return rep;
}

}  // namespace imubench
