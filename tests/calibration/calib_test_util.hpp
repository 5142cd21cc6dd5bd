// Test helpers of the calibration tests: sessions built directly from a known SensorModel (clean
// or with a seeded noise), so every test knows the truth it must recover.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/conventions.hpp"
#include "algorithms/registry.hpp"
#include "tests/support/random_draws.hpp"

namespace imubench::test {

/// A model drawn as the synthetic device of docs/studies/calibration.md#synthetic-device (acc:
/// scale 2 %, non-orthogonality 0.5 deg, misalignment 1 deg, bias 0.03 g), from a seeded engine.
inline SensorModel random_model(std::uint64_t seed, double scale_sd = 0.02, double nonorth_deg = 0.5,
                                double misalign_deg = 1.0, double bias_sd = 0.2942) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3 s(1 + scale_sd * n(rng), 1 + scale_sd * n(rng), 1 + scale_sd * n(rng));
  const double a = deg2rad(90 + nonorth_deg * n(rng)), b = deg2rad(90 + nonorth_deg * n(rng)),
               g = deg2rad(90 + nonorth_deg * n(rng));
  const double phi = deg2rad(misalign_deg * n(rng)), th = deg2rad(misalign_deg * n(rng)),
               psi = deg2rad(misalign_deg * n(rng));
  const Vec3 bias(bias_sd * n(rng), bias_sd * n(rng), bias_sd * n(rng));
  return SensorModel::from_parameters(s, a, b, g, phi, th, psi, bias);
}

/// The registered norm-only calibrators (they carry the common `input` parameter), the six-pose closed forms aside.
inline std::vector<std::string> norm_methods() {
  std::vector<std::string> out;
  for (const auto& a : algorithms())
    if (a.family == Family::calibrator && !a.descriptor.needs.six_labelled_poses) {
      bool has_input = false;
      for (const auto& p : a.params) has_input |= p.name == "input";
      if (has_input) out.push_back(a.name);
    }
  return out;
}

/// ‖CᵀC − C₀ᵀC₀‖_F / ‖C₀ᵀC₀‖_F, C = A⁻¹: the error a norm method can be judged by (M unobservable).
inline double gram_error(const SensorModel& est, const SensorModel& truth) {
  const Mat3 C = est.A.inverse(), C0 = truth.A.inverse();
  const Mat3 G = C.transpose() * C, G0 = C0.transpose() * C0;
  return (G - G0).norm() / G0.norm();
}

/// Uniform unit directions (seeded).
inline std::vector<Vec3> uniform_directions(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<Vec3> d;
  while (d.size() < n) {
    Vec3 v = test::draw_vec3(rng, nd);
    if (v.norm() > 1e-6) d.push_back(v.normalized());
  }
  return d;
}

/// A six-position session: `per_pose` samples per pose y = A(ref e) + b (+ noise), labelled.
inline CalibSession six_position_session(const SensorModel& m, double ref, std::size_t per_pose = 50,
                                         double noise_sd = 0.0, std::uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd(0.0, noise_sd > 0 ? noise_sd : 1.0);
  CalibSession s;
  s.kind = SensorKind::acc;
  s.ref_norm = ref;
  const char* labels[6] = {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"};
  for (int k = 0; k < 6; ++k) {
    const Vec3 u = (k % 2 == 0 ? 1.0 : -1.0) * ref * Vec3::Unit(k / 2);
    StaticPose p;
    p.begin = s.y.size();
    for (std::size_t i = 0; i < per_pose; ++i) {
      Vec3 y = m.apply(u);
      if (noise_sd > 0) y += test::draw_vec3(rng, nd) * noise_sd;
      s.t_s.push_back(static_cast<double>(s.y.size()) * 0.01);
      s.y.push_back(y);
    }
    p.end = s.y.size();
    p.label = labels[k];
    Vec3 mean = Vec3::Zero();
    for (std::size_t i = p.begin; i < p.end; ++i) mean += s.y[i];
    p.mean = mean / static_cast<double>(per_pose);
    s.poses.push_back(p);
  }
  return s;
}

/// A session of `n` static poses (one clean sample each = its mean) at the given directions.
inline CalibSession pose_session(const SensorModel& m, double ref, const std::vector<Vec3>& dirs,
                                 SensorKind kind = SensorKind::acc) {
  CalibSession s;
  s.kind = kind;
  s.ref_norm = ref;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const Vec3 y = m.apply(ref * dirs[k]);
    StaticPose p;
    p.begin = s.y.size();
    s.y.push_back(y);
    s.t_s.push_back(static_cast<double>(k));
    p.end = s.y.size();
    p.mean = y;
    p.label = "pose_" + std::to_string(k);
    s.poses.push_back(p);
  }
  return s;
}

}  // namespace imubench::test
