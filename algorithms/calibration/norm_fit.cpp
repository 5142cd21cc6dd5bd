#include "algorithms/calibration/norm_fit.hpp"

#include <ceres/ceres.h>
#include <ceres/jet.h>
#include <nlopt.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench::calib {

namespace {

using Jet = ceres::Jet<double, 9>;
using Mat3J = Eigen::Matrix<Jet, 3, 3>;

template <class T>
Eigen::Matrix<T, 3, 3> build(CForm f, const T* p) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T z(0.0), one(1.0);
  Eigen::Matrix<T, 3, 3> C;
  switch (f) {
    case CForm::full: C << p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8]; break;
    case CForm::lower: C << p[0], z, z, p[1], p[2], z, p[3], p[4], p[5]; break;
    case CForm::upper: C << p[0], p[1], p[2], z, p[3], p[4], z, z, p[5]; break;
    case CForm::symmetric: C << p[0], p[5], p[4], p[5], p[1], p[3], p[4], p[3], p[2]; break;
    case CForm::inv_diag: C << one / p[0], z, z, z, one / p[1], z, z, z, one / p[2]; break;
    case CForm::skog: {
      // L = S·T (lower), C = L^-1 by forward substitution.
      const T ca = cos(p[3]), sa = sin(p[3]), cb = cos(p[4]);
      const T c = (cos(p[5]) - ca * cb) / sa;
      const T t22 = sqrt(one - cb * cb - c * c);
      const T l00 = p[0], l10 = p[1] * ca, l11 = p[1] * sa, l20 = p[2] * cb, l21 = p[2] * c, l22 = p[2] * t22;
      const T i00 = one / l00, i11 = one / l11, i22 = one / l22;
      const T i10 = -l10 * i00 * i11;
      const T i21 = -l21 * i11 * i22;
      const T i20 = -(l20 * i00 + l21 * i10) * i22;
      C << i00, z, z, i10, i11, z, i20, i21, i22;
      break;
    }
    case CForm::camps:
      C << one / p[0], z, z, p[3] / p[0], one / p[1], z, p[4] / p[0], p[5] / p[1], one / p[2];
      break;
    case CForm::fong: C << p[0], p[3] * p[1], p[4] * p[2], z, p[1], p[5] * p[2], z, z, p[2]; break;
    case CForm::olivares: C << one / p[0], p[3], p[4], p[3], one / p[1], p[5], p[4], p[5], one / p[2]; break;
  }
  return C;
}

// C and dC/dp (9 x n, row-major index 3i+j) through dual numbers.
void form_with_jacobian(CForm f, const double* p, Mat3& C, Eigen::Matrix<double, 9, Eigen::Dynamic>& dC) {
  const int n = form_size(f);
  Jet pj[9];
  for (int k = 0; k < n; ++k) pj[k] = Jet(p[k], k);
  const Mat3J Cj = build<Jet>(f, pj);
  dC.resize(9, n);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      C(i, j) = Cj(i, j).a;
      for (int k = 0; k < n; ++k) dC(3 * i + j, k) = Cj(i, j).v[k];
    }
}

class NormCostFunction final : public ceres::CostFunction {
 public:
  NormCostFunction(const NormData& d, CForm f, NormCost c) : d_(d), f_(f), c_(c) {
    set_num_residuals(static_cast<int>(d.y.size()));
    mutable_parameter_block_sizes()->push_back(form_size(f));
    mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* params, double* residuals, double** jac) const override {
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    norm_residuals(d_, f_, c_, params[0], Vec3(params[1][0], params[1][1], params[1][2]), r, jac ? &J : nullptr);
    if (!r.allFinite()) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, r.size()) = r;
    if (jac) {
      const int np = form_size(f_);
      using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
      if (jac[0]) Eigen::Map<RowMat>(jac[0], r.size(), np) = J.leftCols(np);
      if (jac[1]) Eigen::Map<RowMat>(jac[1], r.size(), 3) = J.rightCols(3);
    }
    return true;
  }

 private:
  const NormData& d_;
  CForm f_;
  NormCost c_;
};

struct NloptCtx {
  const NormData* d;
  CForm f;
  NormCost c;
  bool fix_c;
  std::vector<double> p_fixed;
  int evals = 0;
};

