#include "synth/config.hpp"

#include <charconv>
#include <cmath>
#include <numbers>

namespace imubench::synth::cfg {

namespace {

struct UnitDef {
  const char* name;
  double to_si;
};

std::vector<UnitDef> units_of(Qty q) {
  constexpr double g0 = 9.80665;
  switch (q) {
    case Qty::none: return {{"", 1.0}};
    case Qty::acc: return {{"m_s2", 1.0}, {"mg", g0 * 1e-3}, {"g", g0}};
    case Qty::rate: return {{"dps", std::numbers::pi / 180.0}, {"rad_s", 1.0}};
    case Qty::field: return {{"ut", 1.0}, {"gauss", 100.0}};
    case Qty::angle: return {{"deg", std::numbers::pi / 180.0}, {"rad", 1.0}};
    case Qty::time: return {{"s", 1.0}};
    case Qty::freq: return {{"hz", 1.0}};
    case Qty::temp: return {{"c", 1.0}};
    case Qty::length: return {{"m", 1.0}};
    case Qty::ang_acc:
      return {{"dps2", std::numbers::pi / 180.0}, {"rad_s2", 1.0}};
  }
  return {{"", 1.0}};
}

bool ends_with(std::string_view s, std::string_view t) {
  return s.size() >= t.size() && s.substr(s.size() - t.size()) == t;
}

/// Splits a canonical key into its stem and canonical unit factor.
std::string stem_of(std::string_view canonical, Qty q, std::string_view trailer, double* canon_factor) {
  std::string_view s = canonical;
  if (!trailer.empty() && ends_with(s, trailer)) s.remove_suffix(trailer.size());
  if (q == Qty::none) {
    if (canon_factor) *canon_factor = 1.0;
    return std::string(s);
  }
  for (const auto& u : units_of(q)) {
    const std::string suffix = std::string("_") + u.name;
    if (ends_with(s, suffix)) {
      if (canon_factor) *canon_factor = u.to_si;
      return std::string(s.substr(0, s.size() - suffix.size()));
    }
  }
  if (canon_factor) *canon_factor = 1.0;
  return std::string(s);  // programming error in a key spec; tests list every key
}

toml::table& table_at(toml::table& root, const std::string& path) {
  toml::table* t = &root;
  std::size_t pos = 0;
  while (pos <= path.size()) {
    const std::size_t dot = path.find('.', pos);
    const std::string part = path.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    if (!part.empty()) {
      auto* sub = (*t)[part].as_table();
      if (!sub) {
        t->insert_or_assign(part, toml::table{});
        sub = (*t)[part].as_table();
      }
      t = sub;
    }
    if (dot == std::string::npos) break;
    pos = dot + 1;
  }
  return *t;
}

}  // namespace

std::string fmt_number(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

Section::Section(Context& ctx, std::string path, const toml::table* user, const toml::table* preset)
    : ctx_(ctx), path_(std::move(path)), user_(user), preset_(preset) {}

void Section::fail(const toml::node* where, std::string_view key, const std::string& msg) const {
  std::string s = ctx_.origin;
  if (where && where->source().begin.line > 0) s += ":" + std::to_string(where->source().begin.line);
  s += ": " + path_;
  if (!key.empty()) s += "." + std::string(key);
  s += ": " + msg;
  throw ConfigError(s);
}

Section::Found Section::find(std::string_view canonical, Qty q, std::string_view trailer) const {
  const std::string stem = stem_of(canonical, q, trailer, nullptr);
  Found found;
  auto scan = [&](const toml::table* t, bool user) {
    if (!t) return;
    for (const auto& u : units_of(q)) {
      const std::string key = q == Qty::none ? stem + std::string(trailer) : stem + "_" + u.name + std::string(trailer);
      if (!user && masked_preset_.count(key)) continue;
      if (const toml::node* n = t->get(key)) {
        if (!user) preset_seen_.insert(key);
        if (found.node && user)
          fail(n, key, "set twice with different unit suffixes (" + found.key + " and " + key + "): use one spelling");
        if (!found.node) found = Found{n, key, u.to_si, user};
      }
    }
  };
  scan(user_, true);
  scan(preset_, false);  // also when the user's key wins: the preset's key was read, not unknown
  return found;
}

bool Section::has(std::string_view canonical, Qty q, std::string_view trailer) const {
  return find(canonical, q, trailer).node != nullptr;
}

void Section::exclusive(std::initializer_list<std::pair<std::string_view, Qty>> keys, std::string_view trailer_first,
                        std::string_view trailer_second) {
  int n_user = 0;
  std::string first;
  const toml::node* where = nullptr;
  int i = 0;
  for (const auto& [k, q] : keys) {
    const std::string_view tr = i++ == 0 ? trailer_first : trailer_second;
    const std::string stem = stem_of(k, q, tr, nullptr);
    for (const auto& u : units_of(q)) {
      const std::string key = q == Qty::none ? stem + std::string(tr) : stem + "_" + u.name + std::string(tr);
      if (user_ && user_->get(key)) {
        ++n_user;
        if (n_user > 1) fail(user_->get(key), key, "conflicts with " + first + ": set only one of them");
        first = key;
        where = user_->get(key);
      }
    }
  }
  (void)where;
  if (n_user == 0) return;
  i = 0;
  for (const auto& [k, q] : keys) {
    const std::string_view tr = i++ == 0 ? trailer_first : trailer_second;
    const std::string stem = stem_of(k, q, tr, nullptr);
    for (const auto& u : units_of(q))
      masked_preset_.insert(q == Qty::none ? stem + std::string(tr) : stem + "_" + u.name + std::string(tr));
  }
}

void Section::record(const std::string& key, const toml::node* value_node, const std::string& default_text,
                     std::string_view doc) {
  used_.insert(key);
  if (ctx_.docs) ctx_.docs->push_back(KeyDoc{path_ + "." + key, default_text, std::string(doc)});
  toml::table& t = table_at(ctx_.resolved, path_);
  if (value_node) {
    value_node->visit([&](const auto& v) { t.insert_or_assign(key, v); });
  }
}

double Section::as_number(const Found& f) const {
  if (f.node->is_integer()) return double(f.node->as_integer()->get());
  if (f.node->is_floating_point()) return f.node->as_floating_point()->get();
  fail(f.node, f.key, "expected a number");
}

namespace {
toml::array range_array(Range r, double canon) {
  toml::array a;
  a.push_back(r.lo / canon);
  a.push_back(r.hi / canon);
  return a;
}
std::string range_text(Range r, double canon) {
  if (r.fixed()) return fmt_number(r.lo / canon);
  std::string s(1, '[');
  s += fmt_number(r.lo / canon);
  s += ", ";
  s += fmt_number(r.hi / canon);
  s += ']';
  return s;
}
}  // namespace

Range Section::range(std::string_view canonical, Qty q, Range def, std::string_view doc, double min, double max,
                     std::string_view trailer) {
  double canon = 1.0;
  stem_of(canonical, q, trailer, &canon);
  const Found f = find(canonical, q, trailer);
  Range r = def;
  if (f.node) {
    if (const toml::array* a = f.node->as_array()) {
      if (a->size() != 2) fail(f.node, f.key, "expected a number or a range [lo, hi]");
      Found e0{a->get(0), f.key, f.factor, f.from_user}, e1{a->get(1), f.key, f.factor, f.from_user};
      r = {as_number(e0) * f.factor, as_number(e1) * f.factor};
      if (!(r.lo <= r.hi)) fail(f.node, f.key, "range [lo, hi] needs lo <= hi");
    } else {
      const double v = as_number(f) * f.factor;
      r = {v, v};
    }
    if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) fail(f.node, f.key, "must be finite");
    if (r.lo < min || r.hi > max)
      fail(f.node, f.key,
           "out of range [" + fmt_number(min / f.factor) + ", " + fmt_number(max / f.factor) + "]");
    used_.insert(f.key);
    if (ctx_.docs) ctx_.docs->push_back(KeyDoc{path_ + "." + std::string(canonical), range_text(def, canon), std::string(doc)});
    table_at(ctx_.resolved, path_);
    f.node->visit([&](const auto& v) { table_at(ctx_.resolved, path_).insert_or_assign(f.key, v); });
  } else {
    used_.insert(std::string(canonical));
    if (ctx_.docs) ctx_.docs->push_back(KeyDoc{path_ + "." + std::string(canonical), range_text(def, canon), std::string(doc)});
    toml::table& t = table_at(ctx_.resolved, path_);
    if (def.fixed())
      t.insert_or_assign(std::string(canonical), def.lo / canon);
    else
      t.insert_or_assign(std::string(canonical), range_array(def, canon));
  }
  return r;
}

double Section::number(std::string_view canonical, Qty q, double def, std::string_view doc, double min, double max,
                       std::string_view trailer) {
  const Found f = find(canonical, q, trailer);
  if (f.node && f.node->is_array()) fail(f.node, f.key, "expected a number, not a range");
  return range(canonical, q, Range{def, def}, doc, min, max, trailer).lo;
}

std::optional<Range> Section::optional_range(std::string_view canonical, Qty q, std::string_view doc, double min,
                                             double max, std::string_view trailer) {
  const Found f = find(canonical, q, trailer);
  if (!f.node) {
    if (ctx_.docs) ctx_.docs->push_back(KeyDoc{path_ + "." + std::string(canonical), "unset", std::string(doc)});
    used_.insert(std::string(canonical));
    return std::nullopt;
  }
  return range(canonical, q, Range{}, doc, min, max, trailer);
}

Vec3 Section::vec3(std::string_view canonical, Qty q, const Vec3& def, std::string_view doc, bool inverse,
                   std::string_view trailer) {
  double canon = 1.0;
  stem_of(canonical, q, trailer, &canon);
  auto conv = [&](double v, double factor) { return inverse ? v / factor : v * factor; };
  auto back = [&](double v) { return inverse ? v * canon : v / canon; };
  const Found f = find(canonical, q, trailer);
  const std::string def_text =
      def.x() == def.y() && def.y() == def.z()
          ? fmt_number(back(def.x()))
          : std::string("[") + fmt_number(back(def.x())) + ", " + fmt_number(back(def.y())) + ", " + fmt_number(back(def.z())) + "]";
  if (ctx_.docs) ctx_.docs->push_back(KeyDoc{path_ + "." + std::string(canonical), def_text, std::string(doc)});
  if (!f.node) {
    used_.insert(std::string(canonical));
    toml::array a{back(def.x()), back(def.y()), back(def.z())};
    table_at(ctx_.resolved, path_).insert_or_assign(std::string(canonical), a);
    return def;
  }
  Vec3 v;
  if (const toml::array* a = f.node->as_array()) {
    if (a->size() != 3) fail(f.node, f.key, "expected a number or a 3-vector [x, y, z]");
    for (int i = 0; i < 3; ++i) v[i] = conv(as_number(Found{a->get(std::size_t(i)), f.key, f.factor, f.from_user}), f.factor);
  } else {
    v.setConstant(conv(as_number(f), f.factor));
  }
  if (!v.allFinite()) fail(f.node, f.key, "must be finite");
  used_.insert(f.key);
  f.node->visit([&](const auto& x) { table_at(ctx_.resolved, path_).insert_or_assign(f.key, x); });
  return v;
}

long Section::integer(std::string_view key, long def, long min, long max, std::string_view doc) {
  const Found f = find(key, Qty::none, {});
  long v = def;
  if (f.node) {
    if (!f.node->is_integer()) fail(f.node, f.key, "expected an integer");
    v = long(f.node->as_integer()->get());
    if (v < min || v > max) fail(f.node, f.key, "out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  used_.insert(std::string(key));
  if (ctx_.docs) ctx_.docs->push_back(KeyDoc{path_ + "." + std::string(key), std::to_string(def), std::string(doc)});
  table_at(ctx_.resolved, path_).insert_or_assign(std::string(key), std::int64_t(v));
  return v;
}

bool Section::boolean(std::string_view key, bool def, std::string_view doc) {
  const Found f = find(key, Qty::none, {});
  bool v = def;
  if (f.node) {
    if (!f.node->is_boolean()) fail(f.node, f.key, "expected true or false");
    v = f.node->as_boolean()->get();
  }
  used_.insert(std::string(key));
  if (ctx_.docs) ctx_.docs->push_back(KeyDoc{path_ + "." + std::string(key), def ? "true" : "false", std::string(doc)});
  table_at(ctx_.resolved, path_).insert_or_assign(std::string(key), v);
  return v;
}

std::string Section::choice(std::string_view key, std::string_view def, std::initializer_list<const char*> options,
                            std::string_view doc) {
  return choice(key, def, std::vector<std::string>(options.begin(), options.end()), doc);
}

std::string Section::choice(std::string_view key, std::string_view def, const std::vector<std::string>& options, std::string_view doc) {
  const Found f = find(key, Qty::none, {});
  std::string v(def);
  std::string opts;
  for (const std::string& o : options) opts += (opts.empty() ? "" : " | ") + std::string("\"") + o + "\"";
  if (f.node) {
    if (!f.node->is_string()) fail(f.node, f.key, "expected a string: " + opts);
    v = f.node->as_string()->get();
    bool ok = false;
    for (const std::string& o : options) ok = ok || v == o;
    if (!ok) fail(f.node, f.key, "unknown value \"" + v + "\": expected " + opts);
  }
  used_.insert(std::string(key));
  if (ctx_.docs)
    ctx_.docs->push_back(KeyDoc{path_ + "." + std::string(key), std::string("\"").append(def).append("\""), std::string(doc) + " (" + opts + ")"});
  table_at(ctx_.resolved, path_).insert_or_assign(std::string(key), v);
  return v;
}

const toml::node* Section::raw(std::string_view key, std::string_view default_text, std::string_view doc) {
  const Found f = find(key, Qty::none, {});
  used_.insert(std::string(key));
  if (ctx_.docs) ctx_.docs->push_back(KeyDoc{path_ + "." + std::string(key), std::string(default_text), std::string(doc)});
  if (f.node) f.node->visit([&](const auto& x) { table_at(ctx_.resolved, path_).insert_or_assign(f.key, x); });
  return f.node;
}

void Section::finish(std::initializer_list<const char*> foreign_prefixes) {
  if (preset_)
    for (const auto& [k, node] : *preset_) {
      const std::string key(k.str());
      if (preset_seen_.count(key) || masked_preset_.count(key)) continue;
      const auto& where = node.source();
      throw ConfigError((where.path ? *where.path : std::string("preset")) + ":" + std::to_string(where.begin.line) + ": " + path_ + "." +
                        key + ": unknown key in the preset (see `imubench list synth`)");
    }
  if (!user_) return;
  for (const auto& [k, node] : *user_) {
    const std::string key(k.str());
    if (used_.count(key)) continue;
    for (const char* p : foreign_prefixes)
      if (key.rfind(std::string(p) + "_", 0) == 0)
        fail(&node, key, std::string("belongs to [synth.sensor.") + p + "], not [" + path_ + "]");
    fail(&node, key, "unknown key (see `imubench list synth`)");
  }
}

}  // namespace imubench::synth::cfg
