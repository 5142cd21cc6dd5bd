// Device presets of spec-synth §4.5 (tables `sensor.<triad>` and `temperature`).
#pragma once

#include <string>

#include <toml++/toml.h>

namespace imubench::synth {

/// The preset's key table (empty for an unknown name; the caller validates the name).
toml::table preset_table(const std::string& name, const std::string& scenario);

}  // namespace imubench::synth
