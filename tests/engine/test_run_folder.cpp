// Run-folder integrity (issue 16, reproducers 2-7): a folder is bound to its config, one writer at
// a time, every work item proves itself whole, nothing good is overwritten by something unchecked,
// and merge takes each work item exactly once from shards of one run.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>

#include "experiments/engine/config.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/plan.hpp"
#include "experiments/engine/run_folder.hpp"
#include "experiments/engine/runner.hpp"
#include "experiments/engine/summary.hpp"
#include "experiments/workspace/workspace.hpp"

namespace fs = std::filesystem;
using namespace imubench::engine;

namespace {

const std::string kConfig = std::string(IMUBENCH_SOURCE_DIR) + "/tests/configs/determinism.toml";

/// A scratch folder of its own per test (ctest runs tests in parallel processes).
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name) : dir(fs::temp_directory_path() / ("imubench_rf_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  fs::path operator/(const std::string& s) const { return dir / s; }
};

fs::path run(const fs::path& out, std::size_t k = 1, std::size_t n = 1, bool resume = false, std::optional<std::size_t> trials = {},
             const std::string& config = kConfig) {
  RunOptions o;
  o.out = out.string();
  o.threads = 2;
  o.shard_k = k;
  o.shard_n = n;
  o.resume = resume;
  o.trials = trials;
  o.quiet = true;
  return run_experiment(config, o);
}

/// The message of the exception `f` throws ("" when it throws none).
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

void write(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

/// Replaces the first occurrence of `from` in a file.
void edit(const fs::path& p, const std::string& from, const std::string& to) {
  std::string s = read_file(p);
  const auto at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << p;
  write(p, s.replace(at, from.size(), to));
}

std::string config_with(const std::string& from, const std::string& to) {
  std::string s = read_file(kConfig);
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

// ---- reproducer 2: an item whose cell or item id was changed crashed report, --resume and merge

TEST(RunFolder, ItemWithAnotherCellIsNamedByReportResumeAndMerge) {
  Scratch s("cell");
  const fs::path r = run(s / "r");
  const std::string trials = read_file(r / "trials.csv");
  edit(r / "items" / "000003.csv", "3,0,intensity=low,3,", "3,1,intensity=high,3,");
  const std::string e = error_of([&] { report_run(r.string()); });
  EXPECT_NE(e.find("items/000003.csv:1: cell 1 is not item 3's cell (0)"), std::string::npos) << e;
  EXPECT_EQ(read_file(r / "trials.csv"), trials) << "report replaced a good trials.csv before checking the items";
  const std::string m = error_of([&] { merge_runs({r.string()}, (s / "m").string()); });
  EXPECT_NE(m.find("items/000003.csv:1: cell 1"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(s / "m")) << "a refused merge left an output";
  // --resume recomputes the damaged item and ends with the run's bytes
  run(r, 1, 1, true);
  EXPECT_EQ(read_file(r / "trials.csv"), trials);
}

TEST(RunFolder, ItemWithAnotherItemIdIsNamed) {
  Scratch s("itemid");
  const fs::path r = run(s / "r");
  edit(r / "items" / "000003.csv", "3,0,intensity=low,3,", "4,0,intensity=low,3,");
  const std::string e = error_of([&] { report_run(r.string()); });
  EXPECT_NE(e.find("items/000003.csv:1: a row of item '4' in item 3's file"), std::string::npos) << e;
}

TEST(RunFolder, SummaryReaderRefusesRowsThatAreNotThePlans) {
  Scratch s("reader");
  const fs::path r = run(s / "r");
  const auto plan = make_plan(load_config(kConfig), imubench::Workspace::current());
  const std::string good = read_file(r / "trials.csv");
  const std::vector<std::pair<std::string, std::string>> edits{
      {"\n3,0,intensity=low,3,", "\n3,1,intensity=low,3,"},                         // another cell
      {"\n3,0,intensity=low,3,", "\n99,0,intensity=low,3,"},                        // no such item
      {",kf,KF,grid,0,", ",kf,KX,grid,0,"},                                         // no such label
      {",kf,KF,grid,0,", ",kf,KF,grid,70,"},                                        // no such grid cell
      {",kf,KF,grid,0,", ",madgwick,KF,grid,0,"},                                   // another algorithm
      {"\n0,0,intensity=low,0,trial_0000,", "\n0,0,intensity=low,0,trial_0001,"}};  // another recording
  for (const auto& [from, to] : edits) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    write(r / "trials.csv", t);
    const std::string e = error_of([&] { summarise(*plan, r); });
    EXPECT_NE(e.find("trials.csv:"), std::string::npos) << to << ": " << e;
    EXPECT_NE(e.find("not a row of this run"), std::string::npos) << to << ": " << e;
  }
  // a missing row (a grid cell of one item) is named too
  std::string t = good;
  const auto at = t.find("\n0,0,intensity=low,0,trial_0000,");
  t.erase(at, t.find('\n', at + 1) - at);
  write(r / "trials.csv", t);
  const std::string e = error_of([&] { summarise(*plan, r); });
  EXPECT_NE(e.find("work item 0 has no row for grid cell 0 of row KF"), std::string::npos) << e;
}

// ---- reproducer 3: --resume trusted the folder, not the config

TEST(RunFolder, ResumeRefusesAnotherTrialCountQuickFlagOrConfig) {
  Scratch s("resume");
  const fs::path r = run(s / "r");
  const std::string trials = read_file(r / "trials.csv"), manifest = read_file(r / "manifest.json");
  std::string e = error_of([&] { run(r, 1, 1, true, 3); });
  EXPECT_NE(e.find("it was run with 6 trials, not 3"), std::string::npos) << e;
  const fs::path other = s / "other.toml";
  write(other, config_with("master_seed = 20141001", "master_seed = 5"));
  e = error_of([&] { run(r, 1, 1, true, {}, other.string()); });
  EXPECT_NE(e.find("not of 'determinism'"), std::string::npos) << e;
  write(other, config_with("name = \"determinism\"", "name = \"smoke\""));
  e = error_of([&] { run(r, 1, 1, true, {}, other.string()); });
  EXPECT_NE(e.find("holds a run of config 'determinism'"), std::string::npos) << e;
  RunOptions o;
  o.out = r.string();
  o.resume = o.quick = o.quiet = true;
  e = error_of([&] { run_experiment(kConfig, o); });
  EXPECT_NE(e.find("run without --quick"), std::string::npos) << e;
  EXPECT_EQ(read_file(r / "trials.csv"), trials) << "a refused resume changed the run";
  EXPECT_EQ(read_file(r / "manifest.json"), manifest);
}

TEST(RunFolder, ResumeRefusesItemsOfAnotherShardAndAcceptsTheWholeRun) {
  Scratch s("shard");
  const fs::path r = run(s / "r", 1, 3);
  const std::string e = error_of([&] { run(r, 2, 3, true); });
  EXPECT_NE(e.find("holds work item 0, which is not in shard 2/3"), std::string::npos) << e;
  run(r, 1, 1, true);  // shard 1/3's items are items of the whole run
  EXPECT_EQ(read_file(r / "trials.csv"), read_file(run(s / "whole") / "trials.csv"));
}

// ---- reproducer 4: merge accepted wrong inputs and left a partial output

TEST(Merge, RefusesDuplicatesMixedTrialCountsAndItsOwnInput) {
  Scratch s("merge");
  const fs::path a1 = run(s / "a1", 1, 2), a2 = run(s / "a2", 2, 2), b2 = run(s / "b2", 2, 2, false, 4);
  fs::copy(a1, s / "a1copy", fs::copy_options::recursive);
  const auto refused = [&](const std::vector<std::string>& in, const fs::path& out, const std::string& why) {
    const std::string e = error_of([&] { merge_runs(in, out.string()); });
    EXPECT_NE(e.find(why), std::string::npos) << e;
  };
  refused({a1, a1, a2}, s / "m", "is given twice");
  refused({a1, (s / "a1copy").string(), a2}, s / "m", "work item 0 is in both");
  refused({a1, b2}, s / "m", "is not a shard of the run in");
  refused({a1, a2}, a2, "is one of the inputs");
  refused({a1}, s / "m", "of 12 work items are missing");
  EXPECT_FALSE(fs::exists(s / "m"));
  for (const auto& e : fs::directory_iterator(s.dir))
    EXPECT_EQ(e.path().filename().string().find(".m.merge"), std::string::npos) << e.path();
  merge_runs({a1, a2}, (s / "m").string());
  EXPECT_EQ(read_file(s / "m" / "trials.csv"), read_file(run(s / "whole") / "trials.csv"));
}

TEST(Merge, ARefusedMergeLeavesTheOldOutputAsItWas) {
  Scratch s("remerge");
  const fs::path a1 = run(s / "a1", 1, 2), a2 = run(s / "a2", 2, 2);
  merge_runs({a1, a2}, (s / "m").string());
  const std::string before = read_file(s / "m" / "summary.csv");
  fs::remove(item_file(a2, 1));
  EXPECT_NE(error_of([&] { merge_runs({a1, a2}, (s / "m").string()); }), "");
  EXPECT_EQ(read_file(s / "m" / "summary.csv"), before);
  EXPECT_TRUE(fs::exists(s / "m" / "trials.csv"));
}

// ---- reproducer 5: two runs into one folder interleaved

TEST(RunFolder, ASecondWriterIsRefusedWhileTheFolderIsLocked) {
  Scratch s("lock");
  const fs::path r = run(s / "r");
  const std::string trials = read_file(r / "trials.csv");
  {
    const FolderLock held(r, true);  // as a running imubench holds it
    const std::string e = error_of([&] { run(r); });
    EXPECT_NE(e.find("is in use by another imubench process"), std::string::npos) << e;
    EXPECT_NE(error_of([&] { report_run(r.string()); }).find("in use"), std::string::npos);
    EXPECT_NE(error_of([&] { merge_runs({r.string()}, (s / "m").string()); }).find("in use"), std::string::npos);
  }
  EXPECT_EQ(read_file(r / "trials.csv"), trials);
  report_run(r.string());  // free again
}

// ---- reproducer 6: --out replaced whatever was there

TEST(RunFolder, OutRefusesEmptySymlinkFileFifoAndAForeignFolder) {
  Scratch s("out");
  fs::create_directories(s / "real");
  fs::create_directory_symlink(s / "real", s / "link");
  write(s / "file", "x");
  ASSERT_EQ(::mkfifo((s / "fifo").c_str(), 0644), 0);
  fs::create_directories(s / "foreign");
  write(s / "foreign" / "notes.txt", "mine");
  EXPECT_NE(error_of([&] { check_output_folder("", "--out"); }).find("--out is empty"), std::string::npos);
  EXPECT_NE(error_of([&] { run(s / "link"); }).find("is a symlink"), std::string::npos);
  EXPECT_NE(error_of([&] { run(s / "file"); }).find("is not a folder"), std::string::npos);
  EXPECT_NE(error_of([&] { run(s / "fifo"); }).find("is not a folder"), std::string::npos);
  EXPECT_NE(error_of([&] { run(s / "foreign"); }).find("holds files but no imubench run"), std::string::npos);
  EXPECT_TRUE(fs::is_symlink(s / "link"));
  EXPECT_TRUE(fs::is_fifo(s / "fifo"));
  EXPECT_EQ(read_file(s / "foreign" / "notes.txt"), "mine");
  EXPECT_TRUE(fs::is_empty(s / "real"));
}

TEST(Files, AWriteErrorIsAnErrorAndLeavesNoTemporary) {
  Scratch s("write");
  // /dev/full: a device is written to as it is (never replaced by a file), and its ENOSPC is an error
  const std::string e = error_of([] { write_file_atomic("/dev/full", "x"); });
  EXPECT_NE(e.find("No space left on device"), std::string::npos) << e;
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  // a file size limit (as a full device): EFBIG on write, the temporary removed, the old file kept
  write(s / "f.csv", "old");
  rlimit old{};
  ::getrlimit(RLIMIT_FSIZE, &old);
  const auto handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 4096;
  ::setrlimit(RLIMIT_FSIZE, &small);
  const std::string big = error_of([&] { write_file_atomic(s / "f.csv", std::string(100000, 'x')); });
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, handler);
  EXPECT_NE(big.find("write failed"), std::string::npos) << big;
  EXPECT_EQ(read_file(s / "f.csv"), "old");
  for (const auto& f : fs::directory_iterator(s.dir)) EXPECT_EQ(f.path().filename(), "f.csv");
}

// ---- reproducer 7: report and --resume destroyed a good trials.csv; empty or truncated items

TEST(RunFolder, EmptyTruncatedAndCorruptedItemsAreNamedAndNothingIsWritten) {
  Scratch s("damaged");
  const fs::path r = run(s / "r");
  const std::string trials = read_file(r / "trials.csv"), summary = read_file(r / "summary.csv");
  const std::string item5 = read_file(item_file(r, 5));
  write(item_file(r, 4), "");                                     // empty
  write(item_file(r, 5), item5.substr(0, item5.size() / 2));      // cut inside a line
  write(item_file(r, 6), item5.substr(0, item5.find('\n') + 1));  // cut at a line end
  edit(item_file(r, 7), ",ok\n", ",failed:diverged\n");           // edited
  edit(counts_file(r, 8), "", "\x01");                            // counts changed
  const std::string e = error_of([&] { report_run(r.string()); });
  for (const char* what :
       {"5 damaged work items", "items/000004.csv: empty", "items/000005.csv: truncated", "items/000006.csv: no end line",
        "items/000007.csv: its rows do not match their hash", "counts/000008.bin: does not match"})
    EXPECT_NE(e.find(what), std::string::npos) << what << " in: " << e;
  EXPECT_EQ(read_file(r / "trials.csv"), trials);
  EXPECT_EQ(read_file(r / "summary.csv"), summary);
  run(r, 1, 1, true);  // --resume runs the damaged items again
  EXPECT_EQ(read_file(r / "trials.csv"), trials);
  EXPECT_EQ(read_file(r / "summary.csv"), summary);
}

// ---- reproducer 11: *.tmpPID files of a killed writer were left behind

TEST(RunFolder, TemporariesOfADeadWriterAreRemoved) {
  Scratch s("tmp");
  const fs::path r = run(s / "r");
  write(r / "items" / "000002.csv.tmp999999999", "half");
  write(r / "summary.csv.tmp999999999", "half");
  run(r, 1, 1, true);
  EXPECT_FALSE(fs::exists(r / "items" / "000002.csv.tmp999999999"));
  EXPECT_FALSE(fs::exists(r / "summary.csv.tmp999999999"));
}

TEST(RunFolder, AFreshRunReplacesTheRunItFinds) {
  Scratch s("replace");
  const fs::path r = run(s / "r", 1, 1, false, 4);
  write(r / "stale.txt", "from the old run");
  run(r);
  EXPECT_FALSE(fs::exists(r / "stale.txt"));
  EXPECT_EQ(read_file(r / "trials.csv"), read_file(run(s / "fresh") / "trials.csv"));
}

}  // namespace
