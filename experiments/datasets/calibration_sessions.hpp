// The real calibration sessions of docs/studies/calibration.md#real-data (data README
// "calibration"):
//   imucal_ferraris  "example_ferraris_session" (102.4 Hz, deg/s and m/s² -> SI, sections from
//                    _list.json) and "annotated_session" (204.8 Hz raw counts, `part` labels;
//                    t = samples / 204.8, so the gaps between parts are kept);
//   imu_tk_xsens     "xsens" (acc + gyro txt, raw counts, 100 Hz, the files' own times);
//   sunsided_sphere  "mpu6050" (acc g -> m/s² with 9.80665, gyro deg/s -> rad/s, temperature;
//                    ~99 Hz, the files' times) and "hmc5883l" (magnetometer only, Gauss -> µT,
//                    ~77 Hz, its own times; not resampled: the rates differ and are bursty);
//   ck_tumble        "acc_mag_log" (acc g -> m/s², mag Gauss -> µT; the rate is not published:
//                    fs_hz = 1 and t = sample index, attributes["fs_unknown"] = "1").
// Labelled sessions carry per-sample `series.label` ("" outside sections) and truth.poses /
// truth.turns with the section ranges (turn angles: magnitude 2π, the sign is the procedure's).
#pragma once

#include <memory>

#include "experiments/datasets/dataset.hpp"

namespace imubench::datasets {

/// Fills truth.poses (x_p..z_a, pose_*) and truth.turns (*_rot, turn_*) from contiguous runs of
/// series.label; the truth is created when absent.
void sections_from_labels(ImuSeries& s);

std::unique_ptr<Dataset> make_imucal_ferraris_dataset();
std::unique_ptr<Dataset> make_imu_tk_xsens_dataset();
std::unique_ptr<Dataset> make_sunsided_sphere_dataset();
std::unique_ptr<Dataset> make_ck_tumble_dataset();

}  // namespace imubench::datasets
