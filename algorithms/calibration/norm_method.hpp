// What every norm-only (9-parameter) calibrator shares
// (docs/studies/calibration.md#norm-only-methods-and-alignment, #common-machinery,
// #coverage-check): the common parameters (sensor, input, ref_norm, solver, coverage policy), the
// input checks (sensor kind, finite samples, enough points, one-plane data, coverage), and the
// result form (A = S·T, M dropped).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "algorithms/calibration/coverage.hpp"
#include "algorithms/calibration/norm_fit.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench::calib {

/// The triad a norm method calibrates: the session's kind, or one told.
enum class NormSensor { session, acc, mag };
/// The points it fits: by the triad (pose means for acc, samples for mag), or one told.
enum class NormInput { by_sensor, pose_means, samples };
/// What the coverage check before the fit does with a poorly covered sphere.
enum class CoveragePolicy { warn, refuse, off };

struct NormCommon {
  /// Triad: "auto" (default: the session's kind), "acc" or "mag" (the thesis found acc and mag
  /// algorithms interchangeable, docs/studies/calibration.md#the-thesiss-study).
  NormSensor sensor = NormSensor::session;
  /// "auto" (default: pose means for acc, samples for mag), "pose_means" or "samples".
  NormInput input = NormInput::by_sensor;
  /// Reference norm (m/s^2, uT or 1); 0 (default): the session's ref_norm.
  double ref_norm = 0.0;
  /// Nonlinear solver: "lm" (Ceres LM, default), "subplex" or "bobyqa" (NLopt cross-check).
  NormSolver solver = NormSolver::lm;
  /// Coverage check before fitting (docs/studies/calibration.md#plug-in-policy): "warn" (default,
  /// experiments), "refuse" (imubench apply), "off".
  CoveragePolicy coverage_policy = CoveragePolicy::warn;
  /// Empty-bin threshold of the coverage check (of 8000), any N; 0 (default): the session's
  /// ROC-tuned buckets (CalibSession::coverage_thresholds), else reported, not enforced.
  double coverage_threshold = 0.0;
};

/// The NormCommon fields of a ParamTable (P derives from NormCommon).
#define IMUBENCH_NORM_COMMON_FIELDS(P)                                                               \
  choice<P>("sensor", &P::sensor,                                                                    \
            {{"auto", ::imubench::calib::NormSensor::session},                                       \
             {"acc", ::imubench::calib::NormSensor::acc},                                            \
             {"mag", ::imubench::calib::NormSensor::mag}},                                           \
            "triad: auto (session kind), acc or mag"),                                               \
      choice<P>("input", &P::input,                                                                  \
                {{"auto", ::imubench::calib::NormInput::by_sensor},                                  \
                 {"pose_means", ::imubench::calib::NormInput::pose_means},                           \
                 {"samples", ::imubench::calib::NormInput::samples}},                                \
                "fitted points: auto (acc pose means, mag samples), pose_means or samples"),         \
      real<P>("ref_norm", &P::ref_norm, 0.0, 1e9, "", "reference norm; 0 = the session's ref_norm"), \
      choice<P>("solver", &P::solver,                                                                \
                {{"lm", ::imubench::calib::NormSolver::lm},                                          \
                 {"subplex", ::imubench::calib::NormSolver::subplex},                                \
                 {"bobyqa", ::imubench::calib::NormSolver::bobyqa}},                                 \
                "Ceres LM or NLopt cross-check"),                                                    \
      choice<P>("coverage_policy", &P::coverage_policy,                                              \
                {{"warn", ::imubench::calib::CoveragePolicy::warn},                                  \
                 {"refuse", ::imubench::calib::CoveragePolicy::refuse},                              \
                 {"off", ::imubench::calib::CoveragePolicy::off}},                                   \
                "input-data coverage check before the fit (docs/studies/calibration.md)"),           \
      real<P>("coverage_threshold", &P::coverage_threshold, 0.0, 8000.0, "bins",                     \
              "empty-bin threshold of the coverage check; 0 = report only")

/// The common parameters' table (a method without parameters of its own uses it as is).
const ParamTable<NormCommon>& norm_param_table();
/// The triad a method configured with these parameters calibrates.
SensorKind norm_sensor(const NormCommon& c);

/// Base of the norm-only calibrators: their parameters (NormCommon, or a struct deriving from it
/// with the method's own), the constructor and sensor() once; a method writes calibrate().
template <class P = NormCommon>
class NormCalibrator : public Calibrator {
 public:
  using Params = P;
  explicit NormCalibrator(const Params& p) : p_(p) {}
  SensorKind sensor() const override { return norm_sensor(p_); }

 protected:
  Params p_;
};

/// A method's fit of the prepared points: C, b with a status (ok, warning or failed).
struct MethodFit {
  Mat3 C = Mat3::Identity();
  Vec3 b = Vec3::Zero();
  Status status;
  int iterations = 0;
  double cost = 0.0;
  std::string start;  ///< the start used (iterative methods), logged in the status message
};

struct Prepared {
  std::vector<Vec3> y;  ///< the points to fit
  double ref = 1.0;
  SensorKind kind = SensorKind::acc;
  bool pose_means = false;
  CoverageReport coverage;
  /// Distinct directions of the points about their centroid (counted up to kDirectionCap).
  std::size_t directions = 0;
};

/// Points closer than this angle (deg) count as one direction; counting stops at the cap.
inline constexpr double kDirectionSeparationDeg = 5.0;
inline constexpr std::size_t kDirectionCap = 12;
/// Greedy count of the directions of (y - centroid) more than kDirectionSeparationDeg apart.
std::size_t distinct_directions(const std::vector<Vec3>& y);

/// Checks and prepares the session; returns a failed CalibResult in `fail` when it cannot be fitted.
/// `acc_only` refuses sensor = mag (bad_input); `min_points` gives too_few_poses below it.
bool prepare_norm(const CalibSession& s, const NormCommon& c, const char* who, bool acc_only, std::size_t min_points,
                  Prepared& out, CalibResult& fail);

/// The CalibResult of a norm-only fit (model A = S·T from C, M not identified). A fit of
/// `n_params` parameters on fewer distinct directions is returned with warning{ill_conditioned}:
/// six positions fix only six of an ellipsoid's nine (the cross-axis terms are set by noise).
CalibResult finish_norm(const Prepared& pr, const CalibSession& s, const MethodFit& f, const char* who,
                        std::size_t n_params = 9);

/// The common LM step of the iterative methods: common start (or `start` if given) + norm_fit.
MethodFit iterative_fit(const Prepared& pr, const CalibSession& s, const NormCommon& c, CForm form, NormCost cost,
                        const std::vector<Mat3>& cov_over_n = {}, const Start* start = nullptr);

}  // namespace imubench::calib
