// Every dataset-sourced config under experiments/configs/ names a known dataset and recordings that
// exist (full and --quick): the part of a config's validation that needs the real recordings.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/engine/config.hpp"
#include "experiments/engine/source.hpp"
#include "support/test_support.hpp"

using namespace imubench::engine;
namespace fs = std::filesystem;

TEST(AllConfigsData, EveryDatasetConfigFindsItsRecordings) {
  IMUBENCH_REQUIRE_DATA("README.md");
  std::vector<std::string> paths;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(IMUBENCH_SOURCE_DIR) / "experiments" / "configs"))
    if (e.is_regular_file() && e.path().extension() == ".toml") paths.push_back(e.path().string());
  std::sort(paths.begin(), paths.end());
  std::size_t checked = 0;
  for (const auto& p : paths) {
    SCOPED_TRACE(p);
    LoadOptions q;
    q.quick = true;
    if (load_config(p, q).source_kind != "dataset") continue;  // the quick grid parses fast (orient_full's full one does not)
    for (const bool quick : {false, true}) {
      LoadOptions o;
      o.quick = quick;
      const ExperimentConfig cfg = load_config(p, o);
      std::size_t n = 0;
      ASSERT_NO_THROW(n = Source(cfg).trials());
      EXPECT_GT(n, 0u);
      if (!cfg.recordings.empty()) {
        EXPECT_EQ(n, cfg.recordings.size());
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 2u * 10u) << "expected the thesis and beyond dataset configs";
}
