// Calibration scores (docs/studies/calibration.md#norm-only-methods-and-alignment, #configs,
// #tables-and-figures). Everything here works on calibrated vectors already divided by the
// reference norm (g for the accelerometer, |B| for the magnetometer, 1 for a normalised run), so a
// score of 0.01 reads "0.01 g" or "0.01 |B|"; the caller converts units.
//   - Part-1 element error: per pose and axis, the error against r_p (±1 along the vertical axis of a
//     six-position label, 0 on the other two), mean over 3 axes × poses. "per_sample" (default) is the
//     sqrt of the mean over the pose's samples of (r − û)², noise included; "static_mean" is |r − ū|.
//   - Aligned scoring of norm-only (M = I) models: û′ = R·û with R the Kabsch (orthogonal Procrustes)
//     rotation of the training poses' means onto their six reference directions.
//   - Norm scores: RMS(‖û‖ − 1) and the real-magnetometer normalised radius RMS(‖û‖/R̂ − 1).
//   - Parameter errors of an estimated SensorModel against the true one.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "algorithms/core/sensor_model.hpp"
#include "algorithms/core/types.hpp"

namespace imubench {

/// The nominal reference direction of a six-position label (x_p = +x up, so the accelerometer reads
/// +1 g on x; x_a = −x ...). False (r untouched) for any other label.
bool six_position_reference(const std::string& label, Vec3& r);

/// Calibrated samples of one static pose (in reference units) with its label.
struct ScoredPose {
  std::string label;
  std::vector<Vec3> u;
  Vec3 mean() const;  ///< NaN when empty
};

enum class ElementMetric { per_sample, static_mean };
/// "per_sample" | "static_mean"; throws std::invalid_argument naming the allowed values.
ElementMetric element_metric_from(const std::string& name);

/// u_k = scale · A⁻¹ (y_k − b) for k in [begin, end).
std::vector<Vec3> calibrate_samples(const SensorModel& m, const std::vector<Vec3>& y, std::size_t begin, std::size_t end,
                                    double scale);

/// Kabsch rotation R minimising Σ‖R·from_i − to_i‖² (proper: det R = +1). Identity when fewer than
/// two pairs; `ok` (optional) false when the pairs span less than a plane (R then not unique).
Mat3 kabsch_rotation(const std::vector<Vec3>& from, const std::vector<Vec3>& to, bool* ok = nullptr);

/// The alignment of docs/studies/calibration.md#norm-only-methods-and-alignment: Kabsch of the
/// six-labelled poses' means onto their references (poses without a six label are ignored).
/// Identity and ok = false without two such poses.
Mat3 six_position_alignment(const std::vector<ScoredPose>& training, bool* ok = nullptr);

/// Part-1 element error of the six-labelled poses after rotating by R (NaN without such a pose).
double element_error(const std::vector<ScoredPose>& poses, const Mat3& R, ElementMetric metric);

/// RMS(‖u‖ − 1) over every sample of every pose ("per_sample") or over the pose means ("static_mean").
double norm_error(const std::vector<ScoredPose>& poses, ElementMetric metric);
/// RMS(‖u_k‖ − 1) over samples (NaN when empty).
double norm_rms(const std::vector<Vec3>& u);
/// Real-magnetometer score: RMS(‖u_k‖ / radius − 1); radius ≤ 0 uses the fitted radius mean‖u_k‖.
double normalised_radius_rms(const std::vector<Vec3>& u, double radius = 0.0);

/// Errors of an estimated model against the true one, on the identified parameters only.
struct ParamErrors {
  double scale_rel = 0.0;       ///< max_i |s_i − s_i⁰| / s_i⁰
  double nonorth_rad = 0.0;     ///< max of |α − α⁰|, |β − β⁰|, |γ − γ⁰|
  double misalign_rad = NAN;    ///< rotation angle of M·M⁰ᵀ (NaN when M is not identified)
  double bias = 0.0;            ///< ‖b − b⁰‖ in the model's output units of y
  double A_rel = 0.0;           ///< ‖A − A⁰‖_F / ‖A⁰‖_F (meaningful for full 12-parameter models)
  bool ok = true;               ///< false when either model cannot be split (invalid, improper)
};
ParamErrors parameter_errors(const SensorModel& est, const SensorModel& truth);

}  // namespace imubench
