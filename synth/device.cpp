#include "synth/device.hpp"

#include <Eigen/Dense>

#include "algorithms/core/conventions.hpp"

namespace imubench::synth {

namespace {
const char* si_unit(SensorKind k) { return k == SensorKind::acc ? "m_s2" : k == SensorKind::gyr ? "rad_s" : "ut"; }
}  // namespace

TriadDevice draw_device(const TriadParams& p, std::uint64_t model_key, bool nominal, double fs_hz, bool counts) {
  TriadDevice d;
  d.kind = p.kind;
  SeqRng r(model_key);
  const bool normal = p.model_dist == "normal";
  // x from a scalar-or-range key: one draw always consumed, so sweeping a scalar shifts nothing.
  auto X = [&](const Range& x) { return draw(r, x); };
  auto err = [&](double x) { return nominal ? (r.uniform(), 0.0) : normal ? x * r.normal() : x * (2.0 * r.uniform() - 1.0); };
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const double xs = X(p.scale_err), xn = X(p.nonorth), xm = X(p.misalign);
    Vec3 s;
    for (int i = 0; i < 3; ++i) s[i] = 1.0 + err(xs);
    const double al = kPi / 2 + err(xn), be = kPi / 2 + err(xn), ga = kPi / 2 + err(xn);
    const double ph = err(xm), th = err(xm), ps = err(xm);
    d.STM = s.asDiagonal() * nonorthogonality_matrix(al, be, ga) * misalignment_matrix(ph, th, ps);
    // b0: scalar x -> U[-x, x] (N(0, x)); a range -> U[lo, hi].
    for (int i = 0; i < 3; ++i) {
      if (p.bias0.fixed()) d.b0[i] = err(p.bias0.lo);
      else d.b0[i] = nominal ? (r.uniform(), 0.0) : r.uniform(p.bias0.lo, p.bias0.hi);
    }
    d.W.setIdentity();
    d.h.setZero();
    if (p.kind == SensorKind::mag) {
      const double xe = X(p.soft_iron), xh = X(p.hard_iron);
      for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j) {
          const double e = nominal ? (r.uniform(), 0.0) : xe * (2.0 * r.uniform() - 1.0);
          d.W(i, j) += e;
          if (i != j) d.W(j, i) += e;
        }
      if (normal) {
        for (int i = 0; i < 3; ++i) d.h[i] = err(xh);
      } else {
        // Uniform in the ball: direction times radius u^(1/3).
        const double z = 2.0 * r.uniform() - 1.0, phi = 2.0 * kPi * r.uniform(), u = r.uniform();
        const double sz = std::sqrt(std::max(0.0, 1.0 - z * z));
        d.h = nominal ? Vec3::Zero() : Vec3(xh * std::cbrt(u) * Vec3(sz * std::cos(phi), sz * std::sin(phi), z));
      }
    }
    Eigen::SelfAdjointEigenSolver<Mat3> es(d.W);
    if (es.eigenvalues().minCoeff() > 0.0 && (d.STM * d.W).determinant() > 0.0) break;
  }
  if (p.offset != Vec3::Zero()) d.b0 += p.offset;
  if (p.kind == SensorKind::gyr && p.g_sens > 0.0)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) d.G(i, j) = p.g_sens * (nominal ? (r.uniform(), 0.0) : 2.0 * r.uniform() - 1.0);
  const double c1 = X(p.temp_coeff);
  for (int i = 0; i < 3; ++i) {
    const double mag = c1 * (nominal ? (r.uniform(), 1.0) : 0.5 + r.uniform());  // ±50 %
    const double sign = (p.temp_coeff_positive || p.kind != SensorKind::gyr || nominal) ? (r.uniform(), 1.0)
                                                                                        : (r.uniform() < 0.5 ? -1.0 : 1.0);
    d.c1[i] = mag * sign;
  }
  d.c2 = p.temp_coeff2;
  d.sigma.setConstant(p.noise_density ? X(*p.noise_density) * std::sqrt(fs_hz) : p.noise_sd ? X(*p.noise_sd) : 0.0);
  d.K_rw = X(p.bias_rw);
  d.sigma_gm = X(p.bias_inst);
  d.tau_gm = p.bias_tau_s;
  d.range = p.range;
  d.counts = counts;
  const bool has_gain = (p.gain.array() != 0.0).all();
  d.gain = counts ? p.gain : Vec3::Ones();
  d.zero = counts ? p.zero : Vec3::Zero();
  d.cmin = p.count_min;
  d.cmax = p.count_max;
  if (!counts) {
    d.lsb = (p.lsb.array() > 0.0).all() ? p.lsb : has_gain ? Vec3(p.gain.cwiseInverse()) : Vec3::Zero();
    d.quantize = p.quantize && (d.lsb.array() > 0.0).all();
  } else {
    d.quantize = p.quantize;
  }
  const Mat3 A = d.gain.asDiagonal() * d.STM * d.W;
  const Vec3 b = d.out_bias(d.STM * d.h + d.b0);
  d.model = SensorModel::from_affine(A, b);
  d.model.unit_in = counts ? "counts" : si_unit(p.kind);
  d.model.unit_out = si_unit(p.kind);
  return d;
}

}  // namespace imubench::synth
