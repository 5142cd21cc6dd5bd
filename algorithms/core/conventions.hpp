// Conventions of imubench, written once (docs/conventions.md says the same in prose).
//
// - Internal units are SI: s, Hz, m/s^2, rad/s, rad; the magnetic field in microtesla (uT).
//   Conversion happens only at the borders (config keys carry unit suffixes, tables print the
//   thesis's units). Declared exceptions: detectors compute in the units of their `units`
//   parameter (default g and deg/s) and 1-D limb-angle filters in deg and deg/s, because their
//   published thresholds and step sizes are defined in those units; their inputs and outputs stay SI.
// - Earth frame ENU (x east, y north, z up). Quaternions [w x y z]; q_eb rotates body-frame
//   vectors into the earth frame: v_e = q_eb * v_b * conj(q_eb).
// - Euler angles: roll (x), pitch (y), yaw (z), ZYX order: R = Rz(yaw) Ry(pitch) Rx(roll).
// - Frame suffixes in names: acc_b (body), g_e (earth), q_eb (body to earth).
// - dt is always explicit: real data are sampled non-uniformly.
#pragma once

#include <numbers>

namespace imubench {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;
/// Standard gravity (m/s^2), the default g0 of detectors and the synthesizer's earth model.
inline constexpr double kStandardGravity = 9.80665;
/// 1 Gauss = 100 uT.
inline constexpr double kUtPerGauss = 100.0;
/// Default magnetic field magnitude: 0.432 Gauss (Granada, the thesis's reference), in uT.
inline constexpr double kDefaultFieldUt = 43.2;

inline constexpr double deg2rad(double deg) { return deg * kDegToRad; }
inline constexpr double rad2deg(double rad) { return rad * kRadToDeg; }

}  // namespace imubench
