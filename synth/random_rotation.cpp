// random_rotation_3d (docs/synth.md#random_rotation_3d): q_eb = q0 ⊗ Π_j exp(½ θ_j n_j) for a
// random orthonormal triad n_j, θ_j sums of sinusoids rescaled to a target rms rate (BROAD's slow /
// fast), optional pauses and translation. RECONSTRUCTION (our design, rates from BROAD:
// docs/synth.md#realism-targets).
#include <algorithm>

#include "synth/motion.hpp"

namespace imubench::synth {

namespace {

class RandomRotation final : public Motion {
 public:
  RandomRotation(const Params& P, const Seeds& seeds) : p_(P.rot) {
    SeqRng script(seeds.script), shape(seeds.shape);
    q0_ = random_rotation(shape);
    const Mat3 R = random_rotation(shape).toRotationMatrix();
    for (int j = 0; j < 3; ++j) axes_[j] = R.col(j);
    double rms2 = 0.0;
    for (auto& s : th_) {
      for (long i = 0; i < p_.n_sines; ++i) {
        s.A.push_back(shape.uniform(0.2, 1.0));
        s.f.push_back(draw(shape, p_.rot_hz));
        s.phi.push_back(2.0 * kPi * shape.uniform());
        const double w = 2.0 * kPi * s.f.back();
        rms2 += 0.5 * s.A.back() * s.A.back() * w * w;
      }
    }
    const double k = rms2 > 0.0 ? p_.rate_rms / std::sqrt(rms2) : 0.0;
    for (auto& s : th_)
      for (auto& a : s.A) a *= k;
    double trms2 = 0.0;
    for (auto& s : tr_) {
      for (int i = 0; i < 3; ++i) {
        s.A.push_back(shape.uniform(0.2, 1.0));
        s.f.push_back(draw(shape, p_.trans_hz));
        s.phi.push_back(2.0 * kPi * shape.uniform());
        trms2 += 0.5 * s.A.back() * s.A.back();
      }
    }
    const double kt = trms2 > 0.0 ? p_.trans_acc_rms / std::sqrt(trms2) : 0.0;
    for (auto& s : tr_)
      for (auto& a : s.A) a *= kt;
    // Movement intervals: after the lead rest, until the end, interrupted by pauses when `breaks`.
    double t = p_.lead_rest_s;
    segments.push_back({0.0, t, Activity::rest});
    while (t < P.duration_s) {
      const double len = p_.breaks ? draw(script, p_.pause_every_s) : P.duration_s + 2.0 * p_.fade_s - t;
      moves_.push_back({t, t + len});
      segments.push_back({t, std::min(t + len, P.duration_s), Activity::rotate});
      t += len;
      if (p_.breaks) {
        const double pause = draw(script, p_.pause_s);
        if (t < P.duration_s) segments.push_back({t, std::min(t + pause, P.duration_s), Activity::rest});
        t += pause;
      }
    }
  }

  void eval(double t, MotionSample& o) const override {
    D2 e;
    auto it = std::upper_bound(moves_.begin(), moves_.end(), t,
                               [](double x, const std::pair<double, double>& m) { return x < m.first; });
    if (it != moves_.begin()) {
      const auto& m = *(it - 1);
      e = envelope(t, m.first, m.second, std::min(p_.fade_s, 0.5 * (m.second - m.first)));
    }
    double th[3] = {0, 0, 0}, rt[3] = {0, 0, 0};
    if (e.v > 0.0 || e.d != 0.0)
      for (int j = 0; j < 3; ++j) {
        const D2 x = mul(e, th_[j].at(t));
        th[j] = x.v;
        rt[j] = x.d;
      }
    compose(q0_, axes_, th, rt, 3, o.q, o.w);
    o.a_e.setZero();
    if (p_.trans_acc_rms > 0.0 && e.v > 0.0)
      for (int i = 0; i < 3; ++i) o.a_e[i] = e.v * tr_[i].at(t).v;
    o.active = e.v > 0.0 ? 1 : 0;
    o.intensity = o.active;
    o.activity = o.active ? Activity::rotate : Activity::rest;
  }

 private:
  Rot3dParams p_;
  Quat q0_;
  Vec3 axes_[3];
  Sines th_[3], tr_[3];
  std::vector<std::pair<double, double>> moves_;
};

}  // namespace

std::shared_ptr<Motion> make_random_rotation(const Params& P, const Seeds& s) { return std::make_shared<RandomRotation>(P, s); }

}  // namespace imubench::synth
