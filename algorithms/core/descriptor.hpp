// What the engine, the benchmarks and the tests need to know about an algorithm beyond its
// parameters, declared once by the algorithm (its optional `static Descriptor describe()`), so that
// nothing above algorithms/ names one (docs/architecture.md, "Adding an algorithm").
#pragma once

#include <string>
#include <vector>

#include "algorithms/core/params.hpp"
#include "algorithms/core/sensor_model.hpp"

namespace imubench {

enum class AlgorithmKind {
  limb_angle_filter,  ///< 1-D filters: estimate only the limb (pitch) angle; q_eb is its zero-heading attitude
  attitude_filter,    ///< 3-D filters: the whole attitude q_eb
  detector,           ///< motion-intensity / rest detectors
  calibrator,         ///< sensor-model estimators
};
const char* kind_name(AlgorithmKind k);

/// What a calibrator needs from a session beyond the samples of its triad.
struct CalibratorNeeds {
  /// Closed form on the six labelled poses x_p..z_a, one pose per label: the engine pools every
  /// static interval of a label into one pose and scores the six label poses.
  bool six_labelled_poses = false;
  /// Uses the told angle of turns about a body axis only (not the tilts and yaws of a session).
  bool body_axis_turns = false;
  /// The triad fitted first on the same recording and passed as CalibSession::aiding (gyroscope
  /// procedures: the accelerometer, or the magnetometer for the magnetometer-aided one).
  std::vector<SensorKind> aiding;
};

/// A benchmark beside the default one: its name suffix ("": none), the parameters it sets, and its
/// input ("": the family's benchmark input; "broad": BROAD-like MARG at 285.714 Hz, where a filter
/// is compared with its peer's own code, docs/performance.md).
struct BenchVariant {
  std::string name;
  ParamSet params;
  std::string input = "";
};

/// What the registry-looped behavioural tests need to know (tests/*/test_*registry*, test_behaviour).
struct TestHints {
  /// Parameters the behavioural tests run with instead of the defaults (e.g. the adaptive filters'
  /// input offset, without which an L = 1 gain cannot remove a drift near 0 deg).
  ParamSet params;
  /// False for an uncorrected integrator: its drift under a gyro bias is checked instead of its
  /// convergence.
  bool converges = true;
  /// Filters whose gain lags a ramp by design (the RLS family under a gyro bias): the lag in samples
  /// per unit of bias rate, λ / (1 − λ) at the default forgetting factor; 0 for none.
  double ramp_lag_samples = 0.0;
  /// Attitude filters without a bias state that keep a published proportional gain k (1/s): a
  /// constant gyro bias b leaves them an inclination lag asin(|b across gravity| / k), which the tests
  /// check instead of convergence; 0 for none.
  double proportional_gain = 0.0;
  /// Detectors: the accuracy the behavioural tests require on the synthetic bouts.
  double min_accuracy = 0.90;
  /// Detectors: the mean per-signal best-threshold accuracy on synthetic daily activity its best
  /// input must reach (every input must reach 0.70: |a| alone misses rotation-only bouts).
  double min_daily_accuracy = 0.70;
};

struct Descriptor {
  AlgorithmKind kind = AlgorithmKind::attitude_filter;
  CalibratorNeeds needs;            ///< calibrators
  std::vector<BenchVariant> bench;  ///< benchmarked beside the defaults
  /// Filters with a batch path of their own (run() without a virtual call per sample): the
  /// benchmarks time it beside the streaming form; its variants too when `bench_batch_variants`.
  bool bench_batch = false;
  bool bench_batch_variants = false;
  /// Parameter lanes (docs/architecture.md#parameter-lanes): the parameters in which the parameter
  /// sets of one OrientationFilter::run_lanes call may differ (e.g. mu at a fixed L). Empty: the
  /// filter has no lane kernel, and a caller gains nothing from batching its parameter sets.
  std::vector<std::string> lane_params;
  TestHints tests;
};

}  // namespace imubench
