// ferraris1995 — Ferraris, Grimaldi & Parvis, "Procedure for effortless in-field calibration of
// three-axial rate gyro and accelerometers", Sensors and Materials 7(5), 1995
// (docs/studies/calibration.md#ferraris1995, #known-angle-ferraris-rotations). Built: the
// closed-form six-position accelerometer fit (U_d = 2g·K·R, unit-row R) and the three-rotation
// gyroscope fit with the acceleration sensitivity K_ga, in the FerrarisForm K_a R_a b_a K_g R_g
// K_ga b_g; `compat = "imucal"` reproduces mad-lab-fau/imucal exactly (diag(B) bias, rectangle sum
// / fs, fixed expected angle, g = 9.81, degrees).
#pragma once

#include <string>

#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Ferraris1995 final : public Calibrator {
 public:
  enum class Triad { acc, gyr };
  enum class BiasForm { column_mean, imucal_diag };
  enum class Compat { none, imucal };
  struct Params {
    /// Triad to calibrate: "acc" (six poses) or "gyr" (accelerometer fitted first from the same
    /// session's acc_y, then the three rotations). Default "acc".
    Triad sensor = Triad::acc;
    /// Accelerometer bias: "column_mean" (mean of the three columns of B, uses all poses; default)
    /// or "imucal_diag" (diag(B), as imucal); see "Ferraris bias" in
    /// docs/studies/calibration.md#reconstructions-and-decisions.
    BiasForm bias_form = BiasForm::column_mean;
    /// "none" (default) or "imucal": imucal_diag bias, rectangle sum / fs_hz, fixed expected angle
    /// (default -360 deg), gravity 9.81, gyro output in deg/s; an improper R_g is kept in the
    /// FerrarisForm and the gyro model is failed{improper_axes}
    /// (docs/studies/calibration.md#known-angle-ferraris-rotations).
    Compat compat = Compat::none;
    /// Rotation angle told for each of x_rot, y_rot, z_rot (deg). 0 (default): 360 deg with the sign
    /// taken from the data (sign of W_jj); imucal compat: -360 when 0.
    double expected_angle_deg = 0.0;
    /// Sampling rate for the imucal rectangle sum (Hz); 0 (default): 1 / median dt of t_s.
    double fs_hz = 0.0;
    /// Gravity used by the fit (m/s^2); 0 (default): the session's ref_norm (imucal compat: 9.81).
    double gravity_m_s2 = 0.0;
    /// Largest accepted cond(U_d) (default 1e3, docs/studies/calibration.md#ferraris1995).
    double max_cond = 1e3;
    /// Nominal gyro sensitivity (raw units per rad/s) for the 25 % angle check; 0 (default):
    /// 1 when the session is SI, else the check is skipped.
    double nominal_gyr_sensitivity = 0.0;
  };
  static const ParamTable<Params>& param_table();
  explicit Ferraris1995(const Params& p) : p_(p) {}
  static Descriptor describe();
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return p_.sensor == Triad::gyr ? SensorKind::gyr : SensorKind::acc; }

 private:
  Params p_;
};

}  // namespace imubench
