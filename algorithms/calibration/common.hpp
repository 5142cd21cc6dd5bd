// Shared helpers of the calibrators (docs/studies/calibration.md#sessions-and-statuses): failed
// results that never look like an identity model, pose lookup by label, pose means, and the
// norm-only model form (M dropped).
#pragma once

#include <string>
#include <vector>

#include "algorithms/core/calibrator.hpp"

namespace imubench::calib {

/// A failed result: model.valid = false and A = NaN, so no caller can mistake it for identity.
CalibResult failed(const std::string& code, const std::string& message);

/// Mean of y[begin, end); the pose's stored mean when the range is empty (sessions built from means).
Vec3 pose_mean(const std::vector<Vec3>& y, const StaticPose& p);
/// Covariance of y[begin, end) (unbiased); the stored cov when the range has < 2 samples.
Mat3 pose_cov(const std::vector<Vec3>& y, const StaticPose& p);
/// Number of samples behind a pose mean (1 when the session carries means only).
std::size_t pose_count(const StaticPose& p);

/// The pose with that label, or nullptr.
const StaticPose* find_pose(const CalibSession& s, const std::string& label);
const RotationSection* find_rotation(const CalibSession& s, const std::string& label);

/// The six Ferraris labels in the order x_p x_a y_p y_a z_p z_a.
const std::vector<std::string>& six_labels();
/// True when all six Ferraris labels are present.
bool has_six_labels(const CalibSession& s);

/// Checks raw samples: non-empty and finite. Returns an ok status or failed{bad_input}.
Status check_finite(const std::vector<Vec3>& y, const char* who);

/// The data a norm method fits: the pose means (input = "pose_means", falls back to the samples when
/// the session has no poses) or every raw sample (input = "samples").
std::vector<Vec3> norm_input(const CalibSession& s, bool pose_means);

/// Norm-only model from an estimate u = C (y - b): A = C^-1 split by LQ and M dropped (A = S·T),
/// phi/theta/psi marked not identified
/// (docs/studies/calibration.md#norm-only-methods-and-alignment). Invalid when C is singular or not
/// finite.
SensorModel norm_only_model(const Mat3& C, const Vec3& b);

/// Condition number (sigma_max / sigma_min) of a 3x3 matrix.
double cond3(const Mat3& C);

}  // namespace imubench::calib
