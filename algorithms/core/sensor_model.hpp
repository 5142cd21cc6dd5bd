// The sensor model y = S·T·M·u + b of one triad (docs/studies/calibration.md#sensor-model), shared
// by the synthesizer (the truth it applies) and the calibrators (what they estimate), so errors
// compare like with like.
//   S = diag(s) > 0 scale; T lower-triangular with unit rows (non-orthogonality angles
//   alpha = angle(x,y), beta = angle(x,z), gamma = angle(y,z)); M = Rz(psi) Ry(theta) Rx(phi) misalignment.
// A = S·T·M is stored; S, T, M come from the LQ split of A (from_affine).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "algorithms/core/status.hpp"

namespace imubench {

enum class SensorKind { acc, gyr, mag };
const char* sensor_kind_name(SensorKind k);
SensorKind sensor_kind_from(const std::string& name);  ///< throws std::invalid_argument

struct SensorModel {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  std::string unit_in = "si";   ///< unit of y: "counts", "m_s2", "rad_s", "ut", "g", "dps", "gauss", ...
  std::string unit_out = "si";  ///< unit of u
  bool valid = true;
  /// Which of p = [s_x s_y s_z alpha beta gamma phi theta psi b_x b_y b_z] were identified.
  std::array<bool, 12> identified{true, true, true, true, true, true, true, true, true, true, true, true};

  /// Parameters of the canonical split (radians).
  struct Parts {
    Eigen::Vector3d s;      ///< scale factors
    double alpha, beta, gamma;  ///< non-orthogonality angles (pi/2 = orthogonal)
    double phi, theta, psi;     ///< misalignment (roll, pitch, yaw of M)
    Eigen::Matrix3d S, T, M;
  };

  Eigen::Vector3d apply(const Eigen::Vector3d& u) const { return A * u + b; }
  /// u = A^-1 (y - b).
  Eigen::Vector3d invert(const Eigen::Vector3d& y) const;
  /// LQ decomposition A = S T M. Status failed{improper_axes} when det M < 0.
  Status parts(Parts& out) const;
  /// The literature's unit-diagonal T_lit = diag(L)^-1 L (docs/studies/calibration.md#form).
  Eigen::Matrix3d t_literal() const;

  /// Builds A = S T M from the 12 parameters (angles in radians).
  static SensorModel from_parameters(const Eigen::Vector3d& s, double alpha, double beta, double gamma,
                                     double phi, double theta, double psi, const Eigen::Vector3d& b);
  /// Model from an affine fit y = A u + b (validated: finite, det A > 0).
  static SensorModel from_affine(const Eigen::Matrix3d& A, const Eigen::Vector3d& b);
  /// Model from an estimate u = C (y - b): A = C^-1.
  static SensorModel from_correction(const Eigen::Matrix3d& C, const Eigen::Vector3d& b);
};

/// T with unit rows from the three non-orthogonality angles.
Eigen::Matrix3d nonorthogonality_matrix(double alpha, double beta, double gamma);
/// M = Rz(psi) Ry(theta) Rx(phi).
Eigen::Matrix3d misalignment_matrix(double phi, double theta, double psi);

}  // namespace imubench
