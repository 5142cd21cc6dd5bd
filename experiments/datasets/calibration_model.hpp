// MODEL.json, as `imubench apply CALIBRATOR` writes it and `correct` / `score` read it: the sensor,
// A and b of y = A u + b, the units, status and the method's extra terms (K_ga: a gyroscope's
// acceleration sensitivity, y -= K_ga a). Reading refuses what would give silent garbage: invalid
// JSON (the file and line named), a failed or invalid model, non-finite entries, a singular or
// ill-conditioned A, an unknown extra term.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "algorithms/core/types.hpp"

namespace imubench::datasets {

struct CalibrationModelFile {
  std::string file;
  SensorKind sensor = SensorKind::acc;
  std::string unit_in, unit_out;  ///< as written by the calibrator ("si", "counts", ...)
  Mat3 A = Mat3::Identity();
  Vec3 b = Vec3::Zero();
  std::optional<Mat3> K_ga;
  /// u = A⁻¹ (y − K_ga a − b), with `a` the acceleration as the calibrator saw it.
  Vec3 correct(const Vec3& y, const Vec3& acc) const;
  Mat3 A_inv = Mat3::Identity();
};

/// Largest condition number of A accepted (σ_max / σ_min); beyond it A⁻¹ amplifies rounding into
/// the corrected signal.
inline constexpr double kMaxModelCondition = 1e8;

/// Parses MODEL.json text; errors are std::runtime_error "FILE:LINE: ..." or "FILE: ...".
CalibrationModelFile parse_calibration_model(std::string_view text, const std::string& file);
CalibrationModelFile read_calibration_model(const std::filesystem::path& path);

}  // namespace imubench::datasets
