// The resolved synthesizer configuration (SI inside), read from `[source]` and `[synth.*]` by
// params.cpp. RECONSTRUCTION: every default is our choice, calibrated on the recordings of
// docs/synth.md#realism-targets.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/core/types.hpp"
#include "synth/config.hpp"
#include "synth/rng.hpp"

namespace imubench::synth {

using cfg::Range;

/// One draw from a scalar-or-range key (a scalar still consumes its draw, so sweeping shifts nothing).
inline double draw(SeqRng& r, const Range& x) { return r.uniform(x.lo, x.hi); }

struct TriadParams {
  SensorKind kind = SensorKind::acc;
  std::string model_dist = "uniform";
  Range scale_err, nonorth, misalign;  ///< dimensionless, rad, rad
  Range bias0;                         ///< SI; scalar x -> U[-x, x], range -> U[lo, hi]
  Vec3 offset = Vec3::Zero();          ///< SI, a known offset per axis added to b0 (e.g. fitted to a rest)
  Range soft_iron, hard_iron;          ///< mag only
  std::optional<Range> noise_density;  ///< SI/sqrt(Hz)
  std::optional<Range> noise_sd;       ///< SI at the series rate
  Range bias_rw;                       ///< SI/sqrt(s)
  Range bias_inst;                     ///< SI
  double bias_tau_s = 100.0;
  double range = 0.0;                  ///< saturation (SI), 0 = none
  Vec3 gain = Vec3::Zero();            ///< counts per SI unit, 0 = unset
  Vec3 zero = Vec3::Zero();            ///< counts
  double count_min = -1e300, count_max = 1e300;
  Vec3 lsb = Vec3::Zero();             ///< SI, 0 = unset
  bool quantize = true;
  // gyr
  double g_sens = 0.0;                 ///< rad/s per m/s^2
  Range temp_coeff;                    ///< SI per degC (gyr: rad/s/C, acc: m/s^2/C)
  double temp_coeff2 = 0.0;            ///< gyr: rad/s/C^2
  bool temp_coeff_positive = false;
  // mag disturbances
  double dist_rate_per_min = 0.0;
  Range dist_s{2.0, 10.0}, dist_ut{5.0, 30.0};
  double dist_onset_s = 0.5, dist_body_prob = 0.5;
};

struct TempParams {
  Range ambient_c{25, 25}, self_heat_c{0, 0}, self_heat_tau_s{480, 480}, since_power_on_s{0, 600};
  double rw_c_rts = 0.002, ramp_c = 0.0, ref_c = 25.0, lsb_c = 0.0, noise_c = 0.05;
};

struct TimingParams {
  double jitter_s = 0.0;
  bool jitter_timestamp = false;
  double drop_prob = 0.0, drop_burst_mean = 1.0;
};

struct Hole {
  double theta_rad, phi_rad, half_angle_rad;
};

struct LimbParams {
  double radius_m = 0.25;
  std::string intensity = "low";
  Range low_hz{0.05, 0.4}, low_amp{}, high_hz{0.6, 2.2}, high_amp{}, mixed_seg_s{5, 15};
  /// When set, a class's sines are rescaled to this rms angular acceleration (rad/s^2): the
  /// tangential acceleration r theta'' the accelerometer's angle suffers from.
  std::optional<Range> low_acc_rms, high_acc_rms;
  std::optional<Range> low_rate_rms, high_rate_rms;  ///< the same for the rms rate (rad/s)
  std::optional<Range> mixed_high_seg_s;             ///< high segments of the mixed class (unset: mixed_seg_s)
  double mixed_fade_s = 1.0, lead_rest_s = 3.0, fade_in_s = 1.0;
  Range theta0{}, heading{}, n_sines{3, 5};
};

struct DailyParams {
  Range first_rest_s{5, 10}, rest_gap_s{2, 10};
  std::array<double, 6> weights{0.25, 0.10, 0.15, 0.10, 0.10, 0.30};  ///< walk run sit jump lie small
  long n_bouts_max = 8;
  Range mount_tilt{}, heading{};
  double fade_s = 0.3;
  bool foot = false;
  std::optional<double> snr_db;
  // variability (stream VARIATION; every default off): stride-to-stride variation of cadence and
  // amplitude, a drift of a bout's intensity from its start to its end, bouts following each other
  // without rest
  Range gait_cadence_cv{}, gait_amp_cv{}, bout_drift{};
  double transition_prob = 0.0;
  Range foot_walk_stance{}, foot_run_stance{};  ///< foot: stance fraction of a stride (0 = sinusoidal swing)
  // walk
  Range walk_s{4, 15}, walk_step_hz{1.6, 2.2}, walk_acc_v{}, walk_acc_ap{}, walk_acc_ml{}, walk_roll{}, walk_pitch{},
      walk_yaw{}, walk_turn{}, walk_turn_s{1, 2};
  double walk_turn_prob = 0.5;
  // run
  Range run_s{4, 12}, run_step_hz{2.5, 3.0}, run_peak{}, run_acc_ap{};
  double run_stance = 0.4;
  // foot placement peaks
  Range foot_walk_gyr{}, foot_run_gyr{}, foot_walk_acc{}, foot_run_acc{};
  // sit_stand
  Range sit_move_s{1.5, 3}, sit_hold_s{2, 8}, sit_lean{}, sit_drop_m{0.3, 0.5}, sit_recline{};
  // jump
  Range jump_n{1, 5}, jump_pause_s{0.2, 0.6}, jump_flight_s{0.3, 0.5}, jump_push_s{0.25, 0.35},
      jump_land_s{0.10, 0.20}, jump_pitch{};
  // lie_down
  Range lie_move_s{2, 4}, lie_hold_s{2, 10}, lie_pitch{}, lie_roll{}, lie_drop_m{-0.8, -0.5};
  // small
  Range small_s{3, 10}, small_acc{}, small_hz{2, 5}, small_sway{};
};

struct Rot3dParams {
  std::string speed = "slow";
  Range rot_hz{0.05, 0.5};
  double rate_rms = 0.0;  ///< rad/s
  long n_sines = 4;
  bool breaks = false;
  Range pause_s{5, 15}, pause_every_s{10, 30};
  double lead_rest_s = 5.0, fade_s = 1.0;
  Range trans_hz{0.5, 3};
  double trans_acc_rms = 0.0;
};

struct CalibParams {
  // common
  Range hold_s{5, 10};
  double transition_min_s = 1.5, transition_rate = 0.0, placement_sd = 0.0, lead_rest_s = 10.0;
  long sets = 5;
  // six position
  bool ferraris_rotations = true;
  Range ferraris_rate{};
  // random static
  long n_poses = 24;
  bool gravity_uniform = false;
  // sphere
  double sphere_duration_s = 120.0, n_sweeps = 3.618, sphere_turns = 20.0, ramp_s = 2.0;
  std::vector<Hole> holes;
  long random_holes = 0;
  Range hole_half_angle{};
  bool hole_ref_mag = true, hole_remove = true;
  // gyro rotations
  std::string mode = "known_angle";
  long n_turns = 4;
  double turn_deg = 180.0;
  Range tilt{}, yaw{}, turn_rate{};
  double turn_angle_err = 0.0;
  bool rest_pose = false;  ///< label the initial rest as the first static pose ("pose_rest")
};

/// A measured trajectory (replay.cpp).
struct ReplayData {
  std::vector<double> t;
  std::vector<Quat> q;
  std::vector<Vec3> w, a;
  std::vector<std::uint8_t> active;
};

struct ReplayParams {
  std::string trajectory_csv;
  double fs_hz = 0.0;
  std::shared_ptr<const ReplayData> data;
};

struct Params {
  std::string scenario;  ///< canonical name
  std::string preset;
  double fs_hz = 40.0, duration_s = 60.0;
  bool counts = false;
  std::string model_scope = "trial";
  Earth earth;
  TriadParams acc, gyr, mag;
  TempParams temp;
  TimingParams timing;
  LimbParams limb;
  DailyParams daily;
  Rot3dParams rot;
  CalibParams calib;
  ReplayParams replay;
  bool is_calibration() const { return scenario.rfind("calib_", 0) == 0; }
};

/// Reads a replay trajectory CSV; ConfigError naming FILE:LINE on bad input.
std::shared_ptr<const ReplayData> read_replay_csv(const std::string& path, double fs_hz);

/// Reads and validates; `docs` set -> documentation mode (tables may be null).
Params read_params(const toml::table* source, const toml::table* synth, const std::string& origin, cfg::Context& ctx);

extern const char* const kScenarioNames[];

}  // namespace imubench::synth
