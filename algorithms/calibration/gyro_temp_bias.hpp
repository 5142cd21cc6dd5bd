// gyro_temp_bias — temperature-dependent gyroscope bias (docs/calibration-gyro.md, RECONSTRUCTION):
// from static segments at several temperatures, per axis b(T) = b0 + b1 (T - T0) [+ b2 (T - T0)²]
// by linear LS, T0 the mean temperature. The model carries b0; `extra.temp_bias` = {T0, b0, b1, b2}.
#pragma once

#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

struct GyroTempBiasParams {
  /// Polynomial order in T: 1 (default, >= 3 segments) or 2 (>= 4 segments).
  int order = 1;
  /// Smallest accepted temperature span over the segments (°C, default 2).
  double min_span_c = 2.0;
};

class GyroTempBias final : public TriadCalibrator<GyroTempBiasParams, SensorKind::gyr> {
 public:
  using TriadCalibrator::TriadCalibrator;
  static const ParamTable<Params>& param_table();
  static Descriptor describe();
  CalibResult calibrate(const CalibSession& session) const override;
};

}  // namespace imubench
