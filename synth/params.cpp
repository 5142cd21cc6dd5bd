#include "synth/params.hpp"

#include <cmath>
#include <filesystem>

#include "algorithms/core/conventions.hpp"
#include "synth/presets.hpp"

namespace imubench::synth {

using cfg::Qty;
using cfg::Section;

const char* const kScenarioNames[] = {"daily_activity",
                                      "limb_pitch",
                                      "random_rotation_3d",
                                      "calib_six_position",
                                      "calib_random_static",
                                      "calib_sphere",
                                      "calib_gyro_rotations",
                                      "replay",
                                      nullptr};

namespace {

constexpr double kD = kDegToRad;
constexpr double kG = kStandardGravity;

Range deg(double lo, double hi) { return {lo * kD, hi * kD}; }
Range g(double lo, double hi) { return {lo * kG, hi * kG}; }
Range fixed(double v) { return {v, v}; }

std::string canonical_scenario(const std::string& s) {
  if (s == "six_position") return "calib_six_position";
  if (s == "random_static") return "calib_random_static";
  if (s == "sphere") return "calib_sphere";
  if (s == "gyro_rotations") return "calib_gyro_rotations";
  return s;
}

const toml::table* sub(const toml::table* t, const char* key) {
  if (!t) return nullptr;
  const toml::node* n = t->get(key);
  return n ? n->as_table() : nullptr;
}

void read_triad(cfg::Context& ctx, const toml::table* synth, const toml::table& preset, SensorKind kind,
                TriadParams& p) {
  const char* name = sensor_kind_name(kind);
  const std::string pre = name;
  const toml::table* sensor = sub(synth, "sensor");
  if (sensor && sensor->get(name) && !sensor->get(name)->is_table())
    throw ConfigError(ctx.origin + ": synth.sensor." + pre + ": expected a table");
  Section s(ctx, "synth.sensor." + pre, sub(sensor, name), sub(sub(&preset, "sensor"), name));
  p.kind = kind;
  const Qty q = kind == SensorKind::acc ? Qty::acc : kind == SensorKind::gyr ? Qty::rate : Qty::field;
  const std::string u = kind == SensorKind::acc ? "m_s2" : kind == SensorKind::gyr ? "dps" : "ut";
  const std::string un = kind == SensorKind::acc ? "mg" : u;  // noise keys are documented in mg
  auto k = [&](const std::string& stem, const std::string& unit) { return pre + "_" + stem + "_" + unit; };

  p.model_dist = s.choice("model_dist", "uniform", {"uniform", "normal"},
                          "per-device draws: uniform (x = half-width) or normal (x = sd)");
  const double def_scale = kind == SensorKind::mag ? 0.05 : 0.03;
  const double def_nonorth = kind == SensorKind::mag ? 2.0 : 1.0;
  p.scale_err = s.range("scale_err", Qty::none, fixed(def_scale), "scale-factor error: s_i = 1 + eps_i", 0.0, 0.5);
  p.nonorth = s.range("nonorth_deg", Qty::angle, fixed(def_nonorth * kD),
                      "non-orthogonality: alpha, beta, gamma = 90 deg + draw", 0.0, 10 * kD);
  p.misalign = s.range("misalign_deg", Qty::angle, fixed(2.0 * kD), "misalignment angles phi, theta, psi", 0.0, 45 * kD);
  const double def_bias0 = kind == SensorKind::acc ? 0.5 : kind == SensorKind::gyr ? 2.0 * kD : 0.0;
  p.bias0 = s.range(kind == SensorKind::acc ? "acc_bias0_m_s2" : k("bias0", u), q, fixed(def_bias0),
                    "static offset b0 per axis: scalar x -> U[-x, x] (normal: N(0, x)); range -> U[lo, hi]");
  // Only when set: an unset key stays out of the resolved table (older configs keep their hash).
  if (s.doc_mode() || s.has(k("offset", u), q))
    p.offset = s.vec3(k("offset", u), q, Vec3::Zero(), "known offset per axis, added to the drawn b0 (twin: fitted to a rest)");
  if (kind == SensorKind::mag) {
    p.soft_iron = s.range("soft_iron", Qty::none, fixed(0.05), "soft iron W = I + E, E symmetric, E_ij ~ U[-x, x]", 0.0, 0.5);
    p.hard_iron = s.range("hard_iron_ut", Qty::field, fixed(20.0), "hard iron h: uniform in a ball of this radius (normal: sd per axis)", 0.0);
  }
  s.exclusive({{k("noise_density", un), q}, {k("noise_sd", un), q}}, "_rthz", "");
  p.noise_density = s.optional_range(k("noise_density", un) + "_rthz", q, "white noise density (sigma = ND sqrt(fs))", 0.0,
                                     cfg::kInf, "_rthz");
  p.noise_sd = s.optional_range(k("noise_sd", un), q, "white noise sd at the series rate (exclusive with the density)", 0.0);
  if (p.noise_density && p.noise_sd)
    s.fail(nullptr, k("noise_sd", un), "set only one of the noise density and the noise sd");
  p.bias_rw = s.range(k("bias_rw", un) + "_rts", q, fixed(0.0), "bias random walk K (unit/sqrt(s))", 0.0, cfg::kInf, "_rts");
  p.bias_inst = s.range(k("bias_inst", un), q, fixed(0.0), "bias instability: Gauss-Markov stationary sd", 0.0);
  p.bias_tau_s = s.number(pre + "_bias_tau_s", Qty::time, 100.0, "Gauss-Markov correlation time", 1e-6);
  const std::string ur = kind == SensorKind::acc ? "g" : kind == SensorKind::gyr ? "dps" : "gauss";
  p.range = s.number(k("range", ur), q, 0.0, "saturation range +-range per axis (0 = none)", 0.0);
  p.gain = s.vec3(pre + "_gain_counts_per_" + u, q, Vec3::Zero(), "ADC gain, counts per unit (0 = unset)", true);
  p.zero = s.vec3(pre + "_zero_counts", Qty::none, Vec3::Zero(), "ADC zero, counts");
  p.count_min = s.number(pre + "_count_min", Qty::none, -1e18, "lowest ADC count");
  p.count_max = s.number(pre + "_count_max", Qty::none, 1e18, "highest ADC count");
  p.lsb = s.vec3(k("lsb", un), q, Vec3::Zero(), "quantization step in SI output (0 = 1/gain, or none)");
  p.quantize = s.boolean("quantize", true, "quantize the output (counts or lsb)");
  if (kind == SensorKind::gyr) {
    p.g_sens = s.number("gyr_g_sens_dps_per_g", Qty::rate, 0.0, "g-sensitivity G = x U[-1,1]^3x3", 0.0, cfg::kInf, "_per_g") / kG;
    p.temp_coeff = s.range("gyr_temp_coeff_dps_per_c", Qty::rate, fixed(0.0), "offset c1 per degC (+-50 % per axis)", -cfg::kInf,
                           cfg::kInf, "_per_c");
    p.temp_coeff2 = s.number("gyr_temp_coeff2_dps_per_c2", Qty::rate, 0.0, "offset c2 per degC^2", -cfg::kInf, cfg::kInf, "_per_c2");
    p.temp_coeff_positive =
        s.choice("gyr_temp_coeff_sign", "random", {"random", "positive"}, "sign of c1 per axis") == "positive";
  }
  if (kind == SensorKind::acc)
    p.temp_coeff = s.range("acc_temp_coeff_mg_per_c", Qty::acc, fixed(0.0), "offset per degC", -cfg::kInf, cfg::kInf, "_per_c");
  if (kind == SensorKind::mag) {
    p.dist_rate_per_min = s.number("mag_dist_rate_per_min", Qty::none, 0.0, "magnetic disturbance events per minute", 0.0);
    p.dist_s = s.range("mag_dist_s", Qty::time, {2.0, 10.0}, "duration of one disturbance", 0.0);
    p.dist_ut = s.range("mag_dist_ut", Qty::field, {5.0, 30.0}, "disturbance magnitude", 0.0);
    p.dist_onset_s = s.number("mag_dist_onset_s", Qty::time, 0.5, "raised-cosine onset and release", 0.0);
    p.dist_body_prob = s.number("mag_dist_body_prob", Qty::none, 0.5, "probability that an event is body-fixed", 0.0, 1.0);
  }
  const char* others[2];
  int n = 0;
  for (const char* o : {"acc", "gyr", "mag"})
    if (pre != o) others[n++] = o;
  s.finish({others[0], others[1]});
}

void read_limb(Section& s, LimbParams& p) {
  p.radius_m = s.number("radius_m", Qty::length, 0.25, "sensor distance from the joint (body -z)", 0.0, 5.0);
  p.intensity = s.choice("intensity", "low", {"low", "high", "mixed"}, "motion intensity class");
  p.low_hz = s.range("low_hz", Qty::freq, {0.05, 0.4}, "component frequencies, low class", 0.0);
  p.low_amp = s.range("low_amp_deg", Qty::angle, deg(10, 30), "total amplitude, low class", 0.0);
  p.high_hz = s.range("high_hz", Qty::freq, {0.6, 2.2}, "component frequencies, high class", 0.0);
  p.high_amp = s.range("high_amp_deg", Qty::angle, deg(10, 30), "total amplitude, high class", 0.0);
  p.low_acc_rms = s.optional_range("low_acc_rms_dps2", Qty::ang_acc, "rms angular acceleration of the low class (rescales low_amp)", 0.0);
  p.high_acc_rms =
      s.optional_range("high_acc_rms_dps2", Qty::ang_acc, "rms angular acceleration of the high class (rescales high_amp)", 0.0);
  p.low_rate_rms =
      s.optional_range("low_rate_rms_dps", Qty::rate, "rms rate of the low class (rescales low_amp; not with low_acc_rms)", 0.0);
  p.high_rate_rms =
      s.optional_range("high_rate_rms_dps", Qty::rate, "rms rate of the high class (rescales high_amp; not with high_acc_rms)", 0.0);
  if (p.low_acc_rms && p.low_rate_rms) s.fail(nullptr, "low_rate_rms_dps", "set only one of low_acc_rms_dps2 and low_rate_rms_dps");
  if (p.high_acc_rms && p.high_rate_rms) s.fail(nullptr, "high_rate_rms_dps", "set only one of high_acc_rms_dps2 and high_rate_rms_dps");
  p.mixed_seg_s = s.range("mixed_seg_s", Qty::time, {5, 15}, "segment length of the mixed class", 0.1);
  p.mixed_high_seg_s =
      s.optional_range("mixed_high_seg_s", Qty::time, "length of the mixed class's high segments (unset: mixed_seg_s)", 0.1);
  p.mixed_fade_s = s.number("mixed_fade_s", Qty::time, 1.0, "cross-fade between low and high", 0.0);
  p.lead_rest_s = s.number("lead_rest_s", Qty::time, 3.0, "rest before the motion", 0.0);
  p.fade_in_s = s.number("fade_in_s", Qty::time, 1.0, "fade-in of the motion", 1e-3);
  p.theta0 = s.range("theta0_deg", Qty::angle, deg(-10, 10), "mean angle theta0");
  p.heading = s.range("heading_deg", Qty::angle, deg(0, 360), "heading psi0 of the joint axis");
  p.n_sines = s.range("n_sines", Qty::none, {3, 5}, "number K of sinusoids (integer draw)", 1, 32);
}

void read_daily(Section& s, DailyParams& p) {
  p.first_rest_s = s.range("first_rest_s", Qty::time, {5, 10}, "leading rest (>= 3 s)");
  if (p.first_rest_s.lo < 3.0) s.fail(nullptr, "first_rest_s", "the first rest must be >= 3 s (spectral detectors learn the noise)");
  p.rest_gap_s = s.range("rest_gap_s", Qty::time, {2, 10}, "rest between bouts", 0.0);
  if (const toml::node* w = s.raw("weights", "{walk=0.25, run=0.10, sit_stand=0.15, jump=0.10, lie_down=0.10, small=0.30}",
                                  "bout type probabilities")) {
    const toml::table* t = w->as_table();
    if (!t) s.fail(w, "weights", "expected a table {walk = ..., run = ...}");
    const char* names[6] = {"walk", "run", "sit_stand", "jump", "lie_down", "small"};
    p.weights.fill(0.0);
    for (const auto& [k, v] : *t) {
      int idx = -1;
      for (int i = 0; i < 6; ++i)
        if (k.str() == names[i]) idx = i;
      if (idx < 0) s.fail(&v, std::string("weights.").append(k.str()), "unknown bout type");
      if (!v.is_number()) s.fail(&v, std::string("weights.").append(k.str()), "expected a number");
      p.weights[std::size_t(idx)] = v.value<double>().value();
      if (p.weights[std::size_t(idx)] < 0) s.fail(&v, std::string("weights.").append(k.str()), "must be >= 0");
    }
    double sum = 0;
    for (double x : p.weights) sum += x;
    if (!(sum > 0)) s.fail(w, "weights", "at least one weight must be > 0");
  }
  p.n_bouts_max = s.integer("n_bouts_max", 8, 1, 1000, "maximum number of activity bouts");
  p.mount_tilt = s.range("mount_tilt_deg", Qty::angle, deg(0, 15), "sensor mounting tilt about a random axis", 0.0);
  p.heading = s.range("heading_deg", Qty::angle, deg(0, 360), "initial heading");
  p.fade_s = s.number("fade_s", Qty::time, 0.3, "fade of periodic bouts", 1e-3);
  p.foot = s.choice("placement", "trunk", {"trunk", "foot"}, "sensor placement (foot: foot-level gait)") == "foot";
  if (auto snr = s.optional_range("snr_db", Qty::none, "set white sd from this SNR (dB); unset = preset noise"))
    p.snr_db = snr->lo;
  // Variability keys: unset = off (and absent from the resolved table, so older configs keep their hash).
  auto off = [&](std::string_view key, double max, std::string_view doc) {
    return s.optional_range(key, Qty::none, doc, 0.0, max).value_or(Range{});
  };
  p.gait_cadence_cv = off("gait_cadence_cv", 0.3, "walk/run: step-frequency variation (rms, relative)");
  p.gait_amp_cv = off("gait_amp_cv", 0.3, "walk/run/small: amplitude variation (rms, relative)");
  p.bout_drift = off("bout_drift", 0.9, "walk/run/small: intensity change from bout start to end, +-x");
  p.transition_prob = off("transition_prob", 1.0, "probability that a bout follows the previous one without rest").lo;
  p.foot_walk_stance = off("foot_walk_stance", 0.8, "foot placement: stance fraction of a walking stride (unset: sinusoidal)");
  p.foot_run_stance = off("foot_run_stance", 0.8, "foot placement: stance fraction of a running stride (unset: sinusoidal)");
  p.walk_s = s.range("walk_s", Qty::time, {4, 15}, "walk bout duration", 0.1);
  p.walk_step_hz = s.range("walk_step_hz", Qty::freq, {1.6, 2.2}, "step frequency", 0.0);
  p.walk_acc_v = s.range("walk_acc_v_g", Qty::acc, g(0.15, 0.40), "vertical acceleration amplitude", 0.0);
  p.walk_acc_ap = s.range("walk_acc_ap_g", Qty::acc, g(0.10, 0.30), "forward acceleration amplitude", 0.0);
  p.walk_acc_ml = s.range("walk_acc_ml_g", Qty::acc, g(0.05, 0.15), "lateral acceleration amplitude (f/2)", 0.0);
  p.walk_roll = s.range("walk_roll_deg", Qty::angle, deg(2, 5), "trunk roll amplitude (f/2)", 0.0);
  p.walk_pitch = s.range("walk_pitch_deg", Qty::angle, deg(1, 4), "trunk pitch amplitude (f)", 0.0);
  p.walk_yaw = s.range("walk_yaw_deg", Qty::angle, deg(3, 8), "trunk yaw amplitude (f/2)", 0.0);
  p.walk_turn_prob = s.number("walk_turn_prob", Qty::none, 0.5, "probability of a turn in a walk", 0.0, 1.0);
  p.walk_turn = s.range("walk_turn_deg", Qty::angle, deg(60, 180), "turn angle (random sign)", 0.0);
  p.walk_turn_s = s.range("walk_turn_s", Qty::time, {1, 2}, "turn duration", 0.1);
  p.run_s = s.range("run_s", Qty::time, {4, 12}, "run bout duration", 0.1);
  p.run_step_hz = s.range("run_step_hz", Qty::freq, {2.5, 3.0}, "step frequency", 0.0);
  p.run_peak = s.range("run_peak_g", Qty::acc, g(1.5, 3.0), "peak vertical specific force", kG);
  p.run_acc_ap = s.range("run_acc_ap_g", Qty::acc, g(0.2, 0.5), "forward acceleration amplitude", 0.0);
  p.run_stance = s.number("run_stance", Qty::none, 0.4, "stance fraction d of each step", 0.05, 0.95);
  p.foot_walk_gyr = s.range("foot_walk_gyr_dps", Qty::rate, deg(250, 600), "foot placement: walk gyro peak", 0.0);
  p.foot_run_gyr = s.range("foot_run_gyr_dps", Qty::rate, deg(450, 650), "foot placement: run gyro peak", 0.0);
  p.foot_walk_acc = s.range("foot_walk_acc_g", Qty::acc, g(2, 4), "foot placement: walk acc peak", 0.0);
  p.foot_run_acc = s.range("foot_run_acc_g", Qty::acc, g(4, 7.5), "foot placement: run acc peak", 0.0);
  p.sit_move_s = s.range("sit_move_s", Qty::time, {1.5, 3}, "sit-down / stand-up duration", 0.1);
  p.sit_hold_s = s.range("sit_hold_s", Qty::time, {2, 8}, "sitting time (label 0)", 0.0);
  p.sit_lean = s.range("sit_lean_deg", Qty::angle, deg(20, 40), "forward lean while moving", 0.0);
  p.sit_drop_m = s.range("sit_drop_m", Qty::length, {0.3, 0.5}, "vertical displacement", 0.0);
  p.sit_recline = s.range("sit_recline_deg", Qty::angle, deg(-10, 10), "recline while sitting");
  p.jump_n = s.range("jump_n", Qty::none, {1, 5}, "number of jumps (integer draw)", 1, 50);
  p.jump_pause_s = s.range("jump_pause_s", Qty::time, {0.2, 0.6}, "pause between jumps", 0.0);
  p.jump_flight_s = s.range("jump_flight_s", Qty::time, {0.3, 0.5}, "flight time (f_b = 0)", 0.0);
  p.jump_push_s = s.range("jump_push_s", Qty::time, {0.25, 0.35}, "push-off duration", 0.01);
  p.jump_land_s = s.range("jump_land_s", Qty::time, {0.10, 0.20}, "landing duration", 0.01);
  p.jump_pitch = s.range("jump_pitch_deg", Qty::angle, deg(2, 6), "pitch wobble", 0.0);
  p.lie_move_s = s.range("lie_move_s", Qty::time, {2, 4}, "lie-down / get-up duration", 0.1);
  p.lie_hold_s = s.range("lie_hold_s", Qty::time, {2, 10}, "lying time (label 0)", 0.0);
  p.lie_pitch = s.range("lie_pitch_deg", Qty::angle, deg(80, 95), "pitch when lying");
  p.lie_roll = s.range("lie_roll_deg", Qty::angle, deg(-20, 20), "roll when lying");
  p.lie_drop_m = s.range("lie_drop_m", Qty::length, {-0.8, -0.5}, "vertical displacement");
  p.small_s = s.range("small_s", Qty::time, {3, 10}, "small-motion bout duration", 0.1);
  p.small_acc = s.range("small_acc_g", Qty::acc, g(0.02, 0.10), "linear acceleration amplitude", 0.0);
  p.small_hz = s.range("small_hz", Qty::freq, {2, 5}, "frequency", 0.0);
  p.small_sway = s.range("small_sway_deg", Qty::angle, deg(1, 4), "attitude sway amplitude", 0.0);
}

void read_rot(Section& s, Rot3dParams& p) {
  p.speed = s.choice("speed", "slow", {"slow", "fast"}, "speed class (sets the rot_hz and rate_rms_dps defaults)");
  const bool fast = p.speed == "fast";
  p.rot_hz = s.range("rot_hz", Qty::freq, fast ? Range{0.2, 1.5} : Range{0.05, 0.5}, "component frequencies", 0.0);
  p.rate_rms = s.number("rate_rms_dps", Qty::rate, (fast ? 300.0 : 95.0) * kD, "rms angular rate over the motion", 0.0);
  p.n_sines = s.integer("n_sines", 4, 1, 32, "sinusoids per angle");
  p.breaks = s.boolean("breaks", false, "static pauses within the motion");
  p.pause_s = s.range("pause_s", Qty::time, {5, 15}, "pause duration", 0.0);
  p.pause_every_s = s.range("pause_every_s", Qty::time, {10, 30}, "motion between pauses", 1.0);
  p.lead_rest_s = s.number("lead_rest_s", Qty::time, 5.0, "rest before the motion", 0.0);
  p.fade_s = s.number("fade_s", Qty::time, 1.0, "quintic envelope at each start and stop", 1e-3);
  p.trans_hz = s.range("trans_hz", Qty::freq, {0.5, 3}, "translation frequencies", 0.0);
  p.trans_acc_rms = s.number("trans_acc_rms_m_s2", Qty::acc, 0.0, "rms linear acceleration (0 = none)", 0.0);
}

/// replay: the trajectory file, relative to the config's folder; read only for the chosen scenario.
void read_replay(Section& s, const std::string& origin, double fs_hz, bool load, ReplayParams& p) {
  const toml::node* n = s.raw("trajectory_csv", "(required)", "trajectory CSV t,qw,qx,qy,qz,wx,wy,wz,ax,ay,az[,active] at fs_hz");
  if (!load) return;
  if (!n || !n->is_string()) s.fail(n, "trajectory_csv", "required: the path of the trajectory CSV (a string)");
  std::filesystem::path path(n->as_string()->get());
  if (path.is_relative()) path = std::filesystem::path(origin).parent_path() / path;
  p.trajectory_csv = path.string();
  p.fs_hz = fs_hz;
  p.data = read_replay_csv(p.trajectory_csv, fs_hz);
}

void read_calib(Section& s, const std::string& scen, CalibParams& p) {
  const bool six = scen == "calib_six_position", rs = scen == "calib_random_static", sph = scen == "calib_sphere",
             gyro = scen == "calib_gyro_rotations";
  if (!sph)
    p.hold_s = s.range("hold_s", Qty::time, six ? Range{5, 10} : rs ? Range{2, 5} : Range{2, 4}, "hold time of a static pose", 0.0);
  p.transition_min_s = s.number("transition_min_s", Qty::time, 1.5, "shortest transition", 0.01);
  p.transition_rate = s.number("transition_rate_dps", Qty::rate, 90.0 * kD, "transition peak-rate scale", 1e-3);
  p.placement_sd = s.number("placement_sd_deg", Qty::angle, 1.0 * kD, "placement error per pose |N(0, sd)|", 0.0);
  p.lead_rest_s = s.number("lead_rest_s", Qty::time, 10.0, "initial rest", 0.0);
  p.sets = s.integer("sets", 5, 1, 100, "independent sessions per trial (same device)");
  if (six) {
    p.ferraris_rotations = s.boolean("ferraris_rotations", true, "append 360 deg turns about x, y, z");
    p.ferraris_rate = s.range("ferraris_rate_dps", Qty::rate, deg(60, 120), "peak rate of the Ferraris turns", 1e-3);
  }
  if (rs) {
    p.n_poses = s.integer("n_poses", 24, 9, 10000, "number of static poses");
    p.gravity_uniform = s.choice("pose_dist", "uniform", {"uniform", "gravity_uniform"}, "pose distribution") == "gravity_uniform";
  }
  if (sph) {
    p.sphere_duration_s = s.number("duration_s", Qty::time, 120.0, "sweep duration", 1.0);
    p.n_sweeps = s.number("n_sweeps", Qty::none, 3.618, "pole-to-pole sweeps", 0.0);
    p.sphere_turns = s.number("n_turns", Qty::none, 20.0, "turns about body z", 0.0);
    p.ramp_s = s.number("ramp_s", Qty::time, 2.0, "quintic speed ramps of the time warp", 0.01);
    if (const toml::node* h = s.raw("holes", "[]", "uncovered caps [{centre_deg = [theta, phi], half_angle_deg = h}]")) {
      const toml::array* a = h->as_array();
      if (!a) s.fail(h, "holes", "expected an array of tables");
      for (const auto& e : *a) {
        const toml::table* t = e.as_table();
        if (!t) s.fail(&e, "holes", "expected {centre_deg = [theta, phi], half_angle_deg = h}");
        const toml::array* c = t->get("centre_deg") ? t->get("centre_deg")->as_array() : nullptr;
        const toml::node* ha = t->get("half_angle_deg");
        if (!c || c->size() != 2 || !ha || !ha->is_number() || !c->get(0)->is_number() || !c->get(1)->is_number() || t->size() != 2)
          s.fail(&e, "holes", "expected exactly {centre_deg = [theta, phi], half_angle_deg = h}");
        p.holes.push_back(Hole{c->get(0)->value<double>().value() * kD, c->get(1)->value<double>().value() * kD,
                               ha->value<double>().value() * kD});
      }
    }
    p.random_holes = s.integer("random_holes", 0, 0, 100, "random uncovered caps (stream HOLES)");
    p.hole_half_angle = s.range("hole_half_angle_deg", Qty::angle, deg(15, 45), "half-angle of a random cap", 0.0, kPi);
    p.hole_ref_mag = s.choice("hole_ref", "mag", {"mag", "acc"}, "body-frame direction the holes apply to") == "mag";
    p.hole_remove = s.choice("hole_mode", "remove", {"remove", "flag"}, "remove the samples or label them \"hole\"") == "remove";
  }
  if (gyro) {
    p.mode = s.choice("mode", "known_angle", {"known_angle", "tilt", "yaw", "all"}, "rotation procedure");
    p.n_turns = s.integer("n_turns", 4, 1, 1000, "known_angle: turns per axis (alternating sign)");
    p.turn_deg = s.number("turn_deg", Qty::none, 180.0, "known_angle: turn angle (deg)", 0.0, 3600.0);
    p.n_poses = s.integer("n_poses", 24, 2, 10000, "tilt / yaw: static poses");
    p.tilt = s.range("tilt_deg", Qty::angle, deg(30, 150), "tilt: rotation angle about a horizontal axis", 0.0);
    p.yaw = s.range("yaw_deg", Qty::angle, deg(45, 180), "yaw: heading change", 0.0);
    p.turn_rate = s.range("turn_rate_dps", Qty::rate, deg(60, 300), "peak turn rate", 1e-3);
    p.turn_angle_err = s.number("turn_angle_err_deg", Qty::angle, 0.0, "protractor error sd of told_rad", 0.0);
    p.rest_pose = s.boolean("rest_pose", false, "label the initial rest as the first static pose (pose_rest)");
  }
}

}  // namespace

namespace {

/// [source]: the scenario (aliases resolved), rate, length, preset, output units, model scope.
void read_source(cfg::Context& ctx, const toml::table* source, Params& P) {
  const bool doc = ctx.docs != nullptr;
  Section s(ctx, "source", source);
  (void)s.choice("kind", "synth", {"synth"}, "source kind");
  std::string scen = "daily_activity";
  if (source)
    if (const toml::node* n = source->get("scenario"))
      if (n->is_string()) scen = canonical_scenario(n->as_string()->get());
  if (source && source->get("scenario")) {
    const toml::node* n = source->get("scenario");
    if (!n->is_string()) s.fail(n, "scenario", "expected a string");
    bool ok = false;
    for (const char* const* p = kScenarioNames; *p; ++p) ok = ok || scen == *p;
    if (!ok) s.fail(n, "scenario", "unknown scenario \"" + n->as_string()->get() + "\"");
  } else if (!doc) {
    s.fail(nullptr, "scenario", "missing (one of daily_activity, limb_pitch, random_rotation_3d, calib_*, replay)");
  }
  P.scenario = scen;
  if (doc)
    ctx.docs->push_back(
        KeyDoc{"source.scenario", "(required)", "scenario name (aliases six_position, random_static, sphere, gyro_rotations)"});
  (void)s.raw("scenario", "", "");  // marks the key as read; the resolved table gets the canonical name
  if (doc) ctx.docs->pop_back();
  if (!ctx.resolved.get("source")) ctx.resolved.insert_or_assign("source", toml::table{});
  ctx.resolved["source"].as_table()->insert_or_assign("scenario", scen);
  P.fs_hz = s.number("fs_hz", Qty::freq, 40.0, "sampling rate", 1e-3, 1e6);
  P.duration_s = s.number("duration_s", Qty::time, 60.0, "signal length (calibration scenarios ignore it)", 1e-3, 1e7);
  P.preset = s.choice("preset", "thesis_white", preset_names(),
                      "preset (synth/presets/NAME.toml): fills [synth.sensor.*], [synth.temperature] and scenario keys");
  P.counts = s.choice("output_units", "si", {"si", "counts"}, "output units (counts: filters and detectors reject them)") == "counts";
  P.model_scope =
      s.choice("model_scope", "trial", {"trial", "cell", "fixed"}, "a new device per trial, one per source cell, or the nominal device");
  s.finish();
}

/// [synth] holds only the known tables; [synth.sensor] only the three triads.
void check_synth_tables(const toml::table* synth, const std::string& origin) {
  if (!synth) return;
  for (const auto& [k, v] : *synth) {
    const std::string key(k.str());
    bool ok = key == "earth" || key == "sensor" || key == "temperature" || key == "timing";
    for (const char* const* p = kScenarioNames; *p; ++p) ok = ok || key == *p;
    if (!ok) {
      std::string where = origin;
      if (v.source().begin.line > 0) {
        where.push_back(':');
        where.append(std::to_string(v.source().begin.line));
      }
      throw ConfigError(where + ": synth." + key + ": unknown table (see `imubench list synth`)");
    }
    if (!v.is_table()) throw ConfigError(origin + ": synth." + key + ": expected a table");
  }
  if (const toml::node* sensor = synth->get("sensor"))
    for (const auto& [k, v] : *sensor->as_table())
      if (k.str() != "acc" && k.str() != "gyr" && k.str() != "mag")
        throw ConfigError(origin + ":" + std::to_string(v.source().begin.line) + ": synth.sensor." + std::string(k.str()) +
                          ": unknown triad (acc, gyr, mag)");
}

/// A preset holds sensor, temperature and scenario tables only.
void check_preset_tables(const toml::table& preset, const std::string& name) {
  for (const auto& [k, v] : preset) {
    bool ok = k == "sensor" || k == "temperature";
    for (const char* const* p = kScenarioNames; *p; ++p) ok = ok || k == *p;
    if (!ok)
      throw ConfigError("synth/presets/" + name + ".toml:" + std::to_string(v.source().begin.line) + ": " + std::string(k.str()) +
                        ": unknown table (sensor, temperature, a scenario, for_scenario)");
  }
}

void read_earth(cfg::Context& ctx, const toml::table* synth, Earth& e) {
  Section s(ctx, "synth.earth", sub(synth, "earth"));
  e.gravity_m_s2 = s.number("gravity_m_s2", Qty::acc, kStandardGravity, "gravity magnitude", 0.0, 100.0);
  e.mag_field_ut = s.number("mag_field_ut", Qty::field, kDefaultFieldUt, "field magnitude (0.432 Gauss, Granada)", 0.0);
  e.mag_dip_rad = s.number("mag_dip_deg", Qty::angle, 53.0 * kD, "inclination (approximate IGRF, Granada)", -kPi / 2, kPi / 2);
  e.mag_declination_rad = s.number("mag_declination_deg", Qty::angle, 0.0, "declination", -kPi, kPi);
  s.finish();
}

void read_temperature(cfg::Context& ctx, const toml::table* synth, const toml::table& preset, TempParams& t) {
  Section s(ctx, "synth.temperature", sub(synth, "temperature"), sub(&preset, "temperature"));
  t.ambient_c = s.range("temp_ambient_c", Qty::temp, fixed(25.0), "ambient temperature");
  t.self_heat_c = s.range("temp_self_heat_c", Qty::temp, fixed(0.0), "self-heating rise");
  t.self_heat_tau_s = s.range("temp_self_heat_tau_s", Qty::time, fixed(480.0), "self-heating time constant", 1e-3);
  t.since_power_on_s = s.range("temp_since_power_on_s", Qty::time, {0, 600}, "time since power-on at t = 0", 0.0);
  t.rw_c_rts = s.number("temp_rw_c_rts", Qty::temp, 0.002, "temperature random walk", 0.0, cfg::kInf, "_rts");
  t.ramp_c = s.number("temp_ramp_c", Qty::temp, 0.0, "linear rise over the session");
  t.ref_c = s.number("temp_ref_c", Qty::temp, 25.0, "reference temperature of the offsets");
  t.lsb_c = s.number("temp_lsb_c", Qty::temp, 0.0, "quantization of the temperature channel (0 = none)", 0.0);
  t.noise_c = s.number("temp_noise_c", Qty::temp, 0.05, "white noise of the temperature channel", 0.0);
  s.finish();
}

void read_timing(cfg::Context& ctx, const toml::table* synth, TimingParams& t) {
  Section s(ctx, "synth.timing", sub(synth, "timing"));
  t.jitter_s = s.number("jitter_s", Qty::time, 0.0, "timing jitter sd (truncated at +-0.45/fs)", 0.0);
  t.jitter_timestamp =
      s.choice("jitter_mode", "sampling", {"sampling", "timestamp"}, "jittered sampling or jittered timestamps") == "timestamp";
  t.drop_prob = s.number("drop_prob", Qty::none, 0.0, "probability that a drop burst starts at a sample", 0.0, 0.5);
  t.drop_burst_mean = s.number("drop_burst_mean", Qty::none, 1.0, "mean (geometric) burst length, samples", 1.0, 1e6);
  s.finish();
}

/// Scenario tables: every present one is validated, the chosen one is used (its preset keys below
/// the user's).
void read_scenario_tables(cfg::Context& ctx, const toml::table* synth, const toml::table& preset, Params& P) {
  const bool doc = ctx.docs != nullptr;
  for (const char* const* n = kScenarioNames; *n; ++n) {
    const std::string name = *n;
    const toml::table* t = sub(synth, name.c_str());
    if (!doc && !t && name != P.scenario) continue;
    Params scratch;
    Params& target = name == P.scenario ? P : scratch;
    Section s(ctx, "synth." + name, t, name == P.scenario ? sub(&preset, name.c_str()) : nullptr);
    if (name == "limb_pitch") read_limb(s, target.limb);
    else if (name == "daily_activity") read_daily(s, target.daily);
    else if (name == "random_rotation_3d") read_rot(s, target.rot);
    else if (name == "replay")
      read_replay(s, ctx.origin, P.fs_hz, name == P.scenario && !doc, target.replay);
    else read_calib(s, name, target.calib);
    s.finish();
  }
}

}  // namespace

Params read_params(const toml::table* source, const toml::table* synth, const std::string& origin, cfg::Context& ctx) {
  ctx.origin = origin;
  Params P;
  read_source(ctx, source, P);
  check_synth_tables(synth, origin);
  read_earth(ctx, synth, P.earth);
  const toml::table preset = preset_table(P.preset, P.scenario);
  check_preset_tables(preset, P.preset);
  read_triad(ctx, synth, preset, SensorKind::acc, P.acc);
  read_triad(ctx, synth, preset, SensorKind::gyr, P.gyr);
  read_triad(ctx, synth, preset, SensorKind::mag, P.mag);
  read_temperature(ctx, synth, preset, P.temp);
  read_timing(ctx, synth, P.timing);
  read_scenario_tables(ctx, synth, preset, P);
  if (P.counts) {
    for (const TriadParams* t : {&P.acc, &P.gyr, &P.mag})
      if (!(t->gain.array() != 0.0).all())
        throw ConfigError(origin + ": synth.sensor." + sensor_kind_name(t->kind) + ": output_units = \"counts\" needs " +
                          sensor_kind_name(t->kind) + "_gain_counts_per_<unit> (or a counts preset)");
  }
  return P;
}

}  // namespace imubench::synth
