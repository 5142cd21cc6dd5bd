#include <gtest/gtest.h>

#include <set>

#include "synth_test_util.hpp"

namespace imubench::synth {
namespace {

using test::scenario_from;

std::string error_of(const std::string& text) {
  try {
    (void)scenario_from(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SynthConfig, UnknownKeyNamesFileLineAndPath) {
  const std::string e = error_of("[source]\nkind = \"synth\"\nscenario = \"limb_pitch\"\n[synth.limb_pitch]\nradius_m = 0.3\nbogus = 1\n");
  EXPECT_NE(e.find("test.toml:6: synth.limb_pitch.bogus: unknown key"), std::string::npos) << e;
}

TEST(SynthConfig, WrongTypeAndOutOfRangeAreErrors) {
  EXPECT_NE(error_of("[source]\nscenario = \"limb_pitch\"\n[synth.limb_pitch]\nintensity = 3\n").find("synth.limb_pitch.intensity"),
            std::string::npos);
  EXPECT_NE(error_of("[source]\nscenario = \"limb_pitch\"\nfs_hz = -1.0\n").find("source.fs_hz: out of range"), std::string::npos);
  EXPECT_NE(error_of("[source]\nscenario = \"daily_activity\"\n[synth.daily_activity]\nfirst_rest_s = [1, 4]\n").find("first_rest_s"),
            std::string::npos);
  EXPECT_NE(error_of("[source]\nscenario = \"nope\"\n").find("unknown scenario"), std::string::npos);
}

TEST(SynthConfig, ForeignTriadPrefixAndDoubleSpellingAreErrors) {
  EXPECT_NE(error_of("[source]\nscenario = \"limb_pitch\"\n[synth.sensor.acc]\ngyr_noise_sd_dps = 1.0\n").find("belongs to [synth.sensor.gyr]"),
            std::string::npos);
  EXPECT_NE(error_of("[source]\nscenario = \"limb_pitch\"\n[synth.earth]\ngravity_m_s2 = 9.8\ngravity_g = 1.0\n").find("one spelling"),
            std::string::npos);
  EXPECT_NE(error_of("[source]\nscenario = \"limb_pitch\"\n[synth.sensor.acc]\nacc_noise_sd_mg = 1.0\nacc_noise_density_mg_rthz = 1.0\n")
                .find("conflicts"),
            std::string::npos);
}

TEST(SynthConfig, UnitSuffixesConvertToSi) {
  const Scenario a = scenario_from("[source]\nscenario = \"limb_pitch\"\npreset = \"ideal\"\n[synth.earth]\ngravity_g = 1.0\n");
  const auto r = a.generate(1, 1);
  EXPECT_NEAR(r.series.truth->earth.gravity_m_s2, 9.80665, 1e-12);
  const Scenario b = scenario_from("[source]\nscenario = \"limb_pitch\"\npreset = \"ideal\"\n[synth.earth]\nmag_field_gauss = 0.5\n");
  EXPECT_NEAR(b.generate(1, 1).series.truth->earth.mag_field_ut, 50.0, 1e-12);
}

TEST(SynthConfig, AliasesResolveAndResolvedTableHasEveryKey) {
  const Scenario s = scenario_from("[source]\nscenario = \"six_position\"\n");
  EXPECT_EQ(s.name(), "calib_six_position");
  const toml::table r = s.resolved();
  EXPECT_EQ(r["source"]["scenario"].value<std::string>(), "calib_six_position");
  EXPECT_TRUE(r["synth"]["sensor"]["acc"]["acc_bias0_m_s2"]);
  EXPECT_TRUE(r["synth"]["calib_six_position"]["hold_s"]);
  // Re-reading the resolved table gives the same scenario.
  const Scenario again = Scenario::from_toml(*r["source"].as_table(), r["synth"].as_table(), "resolved");
  EXPECT_EQ(again.name(), s.name());
}

TEST(SynthConfig, ListKeysDocumentsEveryScenarioUniquely) {
  const auto keys = list_keys();
  std::set<std::string> names;
  for (const auto& k : keys) {
    EXPECT_TRUE(names.insert(k.key).second) << "duplicate " << k.key;
    EXPECT_FALSE(k.doc.empty()) << k.key;
  }
  for (const char* k : {"source.fs_hz", "synth.earth.mag_dip_deg", "synth.sensor.gyr.gyr_noise_density_dps_rthz",
                        "synth.sensor.acc.acc_noise_density_mg_rthz", "synth.daily_activity.walk_acc_v_g",
                        "synth.limb_pitch.radius_m", "synth.random_rotation_3d.rate_rms_dps", "synth.calib_sphere.holes",
                        "synth.calib_gyro_rotations.turn_angle_err_deg", "synth.temperature.temp_self_heat_c",
                        "synth.timing.jitter_s"})
    EXPECT_TRUE(names.count(k)) << k;
}

}  // namespace
}  // namespace imubench::synth
