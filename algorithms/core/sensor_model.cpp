#include "algorithms/core/sensor_model.hpp"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>
#include <stdexcept>

namespace imubench {

const char* sensor_kind_name(SensorKind k) {
  switch (k) {
    case SensorKind::acc: return "acc";
    case SensorKind::gyr: return "gyr";
    case SensorKind::mag: return "mag";
  }
  return "?";
}

SensorKind sensor_kind_from(const std::string& name) {
  if (name == "acc") return SensorKind::acc;
  if (name == "gyr") return SensorKind::gyr;
  if (name == "mag") return SensorKind::mag;
  throw std::invalid_argument("unknown sensor '" + name + "' (expected acc, gyr or mag)");
}

Eigen::Vector3d SensorModel::invert(const Eigen::Vector3d& y) const { return A.partialPivLu().solve(y - b); }

Eigen::Matrix3d nonorthogonality_matrix(double alpha, double beta, double gamma) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta);
  const double c = (std::cos(gamma) - ca * cb) / sa;
  Eigen::Matrix3d T;
  T << 1.0, 0.0, 0.0, ca, sa, 0.0, cb, c, std::sqrt(std::max(0.0, 1.0 - cb * cb - c * c));
  return T;
}

Eigen::Matrix3d misalignment_matrix(double phi, double theta, double psi) {
  return (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

SensorModel SensorModel::from_parameters(const Eigen::Vector3d& s, double alpha, double beta, double gamma,
                                         double phi, double theta, double psi, const Eigen::Vector3d& b) {
  SensorModel m;
  m.A = s.asDiagonal() * nonorthogonality_matrix(alpha, beta, gamma) * misalignment_matrix(phi, theta, psi);
  m.b = b;
  return m;
}

SensorModel SensorModel::from_affine(const Eigen::Matrix3d& A, const Eigen::Vector3d& b) {
  SensorModel m;
  m.A = A;
  m.b = b;
  m.valid = A.allFinite() && b.allFinite() && A.determinant() > 0.0;
  return m;
}

SensorModel SensorModel::from_correction(const Eigen::Matrix3d& C, const Eigen::Vector3d& b) {
  const double det = C.determinant();
  if (!std::isfinite(det) || det == 0.0) {
    SensorModel m;
    m.A.setConstant(std::nan(""));
    m.b = b;
    m.valid = false;
    return m;
  }
  return from_affine(C.inverse(), b);
}

Status SensorModel::parts(Parts& out) const {
  // LQ of A through the QR of A^T: A^T = Q0 R0 -> A = R0^T Q0^T = L Q.
  Eigen::HouseholderQR<Eigen::Matrix3d> qr(A.transpose());
  Eigen::Matrix3d L = qr.matrixQR().triangularView<Eigen::Upper>().toDenseMatrix().transpose();
  Eigen::Matrix3d Q = Eigen::Matrix3d(qr.householderQ()).transpose();
  for (int i = 0; i < 3; ++i) {
    if (L(i, i) < 0.0) {  // positive diagonal: L <- L D, Q <- D Q
      L.col(i) *= -1.0;
      Q.row(i) *= -1.0;
    }
  }
  for (int i = 0; i < 3; ++i) out.s(i) = L.row(i).norm();
  out.S = out.s.asDiagonal();
  out.T = out.s.cwiseInverse().asDiagonal() * L;
  out.M = Q;
  const Eigen::Matrix3d& T = out.T;
  out.alpha = std::atan2(T(1, 1), T(1, 0));
  out.beta = std::acos(std::clamp(T(2, 0), -1.0, 1.0));
  out.gamma = std::acos(std::clamp(T(1, 0) * T(2, 0) + T(1, 1) * T(2, 1), -1.0, 1.0));
  out.theta = -std::asin(std::clamp(Q(2, 0), -1.0, 1.0));
  out.phi = std::atan2(Q(2, 1), Q(2, 2));
  out.psi = std::atan2(Q(1, 0), Q(0, 0));
  if (Q.determinant() < 0.0) return Status::failed("improper_axes", "det M < 0: axis-sign mismatch (improper fit)");
  return Status::ok_status();
}

Eigen::Matrix3d SensorModel::t_literal() const {
  Parts p{};
  parts(p);
  const Eigen::Matrix3d L = p.S * p.T;
  return L.diagonal().cwiseInverse().asDiagonal() * L;
}

}  // namespace imubench
