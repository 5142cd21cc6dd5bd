// Shared pieces of the gyroscope procedures (docs/calibration-gyro.md): static bias, the temperature
// model of the bias b(T), saturation and dropout checks, integration with explicit dt, and the
// calibrated rate of a fitted result (what the engine scores turns with).
#pragma once

#include <optional>
#include <vector>

#include "algorithms/core/calibrator.hpp"

namespace imubench::calib {

/// Sample-weighted mean of the gyro over the session's static poses.
Vec3 gyro_static_bias(const CalibSession& s);
/// ∫(y - b)dt over [begin, end) by the trapezoid rule on t_s, with one bias per sample (b[n] for
/// y[n]: a constant, or b(T_n)).
Vec3 integrate_trapezoid(const CalibSession& s, std::size_t begin, std::size_t end, const std::vector<Vec3>& b);
/// failed{bad_input} when a sample in [begin, end) lies within 0.5 % of the segment's rails
/// (the largest |value| in the whole session is taken as the rail when none is declared).
Status check_saturation(const CalibSession& s, std::size_t begin, std::size_t end, double rail = 0.0);
/// 5 median time steps of the session: a longer step means samples are missing there (a dropout, or
/// a section cut out of the recording), so the rotation over it cannot be integrated. +inf below 3 samples.
double dropout_step(const CalibSession& s);
/// True when a time step inside [begin, end) is longer than `max_step` (dropout_step).
bool has_dropout(const CalibSession& s, std::size_t begin, std::size_t end, double max_step);

/// Temperature model of the gyro bias (docs/calibration-gyro.md): per axis
/// b(T) = b0 + b1 (T − T0) + b2 (T − T0)², T0 the mean temperature of the fitted segments.
struct TempBias {
  double T0 = 0.0;
  Vec3 b0 = Vec3::Zero(), b1 = Vec3::Zero(), b2 = Vec3::Zero();
  Vec3 at(double T) const { return b0 + (T - T0) * b1 + (T - T0) * (T - T0) * b2; }
  /// The CalibResult::extra "temp_bias" values {T0, b0[3], b1[3], b2[3]}.
  std::vector<double> values() const;
  /// From a result's extra "temp_bias"; empty when it has none (a constant bias).
  static std::optional<TempBias> of(const CalibResult& r);
};

/// The smallest temperature span over the static poses a b(T) fit accepts.
inline constexpr double kMinTempSpanC = 2.0;

/// b(T) of `order` (1 or 2) by linear LS over the mean temperature and mean rate of every static
/// pose. failed{bad_input} without temp_c, failed{too_few_poses} below order + 2 poses,
/// failed{insufficient_temperature_range} when the poses span less than min_span_c.
Status fit_temp_bias(const CalibSession& s, int order, double min_span_c, const char* who, TempBias& out);

/// fit_temp_bias of `order` (span >= kMinTempSpanC) into `out` when order > 0; else `out` stays empty
/// (a constant bias).
Status temp_bias_model(const CalibSession& s, int order, const char* who, std::optional<TempBias>& out);

/// The bias of every sample of the session: b(T_n) when `temp` is set, else `constant`.
std::vector<Vec3> per_sample_bias(const CalibSession& s, const Vec3& constant, const std::optional<TempBias>& temp);

/// The calibrated rate of a gyro result: A⁻¹ (y − b(T)), with b(T) from extra "temp_bias" when the
/// result has one, else the model's constant b.
class GyroCorrection {
 public:
  explicit GyroCorrection(const CalibResult& r) : model_(r.model), temp_(TempBias::of(r)) {}
  Vec3 bias(double temp_c) const { return temp_ ? temp_->at(temp_c) : model_.b; }
  Vec3 rate(const Vec3& y, double temp_c) const { return model_.invert(y - bias(temp_c) + model_.b); }

 private:
  SensorModel model_;
  std::optional<TempBias> temp_;
};

}  // namespace imubench::calib
