#include "algorithms/calibration/quadric.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>

namespace imubench::calib {

Normalisation Normalisation::of(const std::vector<Vec3>& y) {
  Normalisation nz;
  if (y.empty()) return nz;
  Vec3 m = Vec3::Zero();
  for (const auto& v : y) m += v;
  m /= static_cast<double>(y.size());
  double ss = 0.0;
  for (const auto& v : y) ss += (v - m).squaredNorm();
  nz.centre = m;
  nz.scale = std::sqrt(ss / static_cast<double>(y.size()));
  if (!(nz.scale > 0.0)) nz.scale = 1.0;
  return nz;
}

void quadric_row(const Vec3& v, double* o) {
  const double x = v.x(), yy = v.y(), z = v.z();
  o[0] = x * x, o[1] = yy * yy, o[2] = z * z, o[3] = 2 * yy * z, o[4] = 2 * x * z, o[5] = 2 * x * yy;
  o[6] = 2 * x, o[7] = 2 * yy, o[8] = 2 * z, o[9] = 1.0;
}

Eigen::MatrixXd streamed_r(std::size_t n, int cols, const std::function<void(std::size_t, double*)>& row) {
  constexpr std::size_t kChunk = 2048;
  Eigen::MatrixXd R(0, cols), B;
  std::vector<double> tmp(static_cast<std::size_t>(cols));
  for (std::size_t k0 = 0; k0 < n; k0 += kChunk) {
    const auto m = static_cast<Eigen::Index>(std::min(kChunk, n - k0));
    B.resize(R.rows() + m, cols);
    B.topRows(R.rows()) = R;
    for (Eigen::Index i = 0; i < m; ++i) {
      row(k0 + static_cast<std::size_t>(i), tmp.data());
      for (int j = 0; j < cols; ++j) B(R.rows() + i, j) = tmp[static_cast<std::size_t>(j)];
    }
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(B);
    const Eigen::Index r = std::min<Eigen::Index>(B.rows(), cols);
    R = qr.matrixQR().topRows(r).triangularView<Eigen::Upper>();
  }
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(cols, cols);
  out.topRows(R.rows()) = R;
  return out;
}

Mat3 sym_sqrt(const Mat3& G) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(G);
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
}

Mat3 upper_root(const Mat3& G) {
  Eigen::LLT<Mat3> llt(G);
  return llt.matrixL().transpose();  // G = L Lᵀ = Uᵀ U with U = Lᵀ
}

Mat3 lower_root(const Mat3& G) {
  Mat3 J = Mat3::Zero();
  J(0, 2) = J(1, 1) = J(2, 0) = 1.0;
  const Mat3 R = upper_root(J * G * J);  // J G J = Rᵀ R  ->  G = (J R J)ᵀ (J R J)
  return J * R * J;
}

EllipsoidFit extract_ellipsoid(const Vec10& v, const Normalisation& nz, double ref, RootForm form) {
  EllipsoidFit f;
  Mat3 Q;
  Q << v(0), v(5), v(4), v(5), v(1), v(3), v(4), v(3), v(2);
  const Vec3 q(v(6), v(7), v(8));
  const double d = v(9);
  if (!v.allFinite() || std::abs(Q.determinant()) < 1e-300) {
    f.status = Status::failed("non_pd_quadric", "quadric is singular (no finite centre)");
    return f;
  }
  const Vec3 c0 = -Q.partialPivLu().solve(q);
  const double kappa = c0.dot(Q * c0) - d;
  const Mat3 Qh = Q / kappa;
  Eigen::SelfAdjointEigenSolver<Mat3> es(Qh);
  if (!(kappa != 0.0) || !(es.eigenvalues().minCoeff() > 0.0)) {
    f.status = Status::failed("non_pd_quadric",
                              "fitted quadric is not an ellipsoid (Q/kappa not positive definite): poor coverage?");
    return f;
  }
  const Mat3 root = form == RootForm::symmetric ? sym_sqrt(Qh) : upper_root(Qh);
  f.C = ref * root / nz.scale;
  f.b = nz.centre + nz.scale * c0;
  f.status = Status::ok_status();
  return f;
}

