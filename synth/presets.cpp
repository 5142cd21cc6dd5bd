#include "synth/presets.hpp"

#include <algorithm>

#include "synth/synth.hpp"

namespace imubench::synth {

namespace {

std::string preset_path(const std::string& name) { return "synth/presets/" + name + ".toml"; }

const EmbeddedPreset* find_preset(const std::string& name) {
  for (std::size_t i = 0; i < kEmbeddedPresetCount; ++i)
    if (name == kEmbeddedPresets[i].name) return &kEmbeddedPresets[i];
  return nullptr;
}

/// Keys of `from` replace those of `into`; tables merge key by key.
void overlay(toml::table& into, const toml::table& from) {
  for (const auto& [k, v] : from) {
    toml::table* mine = into[k].as_table();
    if (const toml::table* t = v.as_table(); t && mine)
      overlay(*mine, *t);
    else
      into.insert_or_assign(k, v);
  }
}

toml::table resolve(const std::string& name, const std::string& scenario, int depth) {
  const EmbeddedPreset* p = find_preset(name);
  if (!p) throw ConfigError(preset_path(name) + ": no such preset");
  if (depth > 8) throw ConfigError(preset_path(name) + ": base: a cycle of presets");
  toml::table file;
  try {
    file = toml::parse(std::string_view(p->text), preset_path(name));
  } catch (const toml::parse_error& e) {
    throw ConfigError(preset_path(name) + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  toml::table out;
  if (const toml::node* base = file.get("base")) {
    if (!base->is_string()) throw ConfigError(preset_path(name) + ": base: expected a preset name");
    out = resolve(base->as_string()->get(), scenario, depth + 1);
  }
  for (const auto& [k, v] : file) {
    if (k == "base" || k == "for_scenario") continue;
    if (!v.is_table()) throw ConfigError(preset_path(name) + ": " + std::string(k.str()) + ": expected a table");
    toml::table one;
    one.insert_or_assign(k, v);
    overlay(out, one);
  }
  if (const toml::table* fs = file["for_scenario"].as_table())
    if (const toml::table* mine = (*fs)[scenario].as_table()) overlay(out, *mine);
  return out;
}

}  // namespace

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (std::size_t i = 0; i < kEmbeddedPresetCount; ++i) v.emplace_back(kEmbeddedPresets[i].name);
    std::sort(v.begin(), v.end());
    return v;
  }();
  return names;
}

toml::table preset_table(const std::string& name, const std::string& scenario) { return resolve(name, scenario, 0); }

}  // namespace imubench::synth
