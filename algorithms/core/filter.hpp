// Orientation filters (docs/studies/orientation.md#common-conventions): causal, sample by sample.
//   prepare(series)  optional, records whole-record statistics for the non-causal forms the thesis used
//   reset(fs_hz, initial)  derived coefficients; initial == nullptr: initialise from the first sample
//   update(gyr_b, acc_b, mag_b or nullptr, dt)   SI inputs
//   q_eb()           ENU, body -> earth;  angle() for the 1-D limb-angle filters (rad)
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "algorithms/core/types.hpp"

namespace imubench {

/// Observable internal values (Fusion-style flags and gains), name -> value: the registry-level view
/// of a filter's typed internals (e.g. Kf::Internals, returned by Kf::internals()).
using Diagnostics = std::vector<std::pair<std::string, double>>;

/// The name/value view of typed internals `s`, whose `s.each(f)` calls f(name, value) once per field
/// (a flag as 1 or 0): each() is the one place a filter names its fields.
template <class S>
Diagnostics diagnostics_of(const S& s) {
  Diagnostics d;
  s.each([&d](const char* name, double value) { d.emplace_back(name, value); });
  return d;
}

struct FilterOutput {
  std::vector<Quat> q_eb;         ///< one per input sample
  std::vector<double> angle_rad;  ///< 1-D limb angle per sample (every filter: projection of its gravity axis)
};

/// A per-series precomputation a filter shares with every other evaluation of the same series that
/// asks for the same key (the gating marker, QUEST attitudes, the 1-D filters' inputs: none depends
/// on the parameters being tuned). Whoever evaluates many parameter sets on one series computes each
/// key once and hands the value to `use` before run(); a filter given nothing computes it itself.
struct SharedInput {
  std::string key;  ///< equal keys give equal values for a series
  std::function<std::shared_ptr<const void>(const ImuSeries&)> compute;
  std::function<void(std::shared_ptr<const void>)> use;  ///< the next run() takes this value
};

/// The 1-D angle convention of every filter: the accelerometer projection atan2(-v_x, v_z) applied to
/// the filter's gravity direction in body axes v = R(q_eb)^T e_z
/// (docs/studies/orientation.md#common-conventions).
double limb_angle_of(const Quat& q_eb);

class OrientationFilter {
 public:
  virtual ~OrientationFilter() = default;
  virtual void prepare(const ImuSeries& /*series*/) {}
  virtual void reset(double fs_hz, const Quat* initial) = 0;
  virtual void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) = 0;
  virtual Quat q_eb() const = 0;
  /// 1-D limb angle (rad). Default: limb_angle_of(q_eb()); the 1-D filters return their own state.
  virtual double angle() const { return limb_angle_of(q_eb()); }
  /// True when update() uses the magnetometer (9D mode) — the caller passes mag_b only then.
  virtual bool uses_mag() const { return false; }
  /// The name/value view of the filter's typed internals (diagnostics_of); none by default.
  virtual Diagnostics diagnostics() const { return {}; }
  /// The shareable precomputations of this filter's next run (see SharedInput); none by default.
  virtual std::vector<SharedInput> shared_inputs() { return {}; }

  /// Batch form: prepare, reset(fs, nullptr), update over every sample (mag when uses_mag()).
  FilterOutput run(const ImuSeries& series) { return run_batch(series, true, true); }
  /// As run(series); with with_q = false out.q_eb stays empty (the 1-D RMSE needs only the angle,
  /// and the attitude of a 1-D filter costs a sincos per sample); with with_angle = false a 3-D
  /// filter leaves out.angle_rad empty (the quaternion metrics need no per-sample atan2).
  FilterOutput run(const ImuSeries& series, bool with_q, bool with_angle = true) { return run_batch(series, with_q, with_angle); }
  /// The sample-by-sample form through update(): what run() must equal (tests, benchmarks).
  FilterOutput run_streaming(const ImuSeries& series, bool with_q, bool with_angle = true);
  /// Parameter lanes (docs/architecture.md#parameter-lanes): out[i] has the bits of
  /// lanes[i]->run(series, with_q, with_angle). Every lane is a filter of this filter's class built
  /// from a parameter set that differs from this one's only in the descriptor's `lane_params`; a
  /// filter with a lane kernel runs them together, one per SIMD lane. The lanes' state afterwards is
  /// unspecified (run them again to use them). Default: run() of each lane in turn.
  virtual std::vector<FilterOutput> run_lanes(const std::vector<OrientationFilter*>& lanes, const ImuSeries& series, bool with_q,
                                              bool with_angle);

 protected:
  /// True for the 1-D limb-angle filters (kf, lms, ...), whose angle() is their output: run_streaming
  /// records it even with with_angle = false. Callers tell the two kinds apart by the descriptor
  /// (AlgorithmKind::limb_angle_filter).
  virtual bool angle_is_output() const { return false; }
  /// The start of a run: the SI check, prepare(series), reset(fs, nullptr), and the outputs the
  /// flags ask for reserved.
  FilterOutput begin_run(const ImuSeries& series, bool with_q, bool with_angle);
  /// run()'s implementation: run_streaming unless a family has a batch path with the same numbers.
  virtual FilterOutput run_batch(const ImuSeries& series, bool with_q, bool with_angle) {
    return run_streaming(series, with_q, with_angle);
  }
};

}  // namespace imubench
