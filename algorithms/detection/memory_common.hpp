// Common engine of the memory-based proposals mbgtd and mbcd (thesis of A. Olivares, after Nikovski
// & Jain, "Memory-based algorithms for abrupt change detection in sensor data streams", 2007),
// docs/studies/detection.md#memory-based-detectors-mbgtd-and-mbcd. Each function returns one value
// per buffer start s = 0 .. L-N (N clipped to L); buffers are x[s .. s+N-1].
#pragma once

#include <cstddef>
#include <vector>

#include "algorithms/core/types.hpp"

namespace imubench::detection {

/// mbgtd's norms: the unnormalised sum, the slide's normalised C_ij, or pyshoe's form.
enum class MbgtdNorm { sum, mean, pyshoe };

/// mbgtd, norm sum: T = max_j S(j), S(j) = sum_{p<j} sum_{q>=j} d_pq; O(N) per slide with a full
/// recompute every 4096 steps. Scalar (|x_p - x_q|) or vector (|a_p - a_q|) distances.
std::vector<double> mbgtd_sum(const std::vector<double>& x, std::size_t n);
std::vector<double> mbgtd_sum(const std::vector<Vec3>& x, std::size_t n);

/// mbgtd of any norm: sum as mbgtd_sum; mean (max_{i<j} sum/((j-i)(N-j+1))) or pyshoe (before
/// [1,s], after [t,N], divided by (t-s)(N-t+2)) in O(N^2) per buffer.
std::vector<double> mbgtd_statistic(const std::vector<double>& x, std::size_t n, MbgtdNorm norm);
std::vector<double> mbgtd_statistic(const std::vector<Vec3>& x, std::size_t n, MbgtdNorm norm);

/// mbcd, published Gaussian-kernel CUSUM: T = max_{i<j} sum_{l=j}^N log(mean_{k in [j,N]} w_lk /
/// mean_{k in [i,j-1]} w_lk), w_lk = exp(-((x_l - x_k)/lambda)^2 / 2).
std::vector<double> mbcd_published(const std::vector<double>& x, std::size_t n, double lambda);
/// mbcd, the authors' 2015 variant
/// (docs/studies/detection.md#memory-based-detectors-mbgtd-and-mbcd): max(0, max_{i<j} sum_{m>=j}
/// log(mu_m / nu_m(i))).
std::vector<double> mbcd_olivares2015(const std::vector<double>& x, std::size_t n, double lambda);

/// Buffer values -> samples. centre: clamped centred buffer; end: buffer ending at the sample
/// (first N-1 samples get `fill`); start: buffer starting at the sample (last N-1 samples get
/// `fill`, or the last valid value when tail_last is set).
enum class BufferMap { centre, end, start };
std::vector<double> map_buffers(const std::vector<double>& v, std::size_t n, std::size_t len, BufferMap mode, double fill = 0.0,
                                bool tail_last = false);

}  // namespace imubench::detection
