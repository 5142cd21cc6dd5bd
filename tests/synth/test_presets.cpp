// Presets are data files (synth/presets/*.toml) embedded in the library: each one validates with
// every scenario, a typo in one names its file, `base` and `for_scenario` compose as documented.
#include <gtest/gtest.h>

#include "synth/config.hpp"
#include "synth/params.hpp"
#include "synth/presets.hpp"
#include "synth_test_util.hpp"

namespace imubench::synth {
namespace {

TEST(SynthPresets, EveryEmbeddedPresetValidatesWithEveryScenario) {
  ASSERT_GE(preset_names().size(), 6u);
  for (const std::string& p : preset_names())
    for (const char* const* s = kScenarioNames; *s; ++s) {
      if (std::string(*s) == "replay") continue;  // needs a trajectory file: SynthReplay.*
      SCOPED_TRACE(p + " / " + *s);
      EXPECT_NO_THROW((void)test::scenario_from("[source]\nscenario = \"" + std::string(*s) + "\"\npreset = \"" + p + "\"\n"));
    }
}

TEST(SynthPresets, UnknownPresetKeyNamesThePresetFileAndLine) {
  const toml::table preset =
      toml::parse(std::string_view("[acc]\nacc_noise_sd_mg = 1.0\nacc_nosie_sd_mg = 2.0\n"), std::string_view("synth/presets/typo.toml"));
  cfg::Context ctx;
  ctx.origin = "user.toml";
  cfg::Section s(ctx, "synth.sensor.acc", nullptr, preset["acc"].as_table());
  (void)s.optional_range("acc_noise_sd_mg", cfg::Qty::acc, "doc", 0.0);
  try {
    s.finish();
    FAIL() << "a preset key nobody reads must be an error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("synth/presets/typo.toml:3: synth.sensor.acc.acc_nosie_sd_mg"), std::string::npos) << e.what();
  }
}

TEST(SynthPresets, UserKeyInAnotherUnitStillReadsThePresetKey) {
  // The preset's acc_noise_sd_mg is overridden, not unknown, when the user writes it in g.
  EXPECT_NO_THROW(
      (void)test::scenario_from("[source]\nscenario = \"limb_pitch\"\npreset = \"ideal\"\n[synth.sensor.acc]\nacc_noise_sd_g = 0.001\n"));
}

TEST(SynthPresets, ForScenarioOverridesApplyOnlyToTheirScenario) {
  const toml::table limb = preset_table("thesis_white", "limb_pitch");
  const toml::table daily = preset_table("thesis_white", "daily_activity");
  EXPECT_TRUE(limb["sensor"]["gyr"]["gyr_bias_rw_dps_rts"].is_number());
  EXPECT_FALSE(daily["sensor"]["gyr"]["gyr_bias_rw_dps_rts"].is_number());
  EXPECT_EQ(limb["sensor"]["gyr"]["gyr_noise_density_dps_rthz"].value<double>(),
            daily["sensor"]["gyr"]["gyr_noise_density_dps_rthz"].value<double>());
  EXPECT_FALSE(limb.contains("for_scenario"));
}

TEST(SynthPresets, UnknownPresetNameIsAConfigError) {
  EXPECT_THROW((void)preset_table("no_such_preset", "limb_pitch"), ConfigError);
  EXPECT_THROW((void)test::scenario_from("[source]\nscenario = \"limb_pitch\"\npreset = \"no_such_preset\"\n"), ConfigError);
}

}  // namespace
}  // namespace imubench::synth
