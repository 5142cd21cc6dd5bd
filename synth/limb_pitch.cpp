// limb_pitch (docs/synth.md): a segment on a one-axis joint, sensor at radius r on body -z.
// θ(t) = θ0 + e_in(t) Σ A_i sin(2π f_i t + φ_i); mixed cross-fades a low and a high sum; a class's
// amplitudes may be rescaled to an rms rate or angular acceleration (the calibrated presets).
// RECONSTRUCTION: the thesis gives classes and counts, not waveforms; ranges follow the rig.
#include <algorithm>

#include "synth/motion.hpp"

namespace imubench::synth {

namespace {

Sines draw_sines(SeqRng& r, long k, const Range& hz, const Range& amp) {
  Sines s;
  const double A = draw(r, amp);
  std::vector<double> u(static_cast<std::size_t>(k));
  double sum = 0.0;
  for (auto& x : u) sum += (x = r.uniform());
  for (long i = 0; i < k; ++i) {
    s.A.push_back(A * u[std::size_t(i)] / sum);
    s.f.push_back(draw(r, hz));
    s.phi.push_back(2.0 * kPi * r.uniform());
  }
  return s;
}

/// Rescales the amplitudes so that the rms of the `order`-th derivative, sqrt(sum A^2 w^(2 order) / 2),
/// is `rms` (distinct frequencies: the cross terms average out).
void set_rms(Sines& s, double rms, int order) {
  double sum = 0.0;
  for (std::size_t i = 0; i < s.A.size(); ++i) sum += 0.5 * s.A[i] * s.A[i] * std::pow(2.0 * kPi * s.f[i], 2 * order);
  const double k = sum > 0.0 ? rms / std::sqrt(sum) : 0.0;
  for (double& a : s.A) a *= k;
}

/// A class's optional rms normalisation (one draw from `shape` when set).
void normalise(Sines& s, SeqRng& shape, const std::optional<Range>& acc_rms, const std::optional<Range>& rate_rms) {
  if (acc_rms) set_rms(s, draw(shape, *acc_rms), 2);
  if (rate_rms) set_rms(s, draw(shape, *rate_rms), 1);
}

class LimbPitch final : public Motion {
 public:
  LimbPitch(const Params& P, const Seeds& seeds) : p_(P.limb), mixed_(P.limb.intensity == "mixed") {
    SeqRng script(seeds.script), shape(seeds.shape);
    theta0_ = draw(script, p_.theta0);
    psi0_ = draw(script, p_.heading);
    const auto n_sines = [&](SeqRng& r) {
      return std::clamp(long(std::floor(r.uniform(p_.n_sines.lo, p_.n_sines.hi + 1.0))), long(p_.n_sines.lo),
                        long(p_.n_sines.hi));
    };
    const bool high = P.limb.intensity == "high";
    const long k1 = n_sines(shape);
    lo_ = draw_sines(shape, k1, high ? p_.high_hz : p_.low_hz, high ? p_.high_amp : p_.low_amp);
    normalise(lo_, shape, high ? p_.high_acc_rms : p_.low_acc_rms, high ? p_.high_rate_rms : p_.low_rate_rms);
    if (mixed_) {
      const long k2 = n_sines(shape);
      hi_ = draw_sines(shape, k2, p_.high_hz, p_.high_amp);
      normalise(hi_, shape, p_.high_acc_rms, p_.high_rate_rms);
      // Segment j is low for even j, high for odd j (mix()).
      double t = p_.lead_rest_s;
      while (t < P.duration_s + 1.0) {
        const bool high_seg = bounds_.size() % 2 == 1;
        t += draw(script, high_seg && p_.mixed_high_seg_s ? *p_.mixed_high_seg_s : p_.mixed_seg_s);
        bounds_.push_back(t);
      }
    }
    class_high_ = high;
    has_angle = true;
    segments.push_back({0.0, p_.lead_rest_s, Activity::rest});
    segments.push_back({p_.lead_rest_s, P.duration_s, Activity::rotate});
  }

  /// Cross-fade c(t): 0 on low segments, 1 on high ones (the first is low).
  D2 mix(double t) const {
    auto it = std::upper_bound(bounds_.begin(), bounds_.end(), t);
    const std::size_t i = std::size_t(it - bounds_.begin());  // boundaries passed
    const double level = (i % 2 == 1) ? 1.0 : 0.0;
    if (i == 0) return {0.0, 0.0, 0.0};
    const double prev = 1.0 - level;
    const D2 r = ramp(t, bounds_[i - 1], p_.mixed_fade_s);
    return {prev + (level - prev) * r.v, (level - prev) * r.d, (level - prev) * r.dd};
  }

  D2 theta(double t, double* c_out) const {
    const D2 e = ramp(t, p_.lead_rest_s, p_.fade_in_s);
    D2 s = lo_.at(t);
    double c = class_high_ ? 1.0 : 0.0;
    if (mixed_) {
      const D2 cm = mix(t), h = hi_.at(t);
      // θ = (1-c)θ_L + cθ_H with exact derivatives (ċ(θ_H - θ_L) terms).
      const D2 dlt{h.v - s.v, h.d - s.d, h.dd - s.dd};
      s = {s.v + cm.v * dlt.v, s.d + cm.d * dlt.v + cm.v * dlt.d, s.dd + cm.dd * dlt.v + 2.0 * cm.d * dlt.d + cm.v * dlt.dd};
      c = cm.v;
    }
    if (c_out) *c_out = c;
    D2 th = mul(e, s);
    th.v += theta0_;
    return th;
  }

  void eval(double t, MotionSample& o) const override {
    double c = 0.0;
    const D2 th = theta(t, &c);
    const double hz = 0.5 * psi0_, hy = 0.5 * th.v;
    o.q = Quat(std::cos(hz), 0, 0, std::sin(hz)) * Quat(std::cos(hy), 0, std::sin(hy), 0);
    o.w = Vec3(0.0, th.d, 0.0);
    const double r = p_.radius_m;
    o.a_e = o.q * Vec3(-r * th.dd, 0.0, r * th.d * th.d);
    o.angle = th.v;
    o.rate = th.d;
    o.active = t > p_.lead_rest_s ? 1 : 0;
    o.intensity = o.active && c >= 0.5 ? 1 : 0;
    o.activity = o.active ? Activity::rotate : Activity::rest;
  }

 private:
  LimbParams p_;
  bool mixed_, class_high_ = false;
  double theta0_ = 0, psi0_ = 0;
  Sines lo_, hi_;
  std::vector<double> bounds_;
};

}  // namespace

std::shared_ptr<Motion> make_limb_pitch(const Params& P, const Seeds& s) { return std::make_shared<LimbPitch>(P, s); }

}  // namespace imubench::synth