double nlopt_objective(unsigned n, const double* x, double*, void* data) {
  auto* ctx = static_cast<NloptCtx*>(data);
  ++ctx->evals;
  const int np = form_size(ctx->f);
  const double* p = ctx->fix_c ? ctx->p_fixed.data() : x;
  const double* b = ctx->fix_c ? x : x + np;
  (void)n;
  Eigen::VectorXd r;
  norm_residuals(*ctx->d, ctx->f, ctx->c, p, Vec3(b[0], b[1], b[2]), r, nullptr);
  const double v = 0.5 * r.squaredNorm();
  return std::isfinite(v) ? v : 1e300;
}

}  // namespace

int form_size(CForm f) {
  switch (f) {
    case CForm::full: return 9;
    case CForm::inv_diag: return 3;
    default: return 6;
  }
}

const char* form_name(CForm f) {
  switch (f) {
    case CForm::full: return "full";
    case CForm::lower: return "lower";
    case CForm::upper: return "upper";
    case CForm::symmetric: return "symmetric";
    case CForm::inv_diag: return "inv_diag";
    case CForm::skog: return "skog";
    case CForm::camps: return "camps";
    case CForm::fong: return "fong";
    case CForm::olivares: return "olivares";
  }
  return "?";
}

Mat3 form_matrix(CForm f, const double* p) { return build<double>(f, p); }

std::vector<double> form_from_gram(CForm f, const Mat3& G) {
  switch (f) {
    case CForm::full: {
      const Mat3 R = sym_sqrt(G);
      return {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
    }
    case CForm::symmetric: {
      const Mat3 R = sym_sqrt(G);
      return {R(0, 0), R(1, 1), R(2, 2), R(1, 2), R(0, 2), R(0, 1)};
    }
    case CForm::olivares: {
      const Mat3 R = sym_sqrt(G);
      return {1 / R(0, 0), 1 / R(1, 1), 1 / R(2, 2), R(0, 1), R(0, 2), R(1, 2)};
    }
    case CForm::lower: {
      const Mat3 L = lower_root(G);
      return {L(0, 0), L(1, 0), L(1, 1), L(2, 0), L(2, 1), L(2, 2)};
    }
    case CForm::upper: {
      const Mat3 U = upper_root(G);
      return {U(0, 0), U(0, 1), U(0, 2), U(1, 1), U(1, 2), U(2, 2)};
    }
    case CForm::inv_diag:
      return {1 / std::sqrt(G(0, 0)), 1 / std::sqrt(G(1, 1)), 1 / std::sqrt(G(2, 2))};
    case CForm::skog: {
      const Mat3 Linv = lower_root(G).inverse();  // = S·T
      Vec3 s;
      for (int i = 0; i < 3; ++i) s(i) = Linv.row(i).norm();
      const Mat3 T = s.cwiseInverse().asDiagonal() * Linv;
      return {s(0), s(1), s(2), std::atan2(T(1, 1), T(1, 0)), std::acos(std::clamp(T(2, 0), -1.0, 1.0)),
              std::acos(std::clamp(T(1, 0) * T(2, 0) + T(1, 1) * T(2, 1), -1.0, 1.0))};
    }
    case CForm::camps: {
      const Mat3 L = lower_root(G);
      const Vec3 k(1 / L(0, 0), 1 / L(1, 1), 1 / L(2, 2));
      return {k(0), k(1), k(2), L(1, 0) * k(0), L(2, 0) * k(0), L(2, 1) * k(1)};
    }
    case CForm::fong: {
      const Mat3 U = upper_root(G);
      return {U(0, 0), U(1, 1), U(2, 2), U(0, 1) / U(1, 1), U(0, 2) / U(2, 2), U(1, 2) / U(2, 2)};
    }
  }
  return {};
}

void norm_residuals(const NormData& d, CForm f, NormCost c, const double* p, const Vec3& b, Eigen::VectorXd& r,
                    Eigen::MatrixXd* J) {
  Mat3 C;
  Eigen::Matrix<double, 9, Eigen::Dynamic> dC;
  form_with_jacobian(f, p, C, dC);
  const int np = form_size(f);
  const auto n = static_cast<Eigen::Index>(d.y.size());
  r.resize(n);
  if (J) J->resize(n, np + 3);
  const bool frosio = !d.cov_over_n.empty();
  const double ref2 = d.ref * d.ref;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Vec3 e = d.y[static_cast<std::size_t>(k)] - b;
    const Vec3 h = C * e;
    const double nn = h.norm();
    Eigen::Matrix<double, 1, 9> drdC;  // row-major index 3i+j
    Vec3 drdb = Vec3::Zero();
    if (c == NormCost::j1) {
      r(k) = d.ref - nn;
      if (J) {
        const double inv = nn > 0.0 ? 1.0 / nn : 0.0;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) drdC(3 * i + j) = -h(i) * inv * e(j);
        drdb = C.transpose() * h * inv;
      }
    } else {
      r(k) = ref2 - nn * nn;
      if (J) {
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) drdC(3 * i + j) = -2.0 * h(i) * e(j);
        drdb = 2.0 * C.transpose() * h;
      }
      if (frosio) {
        const Mat3& S = d.cov_over_n[static_cast<std::size_t>(k)];
        r(k) += (C * S * C.transpose()).trace();
        if (J) {
          const Mat3 g = 2.0 * C * S;  // d tr(C S Cᵀ) / dC
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) drdC(3 * i + j) += g(i, j);
        }
      }
    }
    if (J) {
      J->row(k).head(np) = drdC * dC;
      J->row(k).tail<3>() = drdb.transpose();
    }
  }
}

