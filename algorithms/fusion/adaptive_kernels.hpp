// Adaptive-filter kernels of the thesis's 1-D fusion scheme
// (docs/studies/orientation.md#adaptive-filters): one sample in (regressor u, desired d), the
// a-priori output y = wᵀu out, the weights updated.
//   lms    w ← w + μ e u                                    (Widrow & Hoff)
//   nlms   w ← w + μ e u / (ε + uᵀu)
//   mnlms  w ← w + μ e u / (ε + L σ²), σ² a running power of u₀  (RECONSTRUCTION)
//   rls    conventional RLS with P(0) = δI (Haykin, Adaptive Filter Theory, ch. 10)
//   hrls   inverse-QR RLS with one Householder reflection per sample on the square root of P
//   qrdrls QR-decomposition RLS with L Givens rotations on R = P^{-1/2} and back substitution
// In exact arithmetic rls, hrls and qrdrls give the same weights from the same P(0) and w(0).
// Numerics (measured against a 128-bit reference on the mixed test signal, L = 20, λ = 0.99): the
// covariance form loses digits in P's small eigenvalues (error ≈ ε κ(P), κ up to 1e10 with nearly
// collinear taps): 1.1e-9 deg off even in extended precision, while the square-root forms were
// within 1e-12. All three therefore run on the orthonormal DCT-II of the regressor, v = C u,
// w' = C w: an exact change of basis that keeps P(0) = δI and y = w'ᵀv = wᵀu, and in which P of a
// smooth tap sequence is nearly diagonal, so rounding stays relative to each eigenvalue. rls then
// needs extended precision (1e-13 deg; double: 6e-8 at offset 300), hrls/qrdrls only double (1e-11).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace imubench {

enum class AdaptiveKind { lms, nlms, mnlms, rls, hrls, qrdrls };

struct AdaptiveKernelParams {
  AdaptiveKind kind = AdaptiveKind::nlms;
  std::size_t L = 1;
  double mu = 0.1, eps = 1e-6, rho = 0.99;
  double lambda = 0.99;
  /// Initial covariance P(0) = p0 I (already translated from δ and its semantics).
  double p0 = 100.0;
  /// Test hook: run the rls family on the run-time-L loops even where a fixed-length instance
  /// exists (both are compiled from the same template, so they must agree bitwise).
  bool generic = false;
};

class AdaptiveKernel {
 public:
  /// Coefficients only: call reset() before the first step.
  explicit AdaptiveKernel(const AdaptiveKernelParams& p);
  /// w(0) = e₁ (pass-through) and P/S/R from p0.
  void reset();
  /// u has L entries (newest first). Returns the a-priori output wᵀu before the update.
  double step(const double* u, double d);
  /// The weights w in the regressor's own basis (rls: mapped back from the DCT basis).
  std::vector<double> weights() const;
  AdaptiveKind kind() const { return p_.kind; }

  /// What a lane of adaptive_lanes.hpp starts from: the coefficients and, after reset(), the state
  /// step() continues from (hrls: S, qrdrls: R and p = R w', both in M and p_vec; rls: not laned).
  struct LaneSeed {
    const AdaptiveKernelParams& p;
    std::size_t L;
    double sl;  ///< hrls: λ^{-1/2}; qrdrls: λ^{1/2}
    const std::vector<double>& w;
    const std::vector<double>& M;
    const std::vector<double>& p_vec;
    const std::vector<double>& dct;
    double sigma2;
    bool first;
  };
  LaneSeed lane_seed() const { return {p_, L_, p_.kind == AdaptiveKind::hrls ? sl_hrls_ : sl_qrd_, w_, M_, p_vec_, dct_, sigma2_, first_}; }

 private:
  double step_lms(const double* u, double d);
  // The rls family at L > 1: one template per kernel, instantiated for the fixed lengths
  // 2..kMaxFixedL (unrolled loops, registers instead of heap scratch) and N = 0 (run-time L_).
  // Every instance performs the same operations in the same order.
  static constexpr std::size_t kMaxFixedL = 12;
  using StepFn = double (AdaptiveKernel::*)(const double*, double);
  template <AdaptiveKind K, std::size_t N>
  double step_n(const double* u, double d);  // v = C u, then kernel K
  template <std::size_t N>
  double step_rls(const double* v, double d);
  template <std::size_t N>
  double step_hrls(const double* v, double d);
  template <std::size_t N>
  double step_qrdrls(const double* v, double d);
  template <std::size_t N>
  static StepFn pick_step(AdaptiveKind kind);
  static StepFn select_step(std::size_t n, AdaptiveKind kind);  // n = 0 or > kMaxFixedL: generic
  // L = 1 (the thesis optimum): the same operations in the same order on scalars, without the
  // DCT (C = [1]), the loops and the heap indirections (tests/fusion/test_adaptive.cpp).
  double step_rls1(double v, double d);
  double step_hrls1(double v, double d);
  double step_qrdrls1(double v, double d);

  AdaptiveKernelParams p_;
  std::size_t L_;
  StepFn step_n_ = nullptr;  // rls family at L > 1: the instance for L_ (or the generic one)
  std::vector<double> w_;       // lms family: w; rls family: w' = C w (hrls, qrdrls)
  std::vector<double> dct_, v_;  // rls family: C (row-major L×L) and v = C u
  std::vector<double> M_, work_, p_vec_;   // M_: S (hrls) or R (qrdrls), row-major L×L
  std::vector<long double> wl_, pl_, pi_;  // rls: w', P (upper triangle used) and π = P v, extended
  long double inv_lambda_ = 1.0L;      // rls: 1/λ, once rather than per sample
  double sl_hrls_ = 1.0, sl_qrd_ = 1.0;  // λ^{-1/2} (hrls), λ^{1/2} (qrdrls)
  double sigma2_ = 0.0;
  bool first_ = true;
};

}  // namespace imubench
