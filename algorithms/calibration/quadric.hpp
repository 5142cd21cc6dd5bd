// Algebraic ellipsoid fits (docs/studies/calibration.md#quadric-notation): the design rows
// d = [x², y², z², 2yz, 2xz, 2xy, 2x, 2y, 2z, 1] on data centred and scaled to unit RMS, the
// extraction of (C, b) from the coefficients v = [a b c f g h p q r d], and the fits shared by
// several calibrators (ligriffiths2004 is also the common initial guess of every iterative method).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "algorithms/core/status.hpp"
#include "algorithms/core/types.hpp"

namespace imubench::calib {

using Vec10 = Eigen::Matrix<double, 10, 1>;

/// Centre and scale that bring the data to unit RMS radius (conditioning of the design matrix).
struct Normalisation {
  Vec3 centre = Vec3::Zero();
  double scale = 1.0;
  static Normalisation of(const std::vector<Vec3>& y);
  Vec3 apply(const Vec3& y) const { return (y - centre) / scale; }
};

/// One design row [x², y², z², 2yz, 2xz, 2xy, 2x, 2y, 2z, 1] of a normalised point.
void quadric_row(const Vec3& v, double* out);

/// The upper-triangular R (cols x cols) of the N x cols matrix whose row k `row(k, out)` writes:
/// QR of 2048-row chunks stacked under the running R (TSQR). The same R as one QR of the whole
/// matrix up to row signs, without holding it: the benchmarks showed the one-shot QR of a
/// 100 000 x 10 design costing 11x per sample what 10 000 rows cost (it leaves the cache).
Eigen::MatrixXd streamed_r(std::size_t n, int cols, const std::function<void(std::size_t, double*)>& row);

/// u = C (y - b) with ‖u‖ = ref on the fitted ellipsoid.
struct EllipsoidFit {
  Mat3 C = Mat3::Identity();
  Vec3 b = Vec3::Zero();
  Status status;
};

enum class RootForm { symmetric, upper_cholesky };

/// Extraction (docs/studies/calibration.md#quadric-notation): c0 = -Q^-1 q, kappa = c0ᵀQc0 - d, Q̂
/// = Q/kappa must be PD (else failed{non_pd_quadric}); C = ref·root(Q̂)/scale, b = centre +
/// scale·c0.
EllipsoidFit extract_ellipsoid(const Vec10& v, const Normalisation& nz, double ref, RootForm form);

/// Li & Griffiths (2004) constrained fit 4J - I² = 1 (largest generalised eigenvalue).
EllipsoidFit ligriffiths_fit(const std::vector<Vec3>& y, double ref);

/// Symmetric square root of a symmetric PD matrix (eigen-decomposition).
Mat3 sym_sqrt(const Mat3& G);
/// Lower-triangular L with LᵀL = G, upper U with UᵀU = G (G symmetric PD).
Mat3 lower_root(const Mat3& G);
Mat3 upper_root(const Mat3& G);

/// Fraction of the data's scatter in its thinnest direction: lambda_min / lambda_max of the
/// centred covariance (≈ 0: samples on one plane, a rank-deficient design).
double planarity(const std::vector<Vec3>& y);

}  // namespace imubench::calib
