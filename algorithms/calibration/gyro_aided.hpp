// The aided gyroscope fit shared by gyro_acc_aided and gyro_mag_aided (docs/calibration-gyro.md,
// RECONSTRUCTION of the thesis's proposal in the imu_tk src/calibration.cpp form):
// ω = T_g K_g (ω_raw - b_g), T_g = [[1, -m_yz, m_zy], [m_xz, 1, -m_zx], [-m_xy, m_yx, 1]], K_g diagonal;
// for consecutive static poses the gyro integrated over the gap (quaternion RK4, explicit dt) must
// carry the unit reference direction of pose p onto that of pose p+1: Σ‖R_{p,p+1}ᵀ r̂_p - r̂_{p+1}‖².
// The bias comes from the initial rest (the first pose in time); a gap with missing samples (a step
// longer than 5 median steps: a dropout, or a section cut out of the recording) is not integrated.
// Variant temp_order = 1 | 2 (ours): the bias is b(T) over every static pose (gyro_temp_bias's
// model), subtracted sample by sample (refine_bias then fits a constant offset on top of it).
#pragma once

#include <string>
#include <vector>

#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench::calib {

struct AidedOptions {
  bool refine_bias = false;       ///< also fit b_g (else the mean over the initial rest)
  double nominal_sensitivity = 0; ///< raw per rad/s for the start; 0: 1 when SI, else from the first gap
  double norm_gate = 0.0;         ///< keep poses whose ‖r‖ is within this fraction of the median (mag: 0.02)
  int temp_order = 0;             ///< 0: constant bias; 1, 2: b(T) of that order over the static poses
};

/// `ref` = raw aiding triad (acc_y or mag_y), calibrated by `session.aiding`.
CalibResult aided_gyro_fit(const CalibSession& s, const std::vector<Vec3>& ref, const AidedOptions& o, const char* who);

/// The parameters gyro_acc_aided and gyro_mag_aided share (their Params derive from it).
struct AidedParams {
  /// Also fit the bias (default false: the mean over the initial rest, the first pose).
  bool refine_bias = false;
  /// Nominal sensitivity for the start (raw per rad/s); 0 (default): 1 when SI, else from the first gap.
  double nominal_sensitivity = 0.0;
  /// Poses whose reference norm is off the median by more than this fraction are dropped
  /// (default 0: off; gyro_mag_aided sets 0.02, the disturbance gate).
  double norm_gate = 0.0;
  /// Bias model: 0 (default) the initial rest; 1 or 2 a b(T) polynomial of that order over every
  /// static pose's temperature (needs temp_c and a span >= 2 degC).
  int temp_order = 0;
};

/// The AidedParams fields of a ParamTable (P derives from AidedParams).
#define IMUBENCH_AIDED_FIELDS(P)                                                                                       \
  boolean<P>("refine_bias", &P::refine_bias, "also fit the gyro bias"),                                                \
      real<P>("nominal_sensitivity", &P::nominal_sensitivity, 0.0, 1e9, "raw/(rad/s)", "start sensitivity; 0 = auto"), \
      real<P>("norm_gate", &P::norm_gate, 0.0, 1.0, "", "reference-norm gate (fraction of the median)"),               \
      integer<P, int>("temp_order", &P::temp_order, 0, 2, "", "bias model: 0 initial rest, 1 or 2 b(T) of that order")

/// aided_gyro_fit on the session's acc_y (`mag` false) or mag_y (`mag` true).
CalibResult aided_calibrate(const CalibSession& s, const AidedParams& p, bool mag, const char* who);

}  // namespace imubench::calib