EllipsoidFit ligriffiths_fit(const std::vector<Vec3>& y, double ref) {
  EllipsoidFit f;
  if (y.size() < 10) {
    f.status = Status::failed("too_few_poses", "ligriffiths2004: needs >= 10 points, got " + std::to_string(y.size()));
    return f;
  }
  const Normalisation nz = Normalisation::of(y);
  // Scatter DᵀD by rank-one updates of fixed-size rows: no N x 10 design in memory, so the cost
  // stays linear in N (a dense product over a design larger than the cache was 4x slower per sample).
  Eigen::Matrix<double, 10, 10> S = Eigen::Matrix<double, 10, 10>::Zero();
  for (const auto& v : y) {
    Eigen::Matrix<double, 10, 1> r;
    quadric_row(nz.apply(v), r.data());
    S.selfadjointView<Eigen::Upper>().rankUpdate(r);
  }
  S.triangularView<Eigen::StrictlyLower>() = S.transpose();
  const Eigen::Matrix<double, 6, 6> S11 = S.topLeftCorner<6, 6>();
  const Eigen::Matrix<double, 6, 4> S12 = S.topRightCorner<6, 4>();
  const Eigen::Matrix<double, 4, 4> S22 = S.bottomRightCorner<4, 4>();
  Eigen::FullPivLU<Eigen::Matrix<double, 4, 4>> lu22(S22);
  if (!lu22.isInvertible()) {
    f.status = Status::failed("degenerate_geometry", "ligriffiths2004: the linear block of the scatter is singular");
    return f;
  }
  const Eigen::Matrix<double, 4, 6> S22invS21 = lu22.solve(S12.transpose());
  const Eigen::Matrix<double, 6, 6> Mred = S11 - S12 * S22invS21;
  Eigen::Matrix<double, 6, 6> C1 = Eigen::Matrix<double, 6, 6>::Zero();
  C1.topLeftCorner<3, 3>() << -1, 1, 1, 1, -1, 1, 1, 1, -1;
  C1.bottomRightCorner<3, 3>() = -4.0 * Mat3::Identity();
  const Eigen::Matrix<double, 6, 6> Mgen = C1.inverse() * Mred;
  Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(Mgen);
  // The solution is the eigenvector with v1ᵀC1v1 > 0 (C1 has a single positive direction); its
  // eigenvalue is the fit's residual >= 0, exactly 0 on noise-free data, so the sign of lambda alone
  // cannot pick it.
  int best = -1;
  double best_c = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double l = es.eigenvalues()(i).real();
    if (std::abs(es.eigenvalues()(i).imag()) > 1e-9 * (1.0 + std::abs(l))) continue;
    Eigen::Matrix<double, 6, 1> u = es.eigenvectors().col(i).real();
    u.normalize();
    const double c = u.dot(C1 * u);
    if (c > best_c) {
      best_c = c;
      best = i;
    }
  }
  const Eigen::Matrix<double, 6, 1> v1 = es.eigenvectors().col(best).real();
  Vec10 v;
  v.head<6>() = v1;
  v.tail<4>() = -S22invS21 * v1;
  return extract_ellipsoid(v, nz, ref, RootForm::symmetric);
}

double planarity(const std::vector<Vec3>& y) {
  if (y.size() < 3) return 0.0;
  Vec3 m = Vec3::Zero();
  for (const auto& v : y) m += v;
  m /= static_cast<double>(y.size());
  Mat3 c = Mat3::Zero();
  for (const auto& v : y) c += (v - m) * (v - m).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es(c);
  const double lmax = es.eigenvalues()(2);
  return lmax > 0.0 ? es.eigenvalues()(0) / lmax : 0.0;
}

}  // namespace imubench::calib
