#include "algorithms/calibration/vasconcelos2011.hpp"

#include <ceres/ceres.h>
#include <Eigen/LU>
#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

namespace {

struct DirectionResidual {
  DirectionResidual(const Vec3& y, double ref) : y_(y), ref_(ref) {}
  template <class T>
  bool operator()(const T* a, const T* b, const T* m, T* r) const {
    // y - b - ref·A·m with A upper-triangular [a0 a1 a2; 0 a3 a4; 0 0 a5].
    const T am0 = a[0] * m[0] + a[1] * m[1] + a[2] * m[2];
    const T am1 = a[3] * m[1] + a[4] * m[2];
    const T am2 = a[5] * m[2];
    r[0] = T(y_.x()) - b[0] - T(ref_) * am0;
    r[1] = T(y_.y()) - b[1] - T(ref_) * am1;
    r[2] = T(y_.z()) - b[2] - T(ref_) * am2;
    return true;
  }
  Vec3 y_;
  double ref_;
};

}  // namespace

const ParamTable<Vasconcelos2011::Params>& Vasconcelos2011::param_table() {
  static const ParamTable<Params> t{IMUBENCH_NORM_COMMON_FIELDS(Params),
        integer<Params, int>("max_samples", &Params::max_samples, 10, 1000000, "samples", "subsample above this")};
  return t;
}

CalibResult Vasconcelos2011::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "vasconcelos2011", false, 10, pr, fail)) return fail;
  std::vector<Vec3> y = pr.y;
  std::string note;
  if (y.size() > static_cast<std::size_t>(p_.max_samples)) {
    std::vector<Vec3> sub;
    const double step = static_cast<double>(y.size()) / p_.max_samples;
    for (int i = 0; i < p_.max_samples; ++i) sub.push_back(y[static_cast<std::size_t>(i * step)]);
    note = "subsampled " + std::to_string(y.size()) + " -> " + std::to_string(sub.size());
    y.swap(sub);
  }
  const calib::Start st = calib::common_start(pr.y, s, pr.ref);
  // A = C^-1 as an upper-triangular factor: AᵀA... C's Gram G = CᵀC; A Aᵀ = G^-1 with A upper.
  const Mat3 Ginv = (st.C.transpose() * st.C).inverse();
  const Mat3 Au = calib::lower_root(Ginv).transpose();  // Au Auᵀ = Ginv (Au upper)
  double a[6] = {Au(0, 0), Au(0, 1), Au(0, 2), Au(1, 1), Au(1, 2), Au(2, 2)};
  double b[3] = {st.b(0), st.b(1), st.b(2)};
  const Mat3 Cu = Au.inverse();
  std::vector<double> m(3 * y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    const Vec3 d = (Cu * (y[k] - st.b)).normalized();
    m[3 * k] = d.x();
    m[3 * k + 1] = d.y();
    m[3 * k + 2] = d.z();
  }
  ceres::Problem problem;
  for (std::size_t k = 0; k < y.size(); ++k) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DirectionResidual, 3, 6, 3, 3>(new DirectionResidual(y[k], pr.ref)),
                             nullptr, a, b, &m[3 * k]);
    problem.SetManifold(&m[3 * k], new ceres::SphereManifold<3>());
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.function_tolerance = so.parameter_tolerance = so.gradient_tolerance = 1e-12;
  so.max_num_iterations = 200;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  calib::MethodFit f;
  f.iterations = static_cast<int>(sum.iterations.size());
  f.cost = sum.final_cost;
  f.start = st.which + (note.empty() ? "" : ", " + note);
  Mat3 A;
  A << a[0], a[1], a[2], 0, a[3], a[4], 0, 0, a[5];
  f.C = A.inverse();
  f.b = Vec3(b[0], b[1], b[2]);
  if (sum.termination_type != ceres::CONVERGENCE) f.status = Status::failed("no_convergence", "Ceres: " + sum.message);
  else if (!(calib::cond3(f.C) < 1e4)) f.status = Status::failed("ill_conditioned", "cond(C) >= 1e4");
  else f.status = Status::ok_status();
  return calib::finish_norm(pr, s, f, "vasconcelos2011");
}

}  // namespace imubench
