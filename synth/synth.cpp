// Placeholder while the synthesizer is being written (issue 3): throws, so nothing silently uses it.
#include "synth/synth.hpp"

namespace imubench::synth {

struct Scenario::Impl {};
Scenario::Scenario(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
Scenario Scenario::from_toml(const toml::table&, const toml::table*, const std::string& origin) {
  throw ConfigError(origin + ": the synthesizer is not built yet");
}
SynthResult Scenario::generate(std::uint64_t, std::uint64_t) const { throw ConfigError("synthesizer not built"); }
const std::string& Scenario::name() const { static const std::string n; return n; }
double Scenario::fs_hz() const { return 0.0; }
toml::table Scenario::resolved() const { return {}; }
std::vector<KeyDoc> list_keys() { return {}; }

}  // namespace imubench::synth