NormFit norm_fit(const NormData& d, const Mat3& C0, const Vec3& b0, const NormFitOptions& o) {
  NormFit out;
  const int np = form_size(o.form);
  std::vector<double> p = form_from_gram(o.form, C0.transpose() * C0);
  if (o.fix_c) {
    // bias only: C is held at C0 exactly (full form keeps it unchanged)
    p.assign(C0.data(), C0.data() + 9);
    const Mat3 C0r = C0.transpose();  // data() is column-major: store row-major
    p.assign(C0r.data(), C0r.data() + 9);
  }
  const CForm form = o.fix_c ? CForm::full : o.form;
  const int npf = form_size(form);
  double b[3] = {b0(0), b0(1), b0(2)};
  for (double v : p)
    if (!std::isfinite(v)) {
      out.status = Status::failed("non_pd_quadric", "start cannot be converted to the parameterisation");
      return out;
    }
  bool converged = false;
  if (o.solver == NormSolver::lm) {
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    problem.AddResidualBlock(new NormCostFunction(d, form, o.cost), nullptr, p.data(), b);
    if (o.fix_c) problem.SetParameterBlockConstant(p.data());
    ceres::Solver::Options so;
    // Normal equations: one pass over the N x 12 Jacobian per iteration (QR makes 12, and beyond the
    // cache that grew the 100k-sample solve 40x over 10k); the 12 x 12 system is well scaled here.
    so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.function_tolerance = so.parameter_tolerance = so.gradient_tolerance = 1e-12;
    so.max_num_iterations = o.max_iterations;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary sum;
    ceres::Solve(so, &problem, &sum);
    out.iterations = static_cast<int>(sum.iterations.size());
    converged = sum.termination_type == ceres::CONVERGENCE;
    if (!converged && sum.termination_type != ceres::NO_CONVERGENCE) {
      out.status = Status::failed("no_convergence", "Ceres: " + sum.message);
      return out;
    }
  } else {
    NloptCtx ctx{&d, form, o.cost, o.fix_c, p, 0};
    std::vector<double> x;
    if (!o.fix_c) x = p;
    x.insert(x.end(), b, b + 3);
    nlopt_opt opt = nlopt_create(o.solver == NormSolver::bobyqa ? NLOPT_LN_BOBYQA : NLOPT_LN_SBPLX, static_cast<unsigned>(x.size()));
    nlopt_set_min_objective(opt, nlopt_objective, &ctx);
    nlopt_set_xtol_rel(opt, 1e-10);
    nlopt_set_maxeval(opt, 20000);
    std::vector<double> step(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) step[i] = 0.01 * (std::abs(x[i]) + 1e-3 * (1.0 + std::abs(b0.norm())));
    nlopt_set_initial_step(opt, step.data());
    double fmin = 0;
    const nlopt_result res = nlopt_optimize(opt, x.data(), &fmin);
    nlopt_destroy(opt);
    out.iterations = ctx.evals;
    converged = res > 0 && res != NLOPT_MAXEVAL_REACHED;
    if (res < 0) {
      out.status = Status::failed("no_convergence", "NLopt failed (code " + std::to_string(static_cast<int>(res)) + ")");
      return out;
    }
    if (!o.fix_c) std::copy(x.begin(), x.begin() + npf, p.begin());
    std::copy(x.end() - 3, x.end(), b);
  }
  (void)np;
  out.p = p;
  out.C = form_matrix(form, p.data());
  out.b = Vec3(b[0], b[1], b[2]);
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  norm_residuals(d, form, o.cost, p.data(), out.b, r, &J);
  out.cost = 0.5 * r.squaredNorm();
  if (o.fix_c) J = J.rightCols(3).eval();
  for (Eigen::Index j = 0; j < J.cols(); ++j) {
    const double cn = J.col(j).norm();
    if (cn > 0) J.col(j) /= cn;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(J.transpose() * J);
  const double lmax = es.eigenvalues().maxCoeff();
  out.jac_ratio = lmax > 0 ? std::sqrt(std::max(0.0, es.eigenvalues().minCoeff()) / lmax) : 0.0;

  if (!out.C.allFinite() || !out.b.allFinite()) {
    out.status = Status::failed("no_convergence", "fit is not finite");
    return out;
  }
  if (!(out.C.determinant() > 0.0) && !o.fix_c) {
    out.status = Status::failed("improper_axes", "det C <= 0 after the fit");
    return out;
  }
  if (form == CForm::inv_diag || form == CForm::skog || form == CForm::camps || form == CForm::olivares ||
      form == CForm::fong)
    for (int i = 0; i < 3; ++i)
      if (!(p[static_cast<std::size_t>(i)] > 0.0)) {
        out.status = Status::failed("improper_axes", "a scale factor is <= 0 after the fit");
        return out;
      }
  const double cc = cond3(out.C);
  if (!(cc < 1e4)) {
    out.status = Status::failed("ill_conditioned", "cond(C) = " + std::to_string(cc) + " >= 1e4");
    return out;
  }
  if (!converged) {
    out.status = Status::failed("no_convergence", "no convergence in " + std::to_string(o.max_iterations) + " iterations");
    return out;
  }
  if (!(out.jac_ratio > 1e-10)) {
    out.status = Status::warning("ill_conditioned", "Jacobian sigma_min/sigma_max = " + std::to_string(out.jac_ratio) +
                                                        " <= 1e-10: the data do not determine every parameter");
    return out;
  }
  out.status = Status::ok_status();
  return out;
}

Start common_start(const std::vector<Vec3>& y, const CalibSession& s, double ref) {
  Start st;
  const EllipsoidFit lg = ligriffiths_fit(y, ref);
  if (lg.status.is_ok()) {
    st.C = lg.C;
    st.b = lg.b;
    st.which = "ligriffiths2004";
    return st;
  }
  if (has_six_labels(s)) {
    Vec3 sc;
    for (int i = 0; i < 3; ++i) {
      const Vec3 p = pose_mean(s.y, *find_pose(s, six_labels()[2 * i]));
      const Vec3 m = pose_mean(s.y, *find_pose(s, six_labels()[2 * i + 1]));
      st.b(i) = 0.5 * (p(i) + m(i));
      sc(i) = 0.5 * (p(i) - m(i)) / ref;
    }
    if ((sc.array() > 0.0).all()) {
      st.C = sc.cwiseInverse().asDiagonal();
      st.which = "axis_pair";
      return st;
    }
  }
  Vec3 c = Vec3::Zero();
  for (const auto& v : y) c += v;
  c /= static_cast<double>(std::max<std::size_t>(1, y.size()));
  double mr = 0.0;
  for (const auto& v : y) mr += (v - c).norm();
  mr /= static_cast<double>(std::max<std::size_t>(1, y.size()));
  st.b = c;
  st.C = (mr > 0.0 ? ref / mr : 1.0) * Mat3::Identity();
  st.which = "centroid";
  return st;
}

}  // namespace imubench::calib
