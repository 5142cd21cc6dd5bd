// The replay scenario: a trajectory CSV through the environment and device stages. A synthetic
// limb motion written out and replayed gives back its ideal readings; bad files name FILE:LINE.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "synth/rng.hpp"
#include "synth_test_util.hpp"

namespace imubench::synth {
namespace {

namespace fs = std::filesystem;

fs::path folder(const char* name) {
  const fs::path d = fs::temp_directory_path() / (std::string("imubench_replay_") + name);
  fs::create_directories(d);
  return d;
}

std::string replay_config(const fs::path& csv, double fs_hz = 40.0) {
  return "[source]\nscenario = \"replay\"\npreset = \"ideal\"\nfs_hz = " + std::to_string(fs_hz) + "\n[synth.replay]\ntrajectory_csv = \"" +
         csv.string() + "\"\n";
}

std::string error_of(const std::string& text) {
  try {
    (void)test::scenario_from(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SynthReplay, ReplayedLimbMotionGivesBackItsIdealReadingsTo1e12) {
  const ImuSeries x = test::scenario_from(
                          "[source]\nscenario = \"limb_pitch\"\npreset = \"ideal\"\nduration_s = 20.0\n"
                          "[synth.limb_pitch]\nintensity = \"mixed\"\n")
                          .generate(derive(5, 1), derive(5, 0))
                          .series;
  const Truth& T = *x.truth;
  const fs::path csv = folder("roundtrip") / "trajectory.csv";
  {
    std::ofstream f(csv);
    f << "t,qw,qx,qy,qz,wx,wy,wz,ax,ay,az,active\n";
    char line[512];
    for (std::size_t k = 0; k < x.size(); ++k) {
      const Quat& q = T.q_eb[k];
      std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", x.t_s[k], q.w(), q.x(),
                    q.y(), q.z(), T.omega_b[k].x(), T.omega_b[k].y(), T.omega_b[k].z(), T.acc_lin_e[k].x(), T.acc_lin_e[k].y(),
                    T.acc_lin_e[k].z(), int(T.active[k]));
      f << line;
    }
  }
  const ImuSeries y = test::scenario_from(replay_config(csv)).generate(derive(5, 1), derive(5, 0)).series;
  ASSERT_EQ(y.size(), x.size());
  double e = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k)
    e = std::max({e, (y.acc_b[k] - x.acc_b[k]).norm(), (y.gyr_b[k] - x.gyr_b[k]).norm(), (y.mag_b[k] - x.mag_b[k]).norm()});
  EXPECT_LE(e, 1e-12);
  EXPECT_EQ(y.truth->active, T.active);
}

TEST(SynthReplay, BadTrajectoryFilesAreErrorsNamingFileAndLine) {
  const fs::path d = folder("bad");
  std::ofstream(d / "short.csv") << "t,qw,qx,qy,qz,wx,wy,wz,ax,ay,az\n0,1,0,0,0,0,0,0,0,0\n";
  EXPECT_NE(error_of(replay_config(d / "short.csv")).find("short.csv:2: expected 11 fields"), std::string::npos);
  std::ofstream(d / "nan.csv") << "t,qw,qx,qy,qz,wx,wy,wz,ax,ay,az\n0,1,0,0,0,0,0,0,0,0,0\n0.025,1,0,0,x,0,0,0,0,0,0\n";
  EXPECT_NE(error_of(replay_config(d / "nan.csv")).find("nan.csv:3: not a number"), std::string::npos);
  std::ofstream(d / "rate.csv") << "t,qw,qx,qy,qz,wx,wy,wz,ax,ay,az\n0,1,0,0,0,0,0,0,0,0,0\n0.01,1,0,0,0,0,0,0,0,0,0\n";
  EXPECT_NE(error_of(replay_config(d / "rate.csv")).find("source.fs_hz is 40"), std::string::npos);
  EXPECT_NE(error_of(replay_config(d / "missing.csv")).find("cannot open"), std::string::npos);
  EXPECT_NE(error_of("[source]\nscenario = \"replay\"\n").find("synth.replay.trajectory_csv: required"), std::string::npos);
}

}  // namespace
}  // namespace imubench::synth
