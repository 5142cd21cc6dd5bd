// Static-interval detector in the imu_tk form (Tedaldi, Pretto & Menegatti, ICRA 2014;
// imu_tk src/filters.cpp), docs/studies/calibration.md#static-interval-detector: a centred window
// of w samples, static while the norm of the unbiased per-axis variance stays below k·tau, tau =
// that norm over the initial rest.
#pragma once

#include <vector>

#include "algorithms/core/calibrator.hpp"

namespace imubench {

struct StaticDetectorParams {
  int window = 101;                 ///< odd, >= 11 (imu_tk: 101)
  std::size_t init_rest = 3000;     ///< samples of the initial rest that define tau (30 s at 100 Hz; xsens 5000)
  double k = 6.0;                   ///< threshold multiple of tau (imu_tk sweeps 2..10)
  std::size_t min_length = 100;     ///< shortest interval kept (samples)
  bool use_means = true;            ///< pose mean over the whole interval (else its first min_length samples)
};

/// tau: norm of the per-axis variance over y[0, init_rest).
double static_tau(const std::vector<Vec3>& y, std::size_t init_rest);
/// Static intervals as poses (labels empty; mean and covariance filled).
std::vector<StaticPose> detect_static_intervals(const std::vector<Vec3>& y, const StaticDetectorParams& p);

}  // namespace imubench
