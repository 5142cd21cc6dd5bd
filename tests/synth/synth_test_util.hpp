// Helpers for the synthesizer property tests: build a Scenario from TOML text.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "synth/synth.hpp"

namespace imubench::synth::test {

/// `text` holds a [source] table and optional [synth.*] tables.
inline Scenario scenario_from(const std::string& text) {
  const toml::table t = toml::parse(std::string_view(text), std::string_view("test.toml"));
  const toml::table* synth = t["synth"].as_table();
  return Scenario::from_toml(*t["source"].as_table(), synth, "test.toml");
}

}  // namespace imubench::synth::test
