#include "algorithms/calibration/lotters1998.hpp"

#include <cmath>
#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

const ParamTable<Lotters1998::Params>& Lotters1998::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_NORM_COMMON_FIELDS(Params),
      choice<Params>("mode", &Params::mode, {{"batch", Params::Mode::batch}, {"recursive", Params::Mode::recursive}},
                     "batch LM or the recursive in-use form"),
      real<Params>("mu", &Params::mu, 0.0, 1.0, "", "step of the recursive form")};
  return t;
}

CalibResult Lotters1998::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "lotters1998", true, 6, pr, fail)) return fail;
  if (p_.mode == Params::Mode::batch) {
    const calib::Start st0 = calib::common_start(pr.y, s, pr.ref);
    const calib::MethodFit f = calib::iterative_fit(pr, s, p_, calib::CForm::inv_diag, calib::NormCost::j1, {}, &st0);
    CalibResult r = calib::finish_norm(pr, s, f, "lotters1998", 6);
    if (r.model.valid) r.model.identified = {true, true, true, false, false, false, false, false, false, true, true, true};
    return r;
  }
  // Recursive in-use form: per pose, gradient step on r² / 2 in parameters normalised by the start.
  const calib::Start st = calib::common_start(pr.y, s, pr.ref);
  const Mat3 G = st.C.transpose() * st.C;
  Eigen::Matrix<double, 6, 1> th0, th;
  for (int i = 0; i < 3; ++i) {
    th0(i) = 1.0 / std::sqrt(G(i, i));
    th0(3 + i) = st.b(i);
  }
  const Eigen::Matrix<double, 6, 1> scale = th0.cwiseAbs().cwiseMax(1e-9 * th0.head<3>().maxCoeff());
  th.setOnes();
  th.tail<3>() = th0.tail<3>().cwiseQuotient(scale.tail<3>());
  for (int pass = 0; pass < 50; ++pass)
    for (const auto& y : pr.y) {
      const Vec3 sv = th.head<3>().cwiseProduct(scale.head<3>());
      const Vec3 bv = th.tail<3>().cwiseProduct(scale.tail<3>());
      const Vec3 h = (y - bv).cwiseQuotient(sv);
      const double nn = h.norm(), r = pr.ref - nn;
      Eigen::Matrix<double, 6, 1> g;
      for (int i = 0; i < 3; ++i) {
        g(i) = h(i) * h(i) / sv(i) / nn * scale(i);        // dr/ds_i
        g(3 + i) = h(i) / sv(i) / nn * scale(3 + i);      // dr/db_i
      }
      th -= p_.mu * r * g / (pr.ref * pr.ref);
    }
  calib::MethodFit f;
  const Vec3 sv = th.head<3>().cwiseProduct(scale.head<3>());
  f.C = sv.cwiseInverse().asDiagonal();
  f.b = th.tail<3>().cwiseProduct(scale.tail<3>());
  f.status = (sv.array() > 0).all() ? Status::ok_status() : Status::failed("no_convergence", "recursion diverged");
  f.iterations = 50;
  f.start = st.which;
  CalibResult r = calib::finish_norm(pr, s, f, "lotters1998", 6);
  if (r.model.valid) r.model.identified = {true, true, true, false, false, false, false, false, false, true, true, true};
  return r;
}

}  // namespace imubench
