// Device and scenario presets (docs/synth.md, "Presets"): data files synth/presets/NAME.toml,
// embedded in the library at build time (synth/embed_presets.cmake). A preset holds the tables
// `sensor.<triad>` and `temperature`, optionally scenario tables (`limb_pitch`, `daily_activity`,
// ...) and `for_scenario.<scenario>` overrides applied only to that scenario; `base = "NAME"`
// starts from another preset. The user's [synth.*] keys override the preset's.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace imubench::synth {

/// One embedded preset file (generated synth_presets.cpp).
struct EmbeddedPreset {
  const char* name;
  const char* text;
};
extern const EmbeddedPreset kEmbeddedPresets[];
extern const std::size_t kEmbeddedPresetCount;

/// Every preset name, sorted.
const std::vector<std::string>& preset_names();

/// The preset's tables for `scenario`, its base's first, then its own, then its `for_scenario`
/// overrides. Throws ConfigError naming the preset file for an unknown name, a bad file or a cycle.
toml::table preset_table(const std::string& name, const std::string& scenario);

}  // namespace imubench::synth
