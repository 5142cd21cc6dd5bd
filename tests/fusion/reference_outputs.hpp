// Per-sample comparison with reference outputs of the authors' libraries on the BROAD trials
// (../shared/reference/<name>/, one .mat per trial; each folder's README gives inputs and
// conventions). The reference root is $IMUBENCH_REFERENCE, else the data root's sibling `reference`.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/quaternion.hpp"
#include "experiments/datasets/mat_file.hpp"
#include "support/test_support.hpp"

namespace imubench::test {

inline std::filesystem::path reference_root() {
  if (const char* r = std::getenv("IMUBENCH_REFERENCE")) return r;
  const auto data = data_root();
  return data.empty() ? std::filesystem::path() : data.parent_path() / "reference";
}

/// Skips (or fails under CI=true) when the reference folder or the BROAD data is missing.
#define IMUBENCH_REQUIRE_REFERENCE(name)                                                                                     \
  do {                                                                                                                       \
    IMUBENCH_REQUIRE_DATA("broad");                                                                                          \
    const auto imubench_ref_ = ::imubench::test::reference_root() / (name);                                                  \
    if (!std::filesystem::is_directory(imubench_ref_)) {                                                                     \
      const std::string imubench_msg_ =                                                                                      \
          "reference outputs not found: " + imubench_ref_.string() + " (set IMUBENCH_REFERENCE to the folder holding them)"; \
      if (::imubench::test::in_ci()) FAIL() << imubench_msg_ << " — CI=true requires them";                                  \
      GTEST_SKIP() << imubench_msg_;                                                                                         \
    }                                                                                                                        \
  } while (0)

/// The reference quaternions `var` (N×4, [w x y z]) of one trial.
inline std::vector<Quat> reference_quats(const std::string& name, const std::string& trial, const std::string& var) {
  const datasets::MatFile f(reference_root() / name / (trial + ".mat"));
  const datasets::MatMatrix m = f.matrix_cols(var, 4, false);
  std::vector<Quat> q(m.rows);
  for (std::size_t k = 0; k < m.rows; ++k) q[k] = Quat(m(k, 0), m(k, 1), m(k, 2), m(k, 3));
  return q;
}

/// Angle between two attitudes (deg), ±q equal; the reference is renormalised (stored in single precision).
inline double attitude_deviation_deg(const Quat& ours, const Quat& ref) {
  const double c = std::abs(ours.normalized().coeffs().dot(ref.normalized().coeffs()));
  return rad2deg(2.0 * std::acos(std::min(1.0, c)));
}

struct Deviation {
  double max_deg = 0.0, mean_deg = 0.0;
  std::size_t worst_sample = 0, n = 0;
};

inline Deviation deviation(const std::vector<Quat>& ours, const std::vector<Quat>& ref) {
  Deviation d;
  EXPECT_EQ(ours.size(), ref.size());
  const std::size_t n = std::min(ours.size(), ref.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double a = attitude_deviation_deg(ours[k], ref[k]);
    sum += a;
    if (a > d.max_deg) d.max_deg = a, d.worst_sample = k;
  }
  d.n = n;
  d.mean_deg = n ? sum / static_cast<double>(n) : 0.0;
  return d;
}

}  // namespace imubench::test
