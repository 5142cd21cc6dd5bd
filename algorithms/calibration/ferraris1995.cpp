#include "algorithms/calibration/ferraris1995.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "algorithms/calibration/common.hpp"
#include "algorithms/core/conventions.hpp"

namespace imubench {

Descriptor Ferraris1995::describe() {
  Descriptor d;
  d.needs.six_labelled_poses = true;  // closed form on one pose per label
  return d;
}

const ParamTable<Ferraris1995::Params>& Ferraris1995::param_table() {
  static const ParamTable<Params> t{
      choice<Params>("sensor", &Params::sensor, {{"acc", Triad::acc}, {"gyr", Triad::gyr}},
                     "triad: acc (six poses) or gyr (+ three rotations)"),
      choice<Params>("bias_form", &Params::bias_form, {{"column_mean", BiasForm::column_mean}, {"imucal_diag", BiasForm::imucal_diag}},
                     "accelerometer bias from B"),
      choice<Params>("compat", &Params::compat, {{"none", Compat::none}, {"imucal", Compat::imucal}},
                     "imucal-compatible arithmetic (regression)"),
      real("expected_angle_deg", &Params::expected_angle_deg, -7200, 7200, "deg",
           "told rotation angle; 0 = 360 with sign from data (imucal: -360)"),
      real("fs_hz", &Params::fs_hz, 0, 1e6, "Hz", "rate of the imucal rectangle sum; 0 = from t_s"),
      real("gravity_m_s2", &Params::gravity_m_s2, 0, 100, "m/s^2", "gravity of the fit; 0 = session ref_norm"),
      real("max_cond", &Params::max_cond, 1, 1e12, "", "largest accepted cond(U_d)"),
      real("nominal_gyr_sensitivity", &Params::nominal_gyr_sensitivity, 0, 1e9, "raw/(rad/s)",
           "nominal gyro sensitivity for the 25 % angle check; 0 = 1 if SI else skipped")};
  return t;
}

namespace {

struct AccFit {
  Mat3 K = Mat3::Identity(), R = Mat3::Identity();
  Vec3 b = Vec3::Zero();
};

// Sample-weighted mean of a triad over the six static poses (imucal stacks them before averaging).
Vec3 static_mean(const std::vector<Vec3>& y, const CalibSession& s) {
  Vec3 sum = Vec3::Zero();
  double n = 0.0;
  for (const auto& l : calib::six_labels()) {
    const StaticPose& p = *calib::find_pose(s, l);
    const double k = static_cast<double>(calib::pose_count(p));
    sum += calib::pose_mean(y, p) * k;
    n += k;
  }
  return sum / n;
}

void pose_columns(const std::vector<Vec3>& y, const CalibSession& s, Mat3& Up, Mat3& Un) {
  for (int j = 0; j < 3; ++j) {
    Up.col(j) = calib::pose_mean(y, *calib::find_pose(s, calib::six_labels()[2 * j]));
    Un.col(j) = calib::pose_mean(y, *calib::find_pose(s, calib::six_labels()[2 * j + 1]));
  }
}

/// The gyroscope part (docs/studies/calibration.md#known-angle-ferraris-rotations): the bias from
/// the static poses, the acceleration sensitivity from their difference, and scale and axes from
/// the three told rotations integrated after the bias and g-sensitivity are removed.
CalibResult calibrate_gyro(const Ferraris1995::Params& p_, const CalibSession& s, const std::vector<Vec3>& acc,
                           const SensorModel& acc_model, double g, FerrarisForm ff, CalibResult res) {
  const bool imucal = p_.compat == Ferraris1995::Compat::imucal;
  if (Status st = calib::check_finite(s.y, "ferraris1995 (gyr)"); st.is_failed()) return calib::failed(st.code, st.message);
  const Vec3 bg = static_mean(s.y, s);
  Mat3 Ugp, Ugn;
  pose_columns(s.y, s, Ugp, Ugn);
  const Mat3 Kga = (Ugp - Ugn) / (2.0 * g);
  ff.b_g = bg;
  ff.K_ga = Kga;

  double fs = p_.fs_hz;
  if (imucal && !(fs > 0.0)) {
    if (s.t_s.size() < 2) return calib::failed("bad_input", "ferraris1995 (imucal): fs_hz or t_s needed");
    std::vector<double> dt;
    for (std::size_t i = 1; i < s.t_s.size(); ++i) dt.push_back(s.t_s[i] - s.t_s[i - 1]);
    std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
    fs = 1.0 / dt[dt.size() / 2];
  }
  if (!imucal && s.t_s.size() != s.y.size())
    return calib::failed("bad_input", "ferraris1995 (gyr): t_s needs one time per sample");

  Mat3 W = Mat3::Zero();
  const char* rot[3] = {"x_rot", "y_rot", "z_rot"};
  for (int j = 0; j < 3; ++j) {
    const RotationSection* r = calib::find_rotation(s, rot[j]);
    if (r == nullptr || r->end <= r->begin + 1 || r->end > s.y.size())
      return calib::failed("missing_pose", std::string("ferraris1995 (gyr): rotation '") + rot[j] + "' is missing or empty");
    auto corrected = [&](std::size_t n) { return Vec3(s.y[n] - bg - Kga * acc_model.invert(acc[n])); };
    Vec3 w = Vec3::Zero();
    if (imucal) {
      for (std::size_t n = r->begin; n < r->end; ++n) w += corrected(n);
      w /= fs;
    } else {
      Vec3 prev = corrected(r->begin);
      for (std::size_t n = r->begin + 1; n < r->end; ++n) {
        const Vec3 cur = corrected(n);
        w += 0.5 * (prev + cur) * (s.t_s[n] - s.t_s[n - 1]);
        prev = cur;
      }
    }
    W.col(j) = w;
  }

  // Told angles: imucal works in degrees (output deg/s); otherwise radians (output rad/s).
  Vec3 theta;
  for (int j = 0; j < 3; ++j) {
    const double told = p_.expected_angle_deg != 0.0 ? p_.expected_angle_deg : (imucal ? -360.0 : std::copysign(360.0, W(j, j)));
    theta(j) = imucal ? told : deg2rad(told);
  }
  const double nominal = p_.nominal_gyr_sensitivity > 0.0 ? p_.nominal_gyr_sensitivity : (s.unit_in == "si" ? 1.0 : 0.0);
  if (!imucal && nominal > 0.0) {
    for (int j = 0; j < 3; ++j) {
      const double ratio = std::abs(W(j, j)) / nominal / std::abs(theta(j));
      if (ratio < 0.75 || ratio > 1.25)
        return calib::failed("angle_mismatch", std::string("ferraris1995 (gyr): ") + rot[j] + " integrates to " +
                                                   std::to_string(ratio * 100.0) + " % of the told angle (a wrong rate?)");
    }
  }
  const Mat3 Mg = W * theta.cwiseInverse().asDiagonal();
  const Vec3 kg2 = (Mg * Mg.transpose()).diagonal();
  ff.K_g = kg2.cwiseSqrt().asDiagonal();
  ff.R_g = ff.K_g.inverse() * Mg;

  res.ferraris = ff;
  std::vector<double> kga_rows;  // row-major, as MODEL.json prints matrices
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) kga_rows.push_back(Kga(i, j));
  res.extra.push_back({"K_ga", kga_rows});
  res.model = SensorModel::from_affine(ff.K_g * ff.R_g, bg);
  res.model.unit_in = s.unit_in;
  res.model.unit_out = imucal ? "dps" : "rad_s";
  if (ff.R_g.determinant() < 0.0 || !res.model.valid) {
    CalibResult f = calib::failed("improper_axes", "ferraris1995 (gyr): det R_g < 0 (told angle sign opposite to the data)");
    f.ferraris = ff;
    f.extra = res.extra;
    return f;
  }
  res.status = Status::ok_status();
  return res;
}

}  // namespace

