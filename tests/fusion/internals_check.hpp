// Checks a filter's name/value view, diagnostics(), against its typed internals written out field by
// field in the test (so a misnamed, dropped or reordered field in an Internals::each fails).
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "algorithms/core/filter.hpp"

namespace imubench::test {

/// f.diagnostics() holds exactly `expected`: the same names in the same order, the same values.
inline void expect_diagnostics(const OrientationFilter& f, const Diagnostics& expected) {
  const Diagnostics d = f.diagnostics();
  ASSERT_EQ(d.size(), expected.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(d[i].first, expected[i].first) << "entry " << i;
    EXPECT_TRUE(d[i].second == expected[i].second || (std::isnan(d[i].second) && std::isnan(expected[i].second)))
        << d[i].first << ": " << d[i].second << " in the view, " << expected[i].second << " typed";
  }
}

}  // namespace imubench::test
