#include "algorithms/fusion/quest_angle.hpp"

namespace imubench {

Quest::Params QuestAngle::quest_params(const QuestAngleParams& p) {
  Quest::Params q;
  q.mode = p.mode, q.form = p.quest_form, q.a1 = p.a1, q.a2 = p.a2, q.dip_deg = p.dip_deg;
  return q;
}

QuestAngle::QuestAngle(const QuestAngleParams& p, LimbConvention c) : qp_(quest_params(p)), quest_(qp_), conv_(c) {}

double QuestAngle::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  quest_.update(gyr_b, acc_b, mag_b, dt);
  return quest_.limb_angle_deg(conv_);
}

LimbVariances QuestAngle::record_variances(const ImuSeries& s) const {
  Quest q(qp_);
  q.reset(s.fs_hz, nullptr);
  const bool mag = q.uses_mag() && s.has_mag;
  RunningVariance z, w;
  for (std::size_t k = 0; k < s.size(); ++k) {
    q.update(s.gyr_b[k], s.acc_b[k], mag ? &s.mag_b[k] : nullptr, s.dt(k));
    z.add(q.limb_angle_deg(conv_));
    w.add(limb_rate_dps(s.gyr_b[k], conv_));
  }
  return {z.variance(), w.variance(), z.n};
}

LimbInputs QuestAngle::inputs(const ImuSeries& s) const {
  Quest q(qp_);
  q.reset(s.fs_hz, nullptr);
  const bool mag = q.uses_mag() && s.has_mag;
  LimbInputs in = limb_inputs_with(s, conv_, [&](std::size_t k) {
    q.update(s.gyr_b[k], s.acc_b[k], mag ? &s.mag_b[k] : nullptr, s.dt(k));
    return q.limb_angle_deg(conv_);
  });
  in.measurement = key();
  return in;
}

std::string QuestAngle::key() const {
  return "quest mode=" + choice_text(sensor_mode_names(), qp_.mode) + " form=" + choice_text(quest_form_names(), qp_.form) +
         " a1=" + param_value_str(qp_.a1) + " a2=" + param_value_str(qp_.a2) + " dip_deg=" + param_value_str(qp_.dip_deg) +
         " dip_window_s=" + param_value_str(qp_.dip_window_s);
}

}  // namespace imubench
