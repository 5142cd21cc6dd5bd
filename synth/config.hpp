// Reading and validating the synthesizer's TOML keys (docs/synth.md#configuration): every constant
// is a key with a unit suffix and a default; unknown keys, wrong types and out-of-range values are
// errors naming "ORIGIN:LINE: key.path". The same reading code runs in documentation mode for
// `imubench list synth`, so the key list cannot drift from what is parsed.
#pragma once

#include <limits>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "algorithms/core/types.hpp"
#include "synth/synth.hpp"

namespace imubench::synth::cfg {

/// A per-trial uniform draw [lo, hi]; a scalar is lo == hi.
struct Range {
  double lo = 0.0, hi = 0.0;
  bool fixed() const { return lo == hi; }
};

enum class Qty { none, acc, rate, field, angle, time, freq, temp, length, ang_acc };

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// State shared by every section of one parse: origin, the resolved table, the doc list.
struct Context {
  std::string origin;
  std::vector<KeyDoc>* docs = nullptr;  ///< documentation mode when set
  toml::table resolved;
};

class Section {
 public:
  /// `path` e.g. "synth.sensor.acc"; `user` may be null; `preset` (lower priority) may be null.
  Section(Context& ctx, std::string path, const toml::table* user, const toml::table* preset = nullptr);

  /// `canonical` is the key as documented ("walk_acc_v_g"); `trailer` the part after the unit
  /// ("_rthz", "_per_c"); values come back in SI. min/max bound the SI value.
  Range range(std::string_view canonical, Qty q, Range def, std::string_view doc, double min = -kInf,
              double max = kInf, std::string_view trailer = {});
  double number(std::string_view canonical, Qty q, double def, std::string_view doc, double min = -kInf,
                double max = kInf, std::string_view trailer = {});
  std::optional<Range> optional_range(std::string_view canonical, Qty q, std::string_view doc, double min = -kInf,
                                      double max = kInf, std::string_view trailer = {});
  /// A scalar (broadcast) or a 3-array; `inverse` for "counts per unit" keys.
  Vec3 vec3(std::string_view canonical, Qty q, const Vec3& def, std::string_view doc, bool inverse = false,
            std::string_view trailer = {});
  bool has(std::string_view canonical, Qty q, std::string_view trailer = {}) const;
  long integer(std::string_view key, long def, long min, long max, std::string_view doc);
  bool boolean(std::string_view key, bool def, std::string_view doc);
  std::string choice(std::string_view key, std::string_view def, std::initializer_list<const char*> options,
                     std::string_view doc);
  std::string choice(std::string_view key, std::string_view def, const std::vector<std::string>& options, std::string_view doc);
  /// A raw node the caller parses itself (arrays of tables, weight tables); records the doc.
  const toml::node* raw(std::string_view key, std::string_view default_text, std::string_view doc);
  /// Keys of which the user may set at most one; if the user sets one, the preset's are ignored.
  void exclusive(std::initializer_list<std::pair<std::string_view, Qty>> keys, std::string_view trailer_first = {},
                 std::string_view trailer_second = {});

  /// Unknown keys of the user table are errors; `foreign_prefixes` name other triads. So are keys
  /// of the preset's table that no reader asked for (a typo in a preset file names that file).
  void finish(std::initializer_list<const char*> foreign_prefixes = {});

  [[noreturn]] void fail(const toml::node* where, std::string_view key, const std::string& msg) const;
  const std::string& path() const { return path_; }
  bool doc_mode() const { return ctx_.docs != nullptr; }

 private:
  struct Found {
    const toml::node* node = nullptr;
    std::string key;
    double factor = 1.0;  ///< unit -> SI
    bool from_user = false;
  };
  Found find(std::string_view canonical, Qty q, std::string_view trailer) const;
  void record(const std::string& key, const toml::node* value_node, const std::string& default_text,
              std::string_view doc);
  double as_number(const Found& f) const;

  Context& ctx_;
  std::string path_;
  const toml::table* user_;
  const toml::table* preset_;
  std::set<std::string> used_;
  std::set<std::string> masked_preset_;
  mutable std::set<std::string> preset_seen_;  ///< preset keys some reader looked up
};

/// Formats a number the way the resolved table writes it.
std::string fmt_number(double v);

}  // namespace imubench::synth::cfg
