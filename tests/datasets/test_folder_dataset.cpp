// The generic dataset adapter: a folder of recordings with a dataset.toml (data/README.md, "Add a
// dataset"), named folder:PATH like any other dataset.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/quaternion.hpp"
#include "experiments/datasets/dataset.hpp"

namespace ds = imubench::datasets;
namespace fs = std::filesystem;

namespace {

fs::path make_folder(const std::string& name, const std::string& toml) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("imubench_folder_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "dataset.toml") << toml;
  for (const char* rec : {"walk_01", "walk_02"}) {
    std::ofstream f(dir / (std::string(rec) + ".csv"));
    f << "timestamp;gx;gy;gz;ax;ay;az;qw;qx;qy;qz;moving;pitch\n";
    for (int k = 0; k < 50; ++k)
      f << k * 10 << ";" << (k < 25 ? 0 : 30) << ";0;0;0;0;1;"
        << "0;0.7071067811865476;0.7071067811865476;0;" << (k < 25 ? 0 : 1) << ";" << k * 0.5 << "\n";
  }
  return dir;
}

const char* kToml = R"(files = ".csv"
delimiter = ";"
time_unit = "ms"
[units]
gyr = "dps"
acc = "g"
[columns]
t = "timestamp"
gyr_x = "gx"
gyr_y = "gy"
gyr_z = "gz"
acc_x = "ax"
acc_y = "ay"
acc_z = "az"
[truth]
quaternion = ["qw", "qx", "qy", "qz"]
frame = "ned"
active = "moving"
angle_deg = "pitch"
)";

}  // namespace

TEST(FolderDataset, ReadsRecordingsUnitsAndTruthFromDatasetToml) {
  const fs::path dir = make_folder("good", kToml);
  const auto d = ds::make_dataset("folder:" + dir.string());
  EXPECT_EQ(d->recordings(), (std::vector<std::string>{"walk_01", "walk_02"}));
  const ds::Recording r = d->load("walk_02");
  const auto& s = r.series;
  ASSERT_EQ(s.size(), 50u);
  EXPECT_NEAR(s.fs_hz, 100.0, 1e-9);
  EXPECT_NEAR(s.gyr_b[30].x(), 30 * imubench::kDegToRad, 1e-15);
  EXPECT_NEAR(s.acc_b[0].z(), imubench::kStandardGravity, 1e-12);
  ASSERT_TRUE(s.truth.has_value());
  EXPECT_EQ(s.truth->active[10], 0);
  EXPECT_EQ(s.truth->active[30], 1);
  EXPECT_NEAR(s.truth->angle_rad[4], imubench::deg2rad(2.0), 1e-15);
  // The NED quaternion (0, √½, √½, 0) is the identity attitude in ENU.
  EXPECT_NEAR(imubench::quat_angle_between(s.truth->q_eb[0], imubench::Quat::Identity()), 0.0, 1e-12);
}

TEST(FolderDataset, BadKeysNameTheFileAndLine) {
  const fs::path dir = make_folder("bad", "files = \".csv\"\n[units]\ngyr = \"deg\"\n");
  try {
    (void)ds::make_dataset("folder:" + dir.string());
    ADD_FAILURE() << "accepted";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("dataset.toml:3: units.gyr: unknown gyroscope unit \"deg\""), std::string::npos) << m;
  }
  const fs::path dir2 = make_folder("bad2", "files = \".csv\"\nbogus = 1\n");
  EXPECT_THROW((void)ds::make_dataset("folder:" + dir2.string()), std::runtime_error);
  const fs::path none = fs::path(::testing::TempDir()) / "imubench_folder_none";
  fs::create_directories(none);
  EXPECT_THROW((void)ds::make_dataset("folder:" + none.string()), std::runtime_error);  // no dataset.toml
}
