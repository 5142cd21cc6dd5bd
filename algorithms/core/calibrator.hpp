// Calibrators (docs/studies/calibration.md#common-machinery): calibrate(session) -> CalibResult. A
// failure is a Status with a code and a message and model.valid = false — never a silent identity
// model.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "algorithms/core/sensor_model.hpp"
#include "algorithms/core/status.hpp"
#include "algorithms/core/types.hpp"

namespace imubench {

struct StaticPose {
  std::size_t begin = 0, end = 0;  ///< [begin, end) sample range
  Vec3 mean = Vec3::Zero();
  Mat3 cov = Mat3::Zero();
  std::string label;  ///< "x_p".."z_a", "pose_NN" or ""
};

/// A rotation section of a session (known-angle gyro procedures).
struct RotationSection {
  std::size_t begin = 0, end = 0;
  std::string label;       ///< "x_rot", "y_rot", "z_rot", "turn_NN"
  double told_rad = 0.0;   ///< the commanded/measured angle the calibrator is told (0: unknown)
  Vec3 axis_b = Vec3::Zero();  ///< nominal axis when known
};

/// Input-data coverage check (docs/studies/calibration.md#coverage-check): spherical histogram of
/// the sample directions.
struct CoverageReport {
  bool computed = false;
  int bins_total = 0;
  int bins_empty = 0;
  double empty_fraction = 0.0;
  double threshold = 0.0;  ///< the committed threshold it was compared with (0: none)
  std::size_t n_points = 0;       ///< directions histogrammed
  double expected_empty = 0.0;    ///< E_N: expected empty bins of N uniformly spread directions
  double empty_excess = 0.0;      ///< bins_empty - expected_empty
  bool equal_area = false;        ///< row binning in sin(theta) instead of theta
  bool passed = true;             ///< bins_empty < threshold (or no threshold)
  std::vector<std::uint32_t> histogram;  ///< rows (theta) x columns (phi), row-major counts
  Vec3 centre = Vec3::Zero();     ///< the sphere-fit centre the directions were taken from
};

/// The Ferraris/imucal form K_a R_a b_a K_g R_g K_ga b_g, kept for the imucal comparison.
struct FerrarisForm {
  Mat3 K_a = Mat3::Identity(), R_a = Mat3::Identity();
  Vec3 b_a = Vec3::Zero();
  Mat3 K_g = Mat3::Identity(), R_g = Mat3::Identity(), K_ga = Mat3::Zero();
  Vec3 b_g = Vec3::Zero();
};

struct CalibSession {
  SensorKind kind = SensorKind::acc;
  std::vector<Vec3> y;     ///< raw samples of the triad being calibrated
  std::vector<double> t_s; ///< explicit time
  std::vector<StaticPose> poses;          ///< labelled or detected
  std::vector<RotationSection> rotations; ///< labelled rotations (gyro)
  double ref_norm = 9.80665;              ///< g_ref (m/s^2), |B| (uT) or 1
  std::vector<Vec3> acc_y;                ///< raw accelerometer, when a gyro procedure is accelerometer-aided
  std::vector<Vec3> mag_y;                ///< raw magnetometer, when magnetometer-aided
  const SensorModel* aiding = nullptr;    ///< calibrated model of the aiding triad
  std::vector<double> temp_c;             ///< optional
  std::string unit_in = "si";
  /// ROC-tuned empty-bin thresholds of the coverage check, (N, threshold) sorted by N
  /// (docs/studies/calibration.md#plug-in-policy): filled by the engine and the CLI from
  /// experiments/coverage_thresholds.toml; empty: none.
  std::vector<std::pair<double, double>> coverage_thresholds;
};

struct CalibResult {
  SensorModel model;
  Status status;
  int iterations = 0;
  double cost = 0.0;
  double cond = 0.0;
  CoverageReport coverage;
  std::optional<FerrarisForm> ferraris;
  /// Method-specific terms that `correct` also applies (e.g. "K_ga" or "temp_bias"), as name -> values.
  std::vector<std::pair<std::string, std::vector<double>>> extra;
};

class Calibrator {
 public:
  virtual ~Calibrator() = default;
  virtual CalibResult calibrate(const CalibSession& session) const = 0;
  /// The triad this calibrator's configured instance estimates.
  virtual SensorKind sensor() const = 0;
};

/// Base of a calibrator of one fixed triad with parameters P: the constructor and sensor() once.
template <class P, SensorKind Kind>
class TriadCalibrator : public Calibrator {
 public:
  using Params = P;
  explicit TriadCalibrator(const Params& p) : p_(p) {}
  SensorKind sensor() const override { return Kind; }

 protected:
  Params p_;
};

}  // namespace imubench
