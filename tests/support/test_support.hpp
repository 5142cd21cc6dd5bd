// Shared test helpers: the data root (IMUBENCH_DATA, else ../shared/data beside the source tree)
// and the skip-or-fail rule: without the data, a test skips with a message, except under CI=true.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace imubench::test {

/// The data root, or an empty path when it does not exist.
std::filesystem::path data_root();
/// True under CI=true.
bool in_ci();

}  // namespace imubench::test

/// Use at the top of a test that reads ../shared/data: skips (or fails under CI=true) when absent.
#define IMUBENCH_REQUIRE_DATA(relative)                                                                     \
  do {                                                                                                      \
    const auto imubench_root_ = ::imubench::test::data_root();                                              \
    const auto imubench_path_ = imubench_root_ / (relative);                                                \
    if (imubench_root_.empty() || !std::filesystem::exists(imubench_path_)) {                               \
      const std::string imubench_msg_ = "data not found: " + imubench_path_.string() +                      \
                                        " (set IMUBENCH_DATA to the folder holding the shared recordings)"; \
      if (::imubench::test::in_ci()) FAIL() << imubench_msg_ << " — CI=true requires the data root";        \
      GTEST_SKIP() << imubench_msg_;                                                                        \
    }                                                                                                       \
  } while (0)
