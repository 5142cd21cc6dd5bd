// Session builder: turns a recording (ImuSeries) into the CalibSession of one triad, from its
// per-sample `label` column (x_p..z_a, pose_NN poses; x_rot.., turn_NN rotations) or, without
// labels, from the static-interval detector (docs/studies/calibration.md#static-interval-detector).
// Used by `imubench apply`.
#pragma once

#include "algorithms/calibration/static_detector.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/types.hpp"

namespace imubench {

struct SessionOptions {
  /// Reference norm; 0 (default): 9.80665 m/s² for acc and gyr (the accelerometer's gravity), 1 for mag.
  double ref_norm = 0.0;
  /// Detector used when the series has no labels (on the accelerometer for acc and gyr, on the
  /// magnetometer for mag). Labels always win.
  StaticDetectorParams detector;
  bool detect_when_unlabelled = true;
};

/// The session of triad `kind`: y = that triad, acc_y / mag_y the aiding triads, t_s, temp_c,
/// unit_in "counts" or "si" from the series' units.
CalibSession session_from_series(const ImuSeries& s, SensorKind kind, const SessionOptions& o = {});

/// True for a pose label (x_p..z_a, pose_NN) and for a rotation label (x_rot.., turn_NN).
bool is_pose_label(const std::string& l);
bool is_rotation_label(const std::string& l);

}  // namespace imubench
