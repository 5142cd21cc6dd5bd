// gyro_temp_bias — temperature-dependent gyroscope bias (docs/calibration-gyro.md, RECONSTRUCTION):
// from static segments at several temperatures, per axis b(T) = b0 + b1 (T - T0) [+ b2 (T - T0)²]
// by linear LS, T0 the mean temperature. The model carries b0; `extra.temp_bias` = {T0, b0, b1, b2}.
#pragma once

#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class GyroTempBias final : public Calibrator {
 public:
  struct Params {
    /// Polynomial order in T: 1 (default, >= 3 segments) or 2 (>= 4 segments).
    int order = 1;
    /// Smallest accepted temperature span over the segments (°C, default 2).
    double min_span_c = 2.0;
  };
  static const ParamTable<Params>& param_table();
  explicit GyroTempBias(const Params& p) : p_(p) {}
  static Descriptor describe();
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return SensorKind::gyr; }

 private:
  Params p_;
};

}  // namespace imubench
