// The QUEST measurement of kf_quest and kf_quest_dynamic
// (docs/studies/orientation.md#gated-fusion-inmed-2014): z = the limb angle (projection of the
// gravity axis) of the QUEST attitude, and its record variance for the scaled noise form. Not an
// algorithm itself (no registry line).
#pragma once

#include <limits>
#include <string>

#include "algorithms/fusion/limb_common.hpp"
#include "algorithms/fusion/quest.hpp"

namespace imubench {

struct QuestAngleParams {
  /// "9d" (default: QUEST on acc + mag) or "6d" (no magnetometer: the accelerometer tilt, i.e. kf).
  SensorMode mode = SensorMode::nine_d;
  /// The quest filter's form: "davenport" (default) or "inmed2014" (the INMED 2014 author's closed form).
  QuestForm quest_form = QuestForm::davenport;
  /// QUEST accelerometer weight a1, default 0.3 (INMED 2014 start).
  double a1 = 0.3;
  /// QUEST magnetometer weight a2, default 0.9 (INMED 2014 start).
  double a2 = 0.9;
  /// Magnetic dip I (deg); NaN (default) = estimated over the first second
  /// (docs/studies/orientation.md#triad-and-quest).
  double dip_deg = std::numeric_limits<double>::quiet_NaN();
};

#define IMUBENCH_QUEST_ANGLE_FIELDS(P)                                                                                     \
  choice<P>("mode", &P::mode, sensor_mode_names(), "9d: QUEST on acc + mag (default); 6d: accelerometer only"),            \
      choice<P>("quest_form", &P::quest_form, quest_form_names(),                                                          \
                "QUEST form: davenport, or inmed2014 (the author's closed form, rig recordings only)"),                    \
      real<P>("a1", &P::a1, -1e6, 1e6, "", "QUEST accelerometer weight, >= 0 (any in quest_form inmed2014); default 0.3"), \
      real<P>("a2", &P::a2, -1e6, 1e6, "", "QUEST magnetometer weight, >= 0 (any in quest_form inmed2014); default 0.9"),  \
      real<P>("dip_deg", &P::dip_deg, -90.0, 90.0, "deg", "magnetic dip; NaN = estimated")

class QuestAngle {
 public:
  QuestAngle(const QuestAngleParams& p, LimbConvention c);
  bool uses_mag() const { return quest_.uses_mag(); }
  void reset() { quest_.reset(0.0, nullptr); }
  /// Feeds one sample; returns the limb angle (deg) of the QUEST attitude.
  double update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt);
  /// Record variances (docs/studies/orientation.md#common-conventions) with z = this QUEST angle: a
  /// fresh QUEST over the whole series.
  LimbVariances record_variances(const ImuSeries& s) const;
  /// The batch inputs with z = this QUEST angle (the same loop as record_variances, kept per sample).
  LimbInputs inputs(const ImuSeries& s) const;
  /// The measurement key of those inputs (QUEST mode, weights and dip).
  std::string key() const;

 private:
  static Quest::Params quest_params(const QuestAngleParams& p);
  Quest::Params qp_;
  Quest quest_;
  LimbConvention conv_;
};

}  // namespace imubench
