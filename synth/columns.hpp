// The per-sample columns of a synthesized series, described once (docs/synth.md, "Truth"): the
// stages size and fill them, the timing stage compacts them after drops, and the CSV writer and
// reader take their names and order from the same list, so a new truth column is one line here.
#pragma once

#include <string>
#include <vector>

#include "algorithms/core/types.hpp"

namespace imubench::synth {

/// When a column holds one value per sample.
enum class Presence {
  always,    ///< every synthesized series
  labelled,  ///< calibration sessions (the CSV writes the column blank otherwise)
  angle,     ///< limb_pitch (the CSV omits the column otherwise)
};

/// A column's CSV stem (a 3-vector adds _x _y _z, a quaternion _w _x _y _z) and its presence.
struct ColumnInfo {
  const char* name;
  Presence presence;
};

/// The series' channels in CSV order (t, gyr, acc, mag, temp_c, label); `Series` is ImuSeries,
/// const or not. mag is present when has_mag.
template <class Series, class F>
void for_each_series_column(Series& s, F&& f) {
  f(ColumnInfo{"t", Presence::always}, s.t_s);
  f(ColumnInfo{"gyr", Presence::always}, s.gyr_b);
  f(ColumnInfo{"acc", Presence::always}, s.acc_b);
  f(ColumnInfo{"mag", Presence::always}, s.mag_b);
  f(ColumnInfo{"temp_c", Presence::always}, s.temp_c);
  f(ColumnInfo{"label", Presence::labelled}, s.label);
}

/// The truth columns in CSV order; `TruthT` is Truth, const or not.
template <class TruthT, class F>
void for_each_truth_column(TruthT& t, F&& f) {
  f(ColumnInfo{"true_q_eb", Presence::always}, t.q_eb);
  f(ColumnInfo{"true_omega_b", Presence::always}, t.omega_b);
  f(ColumnInfo{"true_f_b", Presence::always}, t.f_b);
  f(ColumnInfo{"true_m_b", Presence::always}, t.m_b);
  f(ColumnInfo{"true_acc_lin_e", Presence::always}, t.acc_lin_e);
  f(ColumnInfo{"true_angle_rad", Presence::angle}, t.angle_rad);
  f(ColumnInfo{"true_angle_rate_rad_s", Presence::angle}, t.angle_rate_rad_s);
  f(ColumnInfo{"true_active", Presence::always}, t.active);
  f(ColumnInfo{"true_intensity", Presence::always}, t.intensity);
  f(ColumnInfo{"true_activity", Presence::always}, t.activity);
  f(ColumnInfo{"true_mag_disturbed", Presence::always}, t.mag_disturbed);
  f(ColumnInfo{"true_saturated", Presence::always}, t.saturated);
  f(ColumnInfo{"true_bias_acc", Presence::always}, t.bias_acc);
  f(ColumnInfo{"true_bias_gyr", Presence::always}, t.bias_gyr);
  f(ColumnInfo{"true_bias_mag", Presence::always}, t.bias_mag);
  f(ColumnInfo{"true_temp_c", Presence::always}, t.temp_true_c);
}

/// Every per-sample column of a series with truth (series first).
template <class F>
void for_each_column(ImuSeries& s, Truth& t, F&& f) {
  for_each_series_column(s, f);
  for_each_truth_column(t, f);
}

}  // namespace imubench::synth
