// replay (docs/synth.md, "Trajectory-driven twin"): a measured trajectory instead of an analytic one,
// read from a CSV `t,qw,qx,qy,qz,wx,wy,wz,ax,ay,az[,active]` (s, q_eb ENU, omega_b rad/s, acc_lin_e
// m/s^2) sampled at the series rate, so the environment and device stages turn a recording's
// optical reference into the IMU it carried (IMUSim's validation, Young et al. 2011).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "synth/motion.hpp"

namespace imubench::synth {

namespace {

class Replay final : public Motion {
 public:
  explicit Replay(const ReplayParams& p) : d_(p.data) {
    natural_duration = double(d_->t.size()) / p.fs_hz;
    std::size_t k0 = 0;
    for (std::size_t k = 1; k <= d_->t.size(); ++k)
      if (k == d_->t.size() || d_->active[k] != d_->active[k0]) {
        segments.push_back({d_->t[k0], k < d_->t.size() ? d_->t[k] : natural_duration, d_->active[k0] ? Activity::rotate : Activity::rest});
        k0 = k;
      }
  }

  void eval(double t, MotionSample& o) const override {
    const auto& T = d_->t;
    const std::size_t k =
        std::size_t(std::clamp<std::ptrdiff_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin() - 1, 0, std::ptrdiff_t(T.size()) - 1));
    const std::size_t k1 = std::min(k + 1, T.size() - 1);
    const double u = k1 > k ? std::clamp((t - T[k]) / (T[k1] - T[k]), 0.0, 1.0) : 0.0;
    Quat q1 = d_->q[k1];
    if (d_->q[k].dot(q1) < 0.0) q1.coeffs() *= -1.0;
    o.q = Quat(d_->q[k].coeffs() * (1.0 - u) + q1.coeffs() * u).normalized();
    o.w = d_->w[k] * (1.0 - u) + d_->w[k1] * u;
    o.a_e = d_->a[k] * (1.0 - u) + d_->a[k1] * u;
    o.active = d_->active[u < 0.5 ? k : k1];
    o.intensity = o.active;
    o.activity = o.active ? Activity::rotate : Activity::rest;
  }

 private:
  std::shared_ptr<const ReplayData> d_;
};

}  // namespace

std::shared_ptr<const ReplayData> read_replay_csv(const std::string& path, double fs_hz) {
  std::ifstream f(path);
  if (!f) throw ConfigError(path + ": cannot open the replay trajectory");
  auto data = std::make_shared<ReplayData>();
  std::string line;
  std::getline(f, line);
  const bool has_active = line.find("active") != std::string::npos;
  const std::size_t want = has_active ? 12 : 11;
  for (std::size_t n = 2; std::getline(f, line); ++n) {
    if (line.empty() || line == "\r") continue;
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) {
      try {
        v.push_back(std::stod(cell));
      } catch (const std::exception&) {
        throw ConfigError(path + ":" + std::to_string(n) + ": not a number: \"" + cell + "\"");
      }
    }
    if (v.size() != want) throw ConfigError(path + ":" + std::to_string(n) + ": expected " + std::to_string(want) + " fields");
    data->t.push_back(v[0]);
    data->q.push_back(Quat(v[1], v[2], v[3], v[4]).normalized());
    data->w.emplace_back(v[5], v[6], v[7]);
    data->a.emplace_back(v[8], v[9], v[10]);
    data->active.push_back(has_active ? std::uint8_t(v[11] != 0.0) : std::uint8_t(1));
  }
  if (data->t.size() < 2) throw ConfigError(path + ": a replay trajectory needs at least two samples");
  const double dt = (data->t.back() - data->t.front()) / double(data->t.size() - 1);
  if (std::fabs(dt * fs_hz - 1.0) > 1e-3 || std::fabs(data->t.front()) > 0.5 / fs_hz)
    throw ConfigError(path + ": sampled at " + std::to_string(1.0 / dt) + " Hz from t = " + std::to_string(data->t.front()) +
                      " s; source.fs_hz is " + std::to_string(fs_hz) + " (the trajectory must start at 0 on that grid)");
  return data;
}

std::shared_ptr<Motion> make_replay(const Params& P, const Seeds&) { return std::make_shared<Replay>(P.replay); }

}  // namespace imubench::synth