CalibResult Ferraris1995::calibrate(const CalibSession& s) const {
  const bool imucal = p_.compat == Compat::imucal;
  const bool gyr = p_.sensor == Triad::gyr;
  const double g = p_.gravity_m_s2 > 0.0 ? p_.gravity_m_s2 : (imucal ? 9.81 : s.ref_norm);
  if (!(g > 0.0)) return calib::failed("bad_input", "ferraris1995: gravity must be > 0");
  for (const auto& l : calib::six_labels())
    if (calib::find_pose(s, l) == nullptr)
      return calib::failed("missing_pose", "ferraris1995: pose '" + l + "' is missing (needs x_p x_a y_p y_a z_p z_a)");

  // The accelerometer triad: the session's own samples, or acc_y when the gyro is calibrated.
  const std::vector<Vec3>& acc = gyr ? s.acc_y : s.y;
  if (gyr && acc.size() != s.y.size())
    return calib::failed("bad_input", "ferraris1995 (gyr): the session needs acc_y with one sample per gyro sample");
  if (Status st = calib::check_finite(acc, "ferraris1995"); st.is_failed()) return calib::failed(st.code, st.message);
  for (const auto& p : s.poses)
    if (!p.mean.allFinite()) return calib::failed("bad_input", "ferraris1995: pose '" + p.label + "' mean is not finite");

  Mat3 Up, Un;
  pose_columns(acc, s, Up, Un);
  if (!Up.allFinite() || !Un.allFinite()) return calib::failed("bad_input", "ferraris1995: pose means are not finite");
  const Mat3 B = (Up + Un) / 2.0;
  const Mat3 Ud = Up - Un;
  for (int i = 0; i < 3; ++i)
    if (!(Ud(i, i) > 0.0))
      return calib::failed("degenerate_geometry",
                           "ferraris1995: (U+ - U-)_" + std::to_string(i) + std::to_string(i) + " <= 0: the poses look mislabelled");
  const double cd = calib::cond3(Ud);
  if (!(cd <= p_.max_cond)) return calib::failed("ill_conditioned", "ferraris1995: cond(U_d) = " + std::to_string(cd) + " > max_cond");

  AccFit a;
  const bool diag_bias = imucal || p_.bias_form == BiasForm::imucal_diag;
  a.b = diag_bias ? Vec3(B.diagonal()) : Vec3(B.rowwise().mean());
  const Vec3 k2 = (Ud * Ud.transpose()).diagonal() / (4.0 * g * g);
  a.K = k2.cwiseSqrt().asDiagonal();
  a.R = a.K.inverse() * Ud / (2.0 * g);

  FerrarisForm ff;
  ff.K_a = a.K;
  ff.R_a = a.R;
  ff.b_a = a.b;

  CalibResult res;
  res.cond = cd;
  res.iterations = 0;
  const SensorModel acc_model = SensorModel::from_affine(a.K * a.R, a.b);
  SensorModel::Parts parts{};
  const Status acc_st = acc_model.parts(parts);
  if (a.R.determinant() < 0.0 || acc_st.is_failed()) {
    CalibResult f = calib::failed("improper_axes", "ferraris1995: det R_a < 0 (axis-sign mismatch)");
    f.ferraris = ff;
    return f;
  }
  if (!gyr) {
    res.model = acc_model;
    res.model.unit_in = s.unit_in;
    res.model.unit_out = "m_s2";
    res.status = Status::ok_status();
    res.ferraris = ff;
    // In-sample residual of the six means against +-g e_j (diagnostic cost).
    double c = 0.0;
    for (int j = 0; j < 3; ++j) {
      c += (acc_model.invert(Up.col(j)) - g * Vec3::Unit(j)).squaredNorm();
      c += (acc_model.invert(Un.col(j)) + g * Vec3::Unit(j)).squaredNorm();
    }
    res.cost = c;
    return res;
  }

  return calibrate_gyro(p_, s, acc, acc_model, g, ff, res);
}

}  // namespace imubench
