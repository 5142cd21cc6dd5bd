// The data types that flow through imubench: one recording (`ImuSeries`) with optional truth.
// Everything here is SI (see conventions.hpp) unless `units` says a triad is in raw counts.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/core/sensor_model.hpp"

namespace imubench {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
/// Quaternion [w x y z] (Eigen stores x y z w internally; construct with Quat(w, x, y, z)).
using Quat = Eigen::Quaterniond;

/// Unit system of one triad in a series.
enum class TriadUnits : std::uint8_t { si, counts };

struct Units {
  TriadUnits acc = TriadUnits::si;
  TriadUnits gyr = TriadUnits::si;
  TriadUnits mag = TriadUnits::si;
  bool all_si() const { return acc == TriadUnits::si && gyr == TriadUnits::si && mag == TriadUnits::si; }
};

/// Bout type of the daily-activity synthesizer (and of labelled real recordings).
enum class Activity : std::uint8_t { rest, walk, run, sit_stand, jump, lie_down, small, rotate, translate, pose, turn };
const char* activity_name(Activity a);

/// A contiguous sample range [start, end) with its activity.
struct Segment {
  std::size_t start = 0, end = 0;
  Activity activity = Activity::rest;
};

/// A static calibration pose (truth of the calibration sessions).
struct Pose {
  std::size_t start = 0, end = 0;  ///< [start, end) sample range of the hold
  Quat q_eb = Quat::Identity();
  Vec3 g_b = Vec3::Zero();  ///< true specific force in body axes (m/s^2)
  Vec3 m_b = Vec3::Zero();  ///< true field in body axes (uT)
  std::string label;        ///< x_p..z_a, pose_NN
};

/// A rotation of a calibration session (truth of the gyro procedures).
struct Turn {
  std::size_t start = 0, end = 0;
  Vec3 axis_b = Vec3::UnitZ();
  double angle_rad = 0.0;  ///< integral of the true rate along the axis
  double told_rad = 0.0;   ///< what the calibrator is told (angle + protractor error)
  std::string label;       ///< x_rot, y_rot, z_rot, turn_NN
};

/// Earth model: gravity and the magnetic field (ENU).
struct Earth {
  double gravity_m_s2 = 9.80665;
  double mag_field_ut = 43.2;
  double mag_dip_rad = 53.0 * 3.14159265358979323846 / 180.0;
  double mag_declination_rad = 0.0;
  Vec3 g_e() const { return Vec3(0.0, 0.0, -gravity_m_s2); }
  /// m_e = F (cos I sin D, cos I cos D, -sin I), north = +y.
  Vec3 m_e() const;
};

/// Magnetometer iron terms kept apart for reports (folded into Truth::mag for comparison).
struct MagIron {
  Mat3 soft_w = Mat3::Identity();
  Vec3 hard_h_ut = Vec3::Zero();
};

/// Everything the synthesizer knows about a signal (per-sample vectors have the length of t_s).
struct Truth {
  std::vector<Quat> q_eb;
  std::vector<Vec3> omega_b, f_b, m_b, acc_lin_e;
  std::vector<double> angle_rad, angle_rate_rad_s;  ///< limb_pitch only
  std::vector<std::uint8_t> active, intensity;      ///< 1 in a bout (fades included) / high class
  std::vector<Activity> activity;
  std::vector<std::uint8_t> mag_disturbed, saturated;
  SensorModel acc, gyr, mag;  ///< true static models in output units, iron folded into A, b
  MagIron iron;
  std::vector<Vec3> bias_acc, bias_gyr, bias_mag;
  std::vector<double> temp_true_c;
  std::vector<Segment> segments;
  std::vector<Pose> poses;
  std::vector<Turn> turns;
  Earth earth;
  std::uint64_t data_seed = 0;
};

/// One recording: explicit sample times, the three triads, temperature, and optional truth.
struct ImuSeries {
  double fs_hz = 0.0;  ///< nominal rate; use t_s for the actual sampling instants
  Units units;
  std::vector<double> t_s;
  std::vector<Vec3> acc_b, gyr_b, mag_b;  ///< mag_b empty when !has_mag
  std::vector<double> temp_c;             ///< may be empty
  std::vector<std::string> label;         ///< per-sample section label (calibration), may be empty
  bool has_mag = false;
  std::string source;  ///< "synth:daily_activity", "broad:01_undisturbed_slow_rotation_A", ...
  std::optional<Truth> truth;

  std::size_t size() const { return t_s.size(); }
  /// dt of sample k (k >= 1: t_s[k] - t_s[k-1]; k = 0: 1 / fs_hz).
  double dt(std::size_t k) const { return k == 0 ? 1.0 / fs_hz : t_s[k] - t_s[k - 1]; }
};

/// Throws std::invalid_argument when the series is not SI or its channels have inconsistent
/// lengths. `who` names the algorithm for the message ("filters and detectors need SI: calibrate first").
void require_si(const ImuSeries& s, const char* who, bool need_mag = false);

}  // namespace imubench
