// quest — QUEST single-frame attitude (Shuster & Oh, "Three-axis attitude determination from
// vector observations", J. Guidance Control 4(1) 1981),
// docs/studies/orientation.md#triad-and-quest. Observations â, m̂ (weights a1, a2), references e_z
// and m_e = [0, cos I, −sin I] (ENU), dip I estimated as the mean of angle(â, m̂) − 90° over the
// first second, or given. Davenport K; the largest eigenpair is taken with the symmetric
// eigen-solver (rather than Newton's iteration on the characteristic polynomial: exact, and the
// cost is irrelevant at these sizes). 6d / no mag: TRIAD zero-heading attitude. Sign-aligned
// outputs. `form = "inmed2014"`: the closed form of the INMED 2014 author's quest() (wagLibrary.m),
// for reproducing his rig results only: the Gibbs vector Y of his expression — with his elementwise
// products and his fixed references, gravity [−1, 0, 0] and Granada's field [0.27195, −0.00634,
// −0.33741] G in the rig's body axes — from the unnormalised accelerometer (in g of 9.797024 m/s²)
// and magnetometer (in Gauss), q = [Y, 1]/√(1 + |Y|²) read in his component order, and his pitch
// −asin(2 (q0 q2 − q3 q1)) as the Wagyromag rig angle, negative values included (a magnetometer
// glitch gives −68° on recording 03); angle() is that angle, q_eb() the zero-heading attitude with
// it (limb_quat, rig convention; folded to |angle| there). 9d only.
#pragma once

#include <limits>

#include "algorithms/fusion/filter3d_common.hpp"

namespace imubench {

/// QUEST attitude q_eb (ENU) from unit body vectors and references; weights a1 (acc), a2 (mag).
Quat quest_attitude(const Vec3& acc_b, const Vec3& mag_b, const Vec3& g_e, const Vec3& m_e, double a1, double a2);
/// The INMED 2014 author's QUEST pitch (deg; the Wagyromag rig angle) from acc (m/s²) and mag (µT).
double inmed2014_quest_pitch_deg(const Vec3& acc_b, const Vec3& mag_b, double a1, double a2);

/// quest's `form`: "davenport" (Shuster & Oh's QUEST) or "inmed2014" (the author's closed form).
enum class QuestForm { davenport, inmed2014 };
inline const ChoiceNames<QuestForm>& quest_form_names() {
  static const ChoiceNames<QuestForm> n{{"davenport", QuestForm::davenport}, {"inmed2014", QuestForm::inmed2014}};
  return n;
}

class Quest : public Filter3D {
 public:
  struct Params : Filter3DCommonParams {
    /// "davenport" (default: Shuster & Oh's QUEST) or "inmed2014" (the author's closed form; see above).
    QuestForm form = QuestForm::davenport;
    /// Accelerometer weight a1, default 0.3 (INMED 2014 start).
    double a1 = 0.3;
    /// Magnetometer weight a2, default 0.9 (INMED 2014 start).
    double a2 = 0.9;
    /// Magnetic dip I (deg); NaN (default) = estimated over the first dip_window_s.
    double dip_deg = std::numeric_limits<double>::quiet_NaN();
    /// Dip estimation window (s), default 1.
    double dip_window_s = 1.0;
  };
  static const ParamTable<Params>& param_table();
  explicit Quest(const Params& p);
  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override { return q_; }
  double angle() const override { return deg2rad(limb_angle_deg(conv_)); }
  /// The 1-D angle (deg) in convention c: of q_eb(), or form inmed2014's own angle.
  double limb_angle_deg(LimbConvention c) const;

 private:
  Params p_;
  bool inmed_;
  double inmed_rig_deg_ = 0.0;  // form inmed2014: the author's pitch of the last sample (rig angle)
  Quat q_ = Quat::Identity();
  double t_ = 0.0, dip_sum_ = 0.0;
  int dip_n_ = 0;
};

}  // namespace imubench
