// The synthesizer's stages (docs/synth.md, "Pipeline"): one series is built chunk by chunk, and in
// each chunk the stages run in order over the columns of columns.hpp:
//   clock        sampling instants (grid + jitter)                         -> t_s
//   motion       the trajectory at those instants                          -> q_eb, omega_b, acc_lin_e, labels
//   environment  gravity, the earth field and its disturbances, temperature -> f_b, m_b, temp_true_c
//   device       the error model of each triad, the temperature channel     -> acc, gyr, mag, bias_*, temp_c
//   timing       drops and sphere holes, then compaction and event indices  -> keep, segments, poses, turns
// Each stage draws from its own counter-based streams (rng.hpp) and carries its sequential state
// (bias walks, temperature walk, drop bursts) from chunk to chunk, so the bytes do not depend on
// the chunk size.
#pragma once

#include <cstdint>
#include <vector>

#include "synth/device.hpp"
#include "synth/motion.hpp"
#include "synth/params.hpp"

namespace imubench::synth {

/// One series under construction: what every stage reads and writes.
struct Frame {
  const Params& P;
  const Motion& motion;
  std::uint64_t stream_seed;
  double duration, fs, dt;
  std::size_t n;  ///< samples before drops
  bool labelled;
  ImuSeries& S;
  Truth& T;
  /// Instants the motion is evaluated at when timestamps are jittered (else t_s itself).
  std::vector<double> grid_t;
  const std::vector<double>& eval_t() const { return grid_t.empty() ? S.t_s : grid_t; }
};

/// Sets the frame's size and the series' metadata; sizes every column (columns.hpp).
Frame make_frame(const Params& P, const Motion& motion, std::uint64_t stream_seed, ImuSeries& S);

/// Timing, first half: the sampling instants of samples [k0, k1) (stream JITTER).
void run_clock(Frame& f, std::size_t k0, std::size_t k1);

/// The trajectory at the sampling instants.
void run_motion(Frame& f, std::size_t k0, std::size_t k1);

/// Gravity, the field with its disturbance events (stream DISTURB), the true temperature (TEMP).
class EnvironmentStage {
 public:
  explicit EnvironmentStage(const Frame& f);
  void run(Frame& f, std::size_t k0, std::size_t k1);

 private:
  struct Disturbance {
    double t0, t1, onset;
    Vec3 d;
    bool body;
    double weight(double t) const;
  };
  std::vector<Disturbance> events_;
  double ambient_, heat_, heat_tau_, power_on_;
  double temp_rw_ = 0.0;
};

/// The three triads' error models (streams MODEL_*, NOISE_*, BIAS_*) and the temperature channel.
class DeviceStage {
 public:
  DeviceStage(const Frame& f, std::uint64_t model_seed, bool nominal);
  void run(Frame& f, std::size_t k0, std::size_t k1);
  /// The static models, the iron and the earth into the truth.
  void write_models(Truth& T) const;

 private:
  void set_snr_noise(const Frame& f);
  void sample(Frame& f, std::size_t k, double sqdt);

  TriadDevice dev_[3];
  CounterRng noise_[9], bias_rng_[3], temp_rng_;
  double phi_gm_[3];
  Vec3 rw_[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  Vec3 gm_[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
};

/// Timing, second half: drops in bursts (stream DROP) and sphere holes (HOLES) mark samples; finish()
/// removes them from every column and maps the motion's events to sample indices (TURN_ERR).
class TimingStage {
 public:
  TimingStage(const Frame& f, std::uint64_t holes_seed);
  void run(Frame& f, std::size_t k0, std::size_t k1);
  void finish(Frame& f);

 private:
  void compact(Frame& f);
  void index_events(Frame& f) const;

  std::vector<std::pair<Vec3, double>> caps_;  ///< hole centre, cos(half-angle)
  std::vector<std::uint8_t> keep_;             ///< sized only when samples may leave
  std::uint64_t drop_left_ = 0;
  double drop_q_ = 1.0;
  CounterRng drop_rng_;
};

}  // namespace imubench::synth
