// Same seed, same bytes: trials.csv does not depend on the thread count, on sharding + merge, or on
// an interrupted run resumed.
#include <gtest/gtest.h>

#include <filesystem>

#include "experiments/engine/files.hpp"
#include "experiments/engine/runner.hpp"

namespace fs = std::filesystem;
using namespace imubench::engine;

namespace {

const std::string kConfig = std::string(IMUBENCH_SOURCE_DIR) + "/tests/configs/determinism.toml";

fs::path fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("imubench_det_" + name);
  fs::remove_all(p);
  return p;
}

std::string run(const std::string& name, int threads, std::size_t k = 1, std::size_t n = 1, bool resume = false) {
  RunOptions o;
  o.out = fresh(name).string();
  o.threads = threads;
  o.shard_k = k;
  o.shard_n = n;
  o.resume = resume;
  o.quiet = true;
  return run_experiment(kConfig, o);
}

TEST(Determinism, TrialsCsvIsByteIdenticalForOneAndTwoThreads) {
  const std::string a = read_file(fs::path(run("t1", 1)) / "trials.csv");
  const std::string b = read_file(fs::path(run("t2", 2)) / "trials.csv");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(read_file(fs::temp_directory_path() / "imubench_det_t1" / "summary.csv"),
            read_file(fs::temp_directory_path() / "imubench_det_t2" / "summary.csv"));
}

TEST(Determinism, MergedShardsEqualOneProcess) {
  const std::string whole = read_file(fs::path(run("whole", 2)) / "trials.csv");
  const std::string s1 = run("shard1", 1, 1, 3), s2 = run("shard2", 2, 2, 3), s3 = run("shard3", 1, 3, 3);
  EXPECT_FALSE(fs::exists(fs::path(s1) / "trials.csv")) << "a shard alone must not claim the whole run";
  const fs::path merged = fresh("merged");
  merge_runs({s1, s2, s3}, merged.string());
  EXPECT_EQ(read_file(merged / "trials.csv"), whole);
  EXPECT_EQ(read_file(merged / "summary.csv"), read_file(fs::temp_directory_path() / "imubench_det_whole" / "summary.csv"));
}

TEST(Determinism, ResumeSkipsFinishedItemsAndEndsWithTheSameBytes) {
  const std::string whole = read_file(fs::path(run("full", 2)) / "trials.csv");
  // Simulate an interrupted run: only the first shard's items exist, then resume the whole run.
  RunOptions o;
  o.out = fresh("resumed").string();
  o.quiet = true;
  o.shard_k = 1;
  o.shard_n = 2;
  run_experiment(kConfig, o);
  const auto done_before = std::distance(fs::directory_iterator(fs::path(o.out) / "items"), fs::directory_iterator{});
  const auto stamp = fs::last_write_time(fs::path(o.out) / "items" / "000000.csv");
  o.shard_k = 1;
  o.shard_n = 1;
  o.resume = true;
  run_experiment(kConfig, o);
  EXPECT_EQ(fs::last_write_time(fs::path(o.out) / "items" / "000000.csv"), stamp) << "a finished item was recomputed";
  EXPECT_GT(std::distance(fs::directory_iterator(fs::path(o.out) / "items"), fs::directory_iterator{}), done_before);
  EXPECT_EQ(read_file(fs::path(o.out) / "trials.csv"), whole);
}

}  // namespace
