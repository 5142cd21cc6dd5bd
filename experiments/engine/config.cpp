#include "experiments/engine/config.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <set>

#include "algorithms/registry.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/tuners.hpp"

namespace imubench::engine {

std::string where(const std::string& origin, const toml::node* node) {
  if (node != nullptr && node->source().begin.line > 0) return fmt::format("{}:{}: ", origin, node->source().begin.line);
  return origin + ": ";
}

namespace {

struct Ctx {
  std::string origin;
  [[noreturn]] void fail(const toml::node* n, const std::string& path, const std::string& msg) const {
    throw ConfigError(where(origin, n) + path + ": " + msg);
  }
  void only_keys(const toml::table& t, const std::string& path, std::initializer_list<const char*> allowed) const {
    for (const auto& [k, v] : t) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || k.str() == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(&v, path.empty() ? std::string(k.str()) : path + "." + std::string(k.str()), "unknown key (allowed: " + list + ")");
      }
    }
  }
  std::string str(const toml::table& t, const char* key, const std::string& path, std::optional<std::string> def) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) {
      if (!def) fail(&t, path + key, "required key is missing");
      return *def;
    }
    if (!n->is_string()) fail(n, path + key, "must be a string");
    return std::string(*n->value<std::string>());
  }
  std::int64_t integer(const toml::table& t, const char* key, const std::string& path, std::int64_t def, std::int64_t lo,
                       std::int64_t hi) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return def;
    if (!n->is_integer()) fail(n, path + key, "must be an integer");
    const std::int64_t v = *n->value<std::int64_t>();
    if (v < lo || v > hi) fail(n, path + key, fmt::format("= {} is out of range [{}, {}]", v, lo, hi));
    return v;
  }
  std::vector<std::string> strings(const toml::table& t, const char* key, const std::string& path) const {
    std::vector<std::string> out;
    const toml::node* n = t.get(key);
    if (n == nullptr) return out;
    const toml::array* a = n->as_array();
    if (a == nullptr) fail(n, path + key, "must be an array of strings");
    for (const auto& e : *a) {
      if (!e.is_string()) fail(&e, path + key, "must be an array of strings");
      out.emplace_back(*e.value<std::string>());
    }
    return out;
  }
};

ParamValue to_param(const Ctx& c, const toml::node& n, const std::string& path) {
  if (n.is_boolean()) return *n.value<bool>();
  if (n.is_integer()) return *n.value<std::int64_t>();
  if (n.is_floating_point()) return *n.value<double>();
  if (n.is_string()) return std::string(*n.value<std::string>());
  c.fail(&n, path, "must be a boolean, number or string");
}

double to_real(const Ctx& c, const toml::node& n, const std::string& path) {
  double x = 0.0;
  if (n.is_integer())
    x = static_cast<double>(*n.value<std::int64_t>());
  else if (n.is_floating_point())
    x = *n.value<double>();
  else
    c.fail(&n, path, "must be a number");
  if (!std::isfinite(x)) c.fail(&n, path, "must be a finite number");
  return x;
}

/// The number of points an axis asks for, refused above kMaxAxisPoints before any is made.
std::size_t checked_count(const Ctx& c, const toml::node& n, const std::string& path, double count) {
  if (!(count >= 1.0)) c.fail(&n, path, "gives no point");
  if (count > static_cast<double>(kMaxAxisPoints))
    c.fail(&n, path, fmt::format("asks for {:.0f} points; an axis has at most {}", count, kMaxAxisPoints));
  return static_cast<std::size_t>(count);
}

GridAxis parse_axis(const Ctx& c, const std::string& param, const toml::node& n, const std::string& path) {
  GridAxis axis{param, {}};
  if (const toml::array* a = n.as_array()) {  // shorthand: window = [2, 3, 4]
    checked_count(c, n, path, static_cast<double>(a->size()));
    for (const auto& e : *a) axis.values.push_back(to_param(c, e, path));
  } else if (const toml::table* t = n.as_table()) {
    c.only_keys(*t, path, {"values", "linspace", "logspace", "range"});
    if (t->size() != 1) c.fail(&n, path, "give exactly one of values, linspace, logspace, range");
    const auto first = t->begin();
    const std::string kind(first->first.str());
    const toml::node& v = first->second;
    const toml::array* a = v.as_array();
    if (a == nullptr) c.fail(&v, path + "." + kind, "must be an array");
    if (kind == "values") {
      checked_count(c, v, path + ".values", static_cast<double>(a->size()));
      for (const auto& e : *a) axis.values.push_back(to_param(c, e, path + ".values"));
    } else if (kind == "range") {  // [start, stop, step] inclusive, integers or reals
      if (a->size() != 3) c.fail(&v, path + ".range", "must be [start, stop, step]");
      const bool ints = (*a)[0].is_integer() && (*a)[1].is_integer() && (*a)[2].is_integer();
      const double s0 = to_real(c, (*a)[0], path + ".range"), s1 = to_real(c, (*a)[1], path + ".range"),
                   st = to_real(c, (*a)[2], path + ".range");
      if (!(st > 0) || s1 < s0) c.fail(&v, path + ".range", "needs start <= stop and step > 0");
      const std::size_t n_steps = checked_count(c, v, path + ".range", std::floor((s1 - s0) / st + 1e-9) + 1.0);
      for (std::size_t i = 0; i < n_steps; ++i) {
        const double x = s0 + st * static_cast<double>(i);
        if (ints) axis.values.push_back(static_cast<std::int64_t>(std::llround(x)));
        else axis.values.push_back(x);
      }
    } else {  // linspace / logspace: [a, b, n]
      if (a->size() != 3 || !(*a)[2].is_integer()) c.fail(&v, path + "." + kind, "must be [a, b, n] with integer n");
      const double lo = to_real(c, (*a)[0], path), hi = to_real(c, (*a)[1], path);
      const auto count =
          static_cast<std::int64_t>(checked_count(c, v, path + "." + kind, static_cast<double>(*(*a)[2].value<std::int64_t>())));
      for (std::int64_t i = 0; i < count; ++i) {
        const double f = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
        const double x = lo + (hi - lo) * f;
        axis.values.push_back(kind == "logspace" ? std::pow(10.0, x) : x);
      }
    }
  } else {
    c.fail(&n, path, "must be an array of values or a table {values|linspace|logspace|range}");
  }
  if (axis.values.empty()) c.fail(&n, path, "the grid axis is empty");
  return axis;
}

/// grid: one table (a cartesian product), or an array of tables whose products are concatenated
/// (e.g. the fsd hops, which depend on the window). Every grid point is validated as a whole
/// (parameters constrain each other, e.g. hop <= window); with skip_invalid = true the invalid
/// combinations are dropped instead of being an error.
void parse_grid(const Ctx& c, const toml::table& t, const std::string& path, std::size_t grid_stride, AlgorithmEntry& e) {
  std::vector<std::pair<const toml::table*, std::string>> subgrids;
  if (const toml::node* n = t.get("grid")) {
    if (const toml::array* ga = n->as_array()) {
      for (std::size_t k = 0; k < ga->size(); ++k) {
        const toml::table* gt = (*ga)[k].as_table();
        if (gt == nullptr) c.fail(&(*ga)[k], fmt::format("{}.grid[{}]", path, k), "must be a table");
        subgrids.emplace_back(gt, fmt::format("{}.grid[{}]", path, k));
      }
    } else if (const toml::table* gt = n->as_table()) {
      subgrids.emplace_back(gt, path + ".grid");
    } else {
      c.fail(n, path + ".grid", "must be a table or an array of tables");
    }
  }
  const toml::node* skip_node = t.get("skip_invalid");
  if (skip_node && !skip_node->is_boolean()) c.fail(skip_node, path + ".skip_invalid", "must be true or false");
  const bool skip = skip_node && *skip_node->value<bool>();
  std::string first_error;
  if (subgrids.empty()) subgrids.emplace_back(nullptr, path + ".params");
  double requested = 0.0;  // grid points over every sub-grid, counted before any is built
  for (const auto& [gt, gpath] : subgrids) {
    std::vector<GridAxis> axes;
    if (gt != nullptr)
      for (const auto& [k, v] : *gt) {
        GridAxis axis = parse_axis(c, std::string(k.str()), v, gpath + "." + std::string(k.str()));
        if (grid_stride > 1) {  // --quick: every k-th value of each axis, from the first
          std::vector<ParamValue> kept;
          for (std::size_t j = 0; j < axis.values.size(); j += grid_stride) kept.push_back(axis.values[j]);
          axis.values = std::move(kept);
        }
        axes.push_back(std::move(axis));
      }
    // The threshold axis varies fastest: a threshold-dependent detector then reuses its cached
    // spectra across consecutive grid points (study_detection.cpp).
    std::stable_partition(axes.begin(), axes.end(), [](const GridAxis& g) { return g.param != "threshold"; });
    double product = 1.0;
    for (const auto& ax : axes) product *= static_cast<double>(ax.values.size());
    requested += product;
    if (requested > static_cast<double>(kMaxGridPoints))
      c.fail(gt != nullptr ? static_cast<const toml::node*>(gt) : &t, gpath,
             fmt::format("asks for {:.0f} grid points; a row has at most {}", requested, kMaxGridPoints));
    const auto total = static_cast<std::size_t>(product);
    for (std::size_t i = 0; i < total; ++i) {
      ParamSet ps = e.fixed;
      std::size_t rest = i;
      for (std::size_t k = axes.size(); k-- > 0;) {
        ps[axes[k].param] = axes[k].values[rest % axes[k].values.size()];
        rest /= axes[k].values.size();
      }
      try {
        validate_params(e.name, ps);
        e.points.push_back(std::move(ps));
      } catch (const std::exception& ex) {
        if (!skip) c.fail(gt != nullptr ? static_cast<const toml::node*>(gt) : &t, gpath, ex.what());
        if (first_error.empty()) first_error = ex.what();
      }
    }
    // e.grid: the union of the axes (names and values), for the tables' parameter columns.
    for (auto& ax : axes) {
      auto it = std::find_if(e.grid.begin(), e.grid.end(), [&](const GridAxis& g) { return g.param == ax.param; });
      if (it == e.grid.end()) {
        e.grid.push_back(std::move(ax));
        continue;
      }
      for (const auto& v : ax.values)
        if (std::find(it->values.begin(), it->values.end(), v) == it->values.end()) it->values.push_back(v);
    }
  }
  if (e.points.empty()) c.fail(&t, path + ".grid", "no valid grid point (first error: " + first_error + ")");
}

/// tuner long_l, the thesis's second grid stage (docs/studies/orientation.md): tune = ["L", ...],
/// long_l = [lengths], long_l_steps grid steps either side of the anchor.
void parse_long_l(const Ctx& c, const toml::table& t, const std::string& path, AlgorithmEntry& e) {
  if (e.tuner != "long_l") {
    if (t.contains("long_l") || t.contains("long_l_steps")) c.fail(&t, path, "long_l and long_l_steps belong to tuner long_l");
    return;
  }
  if (e.tune.empty() || e.tune[0] != "L") c.fail(t.get("tune"), path + ".tune", "tuner long_l tunes the filter length L first");
  const toml::array* la = t.get("long_l") ? t.get("long_l")->as_array() : nullptr;
  if (la == nullptr || la->empty())
    c.fail(t.get("long_l") ? t.get("long_l") : &t, path + ".long_l", "tuner long_l needs a non-empty array of filter lengths");
  for (const auto& v : *la) {
    if (!v.is_integer() || *v.value<std::int64_t>() < 1) c.fail(&v, path + ".long_l", "must be an array of integers >= 1");
    e.long_l.push_back(static_cast<double>(*v.value<std::int64_t>()));
  }
  e.long_l_steps = static_cast<int>(c.integer(t, "long_l_steps", path + ".", 1, 0, 100));
}

/// tuner, tune and bounds: a continuous tuner moves numeric parameters within finite bounds (the
/// parameter's own range unless narrowed; an unconstrained tuner takes none).
void parse_tuning(const Ctx& c, const toml::table& t, const std::string& path, const AlgorithmInfo& info, AlgorithmEntry& e) {
  e.tuner = c.str(t, "tuner", path + ".", "grid");
  if (!is_tuner(e.tuner)) c.fail(t.get("tuner"), path + ".tuner", "unknown tuner '" + e.tuner + "' (known: " + tuner_names() + ")");
  e.tune = c.strings(t, "tune", path + ".");
  if (e.tuner != "grid" && e.tune.empty()) c.fail(&t, path + ".tune", "a continuous tuner needs the parameters to tune");
  e.max_evaluations = static_cast<int>(c.integer(t, "max_evaluations", path + ".", e.max_evaluations, 1, 1000000));
  if (const toml::node* x = t.get("xtol")) {
    e.xtol = to_real(c, *x, path + ".xtol");
    if (!(e.xtol > 0.0 && e.xtol < 1.0)) c.fail(x, path + ".xtol", "must be in (0, 1)");
  }
  if ((t.contains("max_evaluations") || t.contains("xtol")) && e.tuner == "grid")
    c.fail(&t, path, "max_evaluations and xtol need a continuous tuner (tuner = \"grid\")");
  parse_long_l(c, t, path, e);
  const toml::table* bt = t.get("bounds") ? t.get("bounds")->as_table() : nullptr;
  if (t.get("bounds") && bt == nullptr) c.fail(t.get("bounds"), path + ".bounds", "must be a table of [lo, hi]");
  if (bt != nullptr && tuner_is_unconstrained(e.tuner))
    c.fail(t.get("bounds"), path + ".bounds", "tuner " + e.tuner + " is unconstrained: it takes no bounds");
  for (const auto& p : e.tune) {
    const ParamSpec* spec = nullptr;
    for (const auto& s : info.params)
      if (s.name == p) spec = &s;
    if (spec == nullptr || (spec->type != ParamType::real && spec->type != ParamType::integer))
      c.fail(t.get("tune"), path + ".tune", "'" + p + "' is not a numeric parameter of " + e.name);
    double lo = spec->min, hi = spec->max;
    if (bt != nullptr) {
      if (const toml::node* b = bt->get(p)) {
        const toml::array* a = b->as_array();
        if (a == nullptr || a->size() != 2) c.fail(b, path + ".bounds." + p, "must be [lo, hi]");
        lo = to_real(c, (*a)[0], path + ".bounds." + p);
        hi = to_real(c, (*a)[1], path + ".bounds." + p);
        if (!(lo < hi) || lo < spec->min || hi > spec->max)
          c.fail(b, path + ".bounds." + p, fmt::format("must satisfy lo < hi inside [{}, {}]", spec->min, spec->max));
      }
    }
    if (!std::isfinite(lo) || !std::isfinite(hi)) c.fail(&t, path + ".bounds." + p, "a tuned parameter needs finite bounds");
    if (bt != nullptr && bt->get(p) != nullptr)  // both ends must be values the algorithm takes (e.g. kf's alpha > 0)
      for (const double x : {lo, hi}) {
        ParamSet ps = e.points.front();
        ps[p] = x;
        try {
          validate_params(e.name, ps);
        } catch (const std::exception& ex) {
          c.fail(bt->get(p), path + ".bounds." + p, ex.what());
        }
      }
    e.bounds.emplace_back(lo, hi);
  }
  if (bt != nullptr)
    for (const auto& [k, v] : *bt)
      if (std::find(e.tune.begin(), e.tune.end(), std::string(k.str())) == e.tune.end())
        c.fail(&v, path + ".bounds." + std::string(k.str()), "bounds for a parameter that is not tuned");
}

/// A source cell named by its label or index (an entry's `cells`, a table's `cell`).
std::size_t cell_index(const Ctx& c, const toml::node& x, const std::string& path, const std::vector<SourceCell>& cells) {
  if (x.is_integer()) {
    const auto i = *x.value<std::int64_t>();
    if (i < 0 || static_cast<std::size_t>(i) >= cells.size()) c.fail(&x, path, fmt::format("cell {} does not exist", i));
    return static_cast<std::size_t>(i);
  }
  if (!x.is_string()) c.fail(&x, path, "must be a source cell label or index");
  const std::string want(*x.value<std::string>());
  std::size_t i = 0;
  while (i < cells.size() && cells[i].label != want) ++i;
  if (i == cells.size()) c.fail(&x, path, "no source cell labelled '" + want + "'");
  return i;
}

AlgorithmEntry parse_algorithm(const Ctx& c, const toml::table& t, const std::string& path, const std::vector<SourceCell>& cells,
                               std::size_t grid_stride) {
  c.only_keys(t, path,
              {"name", "label", "key", "reference_key", "params", "grid", "skip_invalid", "tuner", "tune", "bounds", "start",
               "max_evaluations", "xtol", "long_l", "long_l_steps", "cells", "in_every_table"});
  AlgorithmEntry e;
  e.where = where(c.origin, &t);
  e.name = c.str(t, "name", path + ".", std::nullopt);
  const AlgorithmInfo* info = find_algorithm(e.name);
  if (info == nullptr) {
    std::string known;
    for (const auto& a : algorithms()) known += (known.empty() ? "" : ", ") + a.name;
    c.fail(t.get("name"), path + ".name", "unknown algorithm '" + e.name + "' (registered: " + known + ")");
  }
  e.label = c.str(t, "label", path + ".", e.name);
  e.key = c.strings(t, "key", path + ".");
  if (e.key.empty()) e.key = {e.label};
  e.reference_key = c.strings(t, "reference_key", path + ".");
  if (e.reference_key.empty()) e.reference_key = e.key;
  if (const toml::node* n = t.get("params")) {
    const toml::table* pt = n->as_table();
    if (pt == nullptr) c.fail(n, path + ".params", "must be a table");
    for (const auto& [k, v] : *pt) e.fixed[std::string(k.str())] = to_param(c, v, path + ".params." + std::string(k.str()));
  }
  parse_grid(c, t, path, grid_stride, e);
  parse_tuning(c, t, path, *info, e);
  if (const toml::node* n = t.get("cells")) {
    const toml::array* a = n->as_array();
    if (a == nullptr) c.fail(n, path + ".cells", "must be an array of cell labels or indices");
    for (const auto& x : *a) e.cells.push_back(cell_index(c, x, path + ".cells", cells));
  }
  if (const toml::node* n = t.get("in_every_table")) {
    if (!n->is_boolean()) c.fail(n, path + ".in_every_table", "must be true or false");
    e.in_every_table = *n->value<bool>();
  }
  return e;
}

/// `start = { P = "L.Q" }` of entry i: parameter P starts from tuned parameter Q of the earlier row
/// labelled L, read from that row's tuned optimum on the same work item (a P the row does not tune
/// keeps that value while it tunes the others). Earlier rows only, so run_item (which evaluates the
/// rows of an item in config order) always has the value and the result does not depend on threads
/// or shards.
void resolve_starts(const Ctx& c, const toml::table& t, const std::string& path, const toml::array& raw,
                    std::size_t i, std::size_t n_cells, std::vector<AlgorithmEntry>& rows) {
  const toml::node* sn = t.get("start");
  if (sn == nullptr) return;
  AlgorithmEntry& e = rows[i];
  const toml::table* st = sn->as_table();
  if (st == nullptr) c.fail(sn, path + ".start", "must be a table { PARAM = \"LABEL.PARAM\" }");
  if (e.tuner == "grid") c.fail(sn, path + ".start", "a start needs a continuous tuner (tuner = \"grid\")");
  auto label_of = [](const toml::node& n) {
    const toml::table* at = n.as_table();
    if (at == nullptr) return std::string();
    const auto l = at->get("label") ? at->get("label")->value<std::string>() : std::nullopt;
    const auto nm = at->get("name") ? at->get("name")->value<std::string>() : std::nullopt;
    return l ? *l : nm.value_or("");
  };
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  for (const auto& [k, v] : *st) {
    const std::string key(k.str()), kpath = path + ".start." + key;
    const auto pk = std::find(e.tune.begin(), e.tune.end(), key);
    const AlgorithmInfo* info = find_algorithm(e.name);
    const bool known = std::any_of(info->params.begin(), info->params.end(), [&](const ParamSpec& s) {
      return s.name == key && (s.type == ParamType::real || s.type == ParamType::integer);
    });
    if (pk == e.tune.end() && !known) c.fail(&v, kpath, "'" + key + "' is not a numeric parameter of " + e.name);
    const auto text = v.value<std::string>();
    const auto dot = text ? text->rfind('.') : std::string::npos;
    if (!v.is_string() || dot == std::string::npos || dot == 0 || dot + 1 == text->size())
      c.fail(&v, kpath, "must be \"LABEL.PARAM\" (a parameter of an earlier row's tuned optimum)");
    const std::string label = text->substr(0, dot), param = text->substr(dot + 1);
    std::vector<std::size_t> found;
    for (std::size_t j = 0; j < i; ++j)
      if (rows[j].label == label) found.push_back(j);
    if (found.empty()) {
      for (std::size_t j = i; j < raw.size(); ++j)
        if (label_of(raw[j]) == label)
          c.fail(&v, kpath, fmt::format("row '{}' is algorithm[{}], not before this one: a start comes from an earlier row", label, j));
      c.fail(&v, kpath, "no earlier [[algorithm]] labelled '" + label + "'");
    }
    if (found.size() > 1) c.fail(&v, kpath, "several earlier rows are labelled '" + label + "' (give them distinct labels)");
    const AlgorithmEntry& from = rows[found[0]];
    if (from.tuner == "grid") c.fail(&v, kpath, "row '" + label + "' has no continuous tuner (tuner = \"grid\"): it has no tuned optimum");
    const auto pq = std::find(from.tune.begin(), from.tune.end(), param);
    if (pq == from.tune.end())
      c.fail(&v, kpath, "'" + param + "' is not a tuned parameter of row '" + label + "' (tune = [" + join(from.tune) + "])");
    for (std::size_t cell = 0; cell < n_cells; ++cell) {
      const auto runs = [cell](const AlgorithmEntry& a) {
        return a.cells.empty() || std::find(a.cells.begin(), a.cells.end(), cell) != a.cells.end();
      };
      if (runs(e) && !runs(from)) c.fail(&v, kpath, fmt::format("row '{}' does not run on source cell {}, this row does", label, cell));
    }
    const bool tuned = pk != e.tune.end();
    e.start.push_back(TunedStart{key, tuned, tuned ? static_cast<std::size_t>(pk - e.tune.begin()) : 0, found[0],
                                 static_cast<std::size_t>(pq - from.tune.begin())});
  }
}

/// Sets a dotted key ("source.intensity", "synth.limb_pitch.high_amp_deg") inside the cell tables.
void set_dotted(const Ctx& c, SourceCell& cell, const std::string& key, const toml::node& value, const toml::node* at) {
  const auto dot = key.find('.');
  const std::string root = key.substr(0, dot);
  if (dot == std::string::npos || (root != "source" && root != "synth"))
    c.fail(at, "sweep.key", "'" + key + "' must start with source. or synth.");
  toml::table* t = root == "source" ? &cell.source : &cell.synth;
  std::string rest = key.substr(dot + 1);
  for (auto d = rest.find('.'); d != std::string::npos; d = rest.find('.')) {
    const std::string part = rest.substr(0, d);
    if (!t->contains(part)) t->insert(part, toml::table{});
    t = (*t)[part].as_table();
    if (t == nullptr) c.fail(at, "sweep.key", "'" + key + "' goes through a non-table value");
    rest = rest.substr(d + 1);
  }
  t->insert_or_assign(rest, value);
}

std::string value_text(const toml::node& n) {
  if (n.is_string()) return std::string(*n.value<std::string>());
  std::ostringstream ss;
  n.visit([&](const auto& x) { ss << x; });
  return ss.str();
}

void parse_header(const Ctx& c, const toml::table& root, ExperimentConfig& cfg) {
  cfg.name = c.str(root, "name", "", std::filesystem::path(c.origin).stem().string());
  cfg.study = c.str(root, "study", "", std::nullopt);
  if (cfg.study != "orientation" && cfg.study != "detection" && cfg.study != "calibration")
    c.fail(root.get("study"), "study", "must be orientation, detection or calibration");
  cfg.description = c.str(root, "description", "", "");
  cfg.needs = c.strings(root, "needs", "");
  cfg.needs_where = where(c.origin, root.get("needs"));
  for (const auto& n : cfg.needs)
    if (n.empty() || n == cfg.name || n.find_first_of("/\\.") != std::string::npos || std::count(cfg.needs.begin(), cfg.needs.end(), n) > 1)
      c.fail(root.get("needs"), "needs", "'" + n + "' must be the name of another config (no path), listed once");
  cfg.trials = static_cast<std::size_t>(c.integer(root, "trials", "", 1, 1, 1000000));
  cfg.master_seed = static_cast<std::uint64_t>(c.integer(root, "master_seed", "", 0, 0, INT64_MAX));
  cfg.metric_where = c.origin + ": ";
  if (const toml::node* mn = root.get("metric")) {  // metric = "name", or [metric] name = ..., options
    cfg.metric_where = where(c.origin, mn->is_table() && mn->as_table()->get("name") ? mn->as_table()->get("name") : mn);
    if (mn->is_string()) cfg.metric = std::string(*mn->value<std::string>());
    else if (const toml::table* mt = mn->as_table()) {
      cfg.metric_options = *mt;
      cfg.metric = c.str(*mt, "name", "metric.", "");
    } else c.fail(mn, "metric", "must be a metric name or a table");
  }
  cfg.split = c.str(root, "split", "", "none");
  if (cfg.split != "none" && cfg.split != "half" && cfg.split != "loo") c.fail(root.get("split"), "split", "must be none, half or loo");
}

void parse_source(const Ctx& c, const toml::table& root, ExperimentConfig& cfg) {
  const toml::table* source = root["source"].as_table();
  if (source == nullptr) c.fail(&root, "source", "required table is missing");
  cfg.source_where = where(c.origin, source);
  cfg.source_kind = c.str(*source, "kind", "source.", std::nullopt);
  if (cfg.source_kind == "dataset") {
    c.only_keys(*source, "source", {"kind", "dataset", "recordings"});
    cfg.dataset = c.str(*source, "dataset", "source.", std::nullopt);
    cfg.recordings = c.strings(*source, "recordings", "source.");
  } else if (cfg.source_kind != "synth") {
    c.fail(source->get("kind"), "source.kind", "must be synth or dataset");
  }
  const toml::table* synth = root["synth"].as_table();
  if (root.contains("synth") && synth == nullptr) c.fail(root.get("synth"), "synth", "must be a table");
  cfg.cells.push_back(SourceCell{"", *source, synth ? *synth : toml::table{}});
}

/// [quick]: validated always, applied with --quick; returns the grid stride.
std::size_t parse_quick(const Ctx& c, const toml::table& root, const LoadOptions& opt, ExperimentConfig& cfg) {
  std::size_t grid_stride = 1;
  if (const toml::node* qn = root.get("quick")) {
    const toml::table* q = qn->as_table();
    if (q == nullptr) c.fail(qn, "quick", "must be a table");
    c.only_keys(*q, "quick", {"trials", "grid_stride", "recordings"});
    // Validated with or without --quick, so a full run cannot hide a broken [quick].
    const auto trials = static_cast<std::size_t>(c.integer(*q, "trials", "quick.", static_cast<std::int64_t>(cfg.trials), 1, 1000000));
    const auto stride = static_cast<std::size_t>(c.integer(*q, "grid_stride", "quick.", 1, 1, 1000));
    const std::vector<std::string> recordings = c.strings(*q, "recordings", "quick.");
    if (!recordings.empty() && cfg.source_kind != "dataset")
      c.fail(q->get("recordings"), "quick.recordings", "only a dataset source has recordings");
    if (opt.quick) {
      cfg.trials = trials;
      grid_stride = stride;
      if (q->contains("recordings")) cfg.recordings = recordings;
    }
  }
  if (opt.trials) cfg.trials = *opt.trials;
  return grid_stride;
}

/// Calls f(table, "key[i]") for every table of the array of tables [[key]] (none when absent).
template <class F>
void for_each_table(const Ctx& c, const toml::table& root, const char* key, F f) {
  const toml::node* n = root.get(key);
  if (n == nullptr) return;
  const toml::array* a = n->as_array();
  if (a == nullptr) c.fail(n, key, fmt::format("must be an array of tables [[{}]]", key));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table* t = (*a)[i].as_table();
    const std::string path = fmt::format("{}[{}]", key, i);
    if (t == nullptr) c.fail(&(*a)[i], path, "must be a table");
    f(*t, path);
  }
}

/// Source cells: the cartesian product of [[sweep]] entries (first entry slowest).
void parse_sweeps(const Ctx& c, const toml::table& root, ExperimentConfig& cfg) {
  for_each_table(c, root, "sweep", [&](const toml::table& sweep, const std::string& path) {
    const toml::table* s = &sweep;
    c.only_keys(*s, path, {"key", "values", "labels"});
    const std::string key = c.str(*s, "key", path + ".", std::nullopt);
    const toml::array* vals = s->get("values") ? s->get("values")->as_array() : nullptr;
    if (vals == nullptr || vals->empty()) c.fail(s, path + ".values", "must be a non-empty array");
    // labels: the cells' names when a value is a table (e.g. one noise level of both triads).
    const std::vector<std::string> names = c.strings(*s, "labels", path + ".");
    if (!names.empty() && names.size() != vals->size()) c.fail(s->get("labels"), path + ".labels", "needs one label per value");
    if (static_cast<double>(cfg.cells.size()) * static_cast<double>(vals->size()) > static_cast<double>(kMaxCells))
      c.fail(s, path,
             fmt::format("the sweeps ask for {} source cells; a config has at most {}", cfg.cells.size() * vals->size(), kMaxCells));
    if (cfg.source_kind == "dataset")
      c.fail(s->get("key"), path + ".key",
             "a dataset source has no sweepable key (its recordings are the trials; list them in source.recordings)");
    std::vector<SourceCell> next;
    for (const auto& cell : cfg.cells)
      for (std::size_t vi = 0; vi < vals->size(); ++vi) {
        const toml::node& v = *vals->get(vi);
        SourceCell nc = cell;
        set_dotted(c, nc, key, v, s);
        const std::string leaf = key.substr(key.rfind('.') + 1);
        nc.label += (nc.label.empty() ? "" : ",") + (names.empty() ? leaf + "=" + value_text(v) : names[vi]);
        next.push_back(std::move(nc));
      }
    cfg.cells = std::move(next);
  });
}

void parse_algorithms(const Ctx& c, const toml::table& root, std::size_t grid_stride, ExperimentConfig& cfg) {
  const toml::node* an = root.get("algorithm");
  const toml::array* algos = an ? an->as_array() : nullptr;
  if (algos == nullptr || algos->empty()) c.fail(an ? an : &root, "algorithm", "at least one [[algorithm]] is required");
  std::set<std::string> labels;
  for (std::size_t i = 0; i < algos->size(); ++i) {
    const toml::table* t = (*algos)[i].as_table();
    const std::string path = fmt::format("algorithm[{}]", i);
    if (t == nullptr) c.fail(&(*algos)[i], path, "must be a table");
    AlgorithmEntry e = parse_algorithm(c, *t, path, cfg.cells, grid_stride);
    std::string k;
    for (const auto& s : e.key) k += s + "\x1f";
    if (!labels.insert(k).second) c.fail(t, path + ".label", "duplicate row '" + e.label + "' (give each entry its own label/key)");
    cfg.algorithms.push_back(std::move(e));
    resolve_starts(c, *t, path, *algos, i, cfg.cells.size(), cfg.algorithms);
  }
}

bool has_label(const ExperimentConfig& cfg, const std::string& label) {
  return std::any_of(cfg.algorithms.begin(), cfg.algorithms.end(), [&](const AlgorithmEntry& e) { return e.label == label; });
}

/// One [[table]]; `listed`: the dataset's recordings as the source lists them ([quick] may run
/// fewer: the table then shows those it has).
TableSpec parse_table(const Ctx& c, const toml::table& t, const std::string& path, const ExperimentConfig& cfg,
                      const std::vector<std::string>& listed) {
  c.only_keys(t, path,
              {"stem", "publish", "reference", "cell", "title", "footnote", "rows", "improvement", "best_variant", "metric", "recordings"});
  TableSpec ts;
  ts.stem = c.str(t, "stem", path + ".", std::nullopt);
  ts.publish = c.str(t, "publish", path + ".", "beyond");
  if (ts.publish != "thesis" && ts.publish != "real" && ts.publish != "beyond")
    c.fail(t.get("publish"), path + ".publish", "must be thesis, real or beyond");
  ts.reference = c.str(t, "reference", path + ".", "");
  ts.reference_where = where(c.origin, t.get("reference")) + path + ".reference";
  // A stem names a file of the run's tables/ folder: a plain name, never a path.
  if (ts.stem.empty() ||
      ts.stem.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") != std::string::npos ||
      ts.stem.front() == '.')
    c.fail(t.get("stem"), path + ".stem", "'" + ts.stem + "' must be a plain file name (letters, digits, _ - .), not a path");
  if (ts.reference.find_first_of("/\\") != std::string::npos || ts.reference.rfind("..", 0) == 0)
    c.fail(t.get("reference"), path + ".reference", "'" + ts.reference + "' must be the stem of a reference table, not a path");
  ts.title = c.str(t, "title", path + ".", ts.stem);
  ts.footnote = c.str(t, "footnote", path + ".", "");
  ts.rows = c.strings(t, "rows", path + ".");
  ts.metric = c.str(t, "metric", path + ".", "");
  ts.recordings = c.strings(t, "recordings", path + ".");
  if (!ts.recordings.empty() && cfg.source_kind != "dataset")
    c.fail(t.get("recordings"), path + ".recordings", "needs a dataset source (it names recordings of the run)");
  for (const auto& r : ts.recordings)
    if (!listed.empty() && std::find(listed.begin(), listed.end(), r) == listed.end())
      c.fail(t.get("recordings"), path + ".recordings", "'" + r + "' is not among source.recordings");
  if (const toml::node* bn = t.get("best_variant")) {
    if (!bn->is_boolean()) c.fail(bn, path + ".best_variant", "must be true or false");
    ts.best_variant = *bn->value<bool>();
  }
  for (const auto& r : ts.rows)
    if (!has_label(cfg, r)) c.fail(t.get("rows"), path + ".rows", "no [[algorithm]] labelled '" + r + "'");
  if (const toml::node* in = t.get("improvement")) {
    const toml::array* a = in->as_array();
    if (a == nullptr) c.fail(in, path + ".improvement", "must be an array of [row, baseline] label pairs");
    for (const auto& x : *a) {
      const toml::array* pair = x.as_array();
      if (pair == nullptr || pair->size() != 2 || !(*pair)[0].is_string() || !(*pair)[1].is_string())
        c.fail(&x, path + ".improvement", "each entry must be [row, baseline] (two labels)");
      const std::string row(*(*pair)[0].value<std::string>()), base(*(*pair)[1].value<std::string>());
      for (const auto& l : {row, base})
        if (!has_label(cfg, l)) c.fail(&x, path + ".improvement", "no [[algorithm]] labelled '" + l + "'");
      if (row == base) c.fail(&x, path + ".improvement", "a row cannot be its own baseline ('" + row + "')");
      ts.improvement.emplace_back(row, base);
    }
  }
  if (const toml::node* cn = t.get("cell")) ts.cell = cell_index(c, *cn, path + ".cell", cfg.cells);
  return ts;
}

void parse_tables(const Ctx& c, const toml::table& root, ExperimentConfig& cfg) {
  const toml::table* source = root["source"].as_table();
  const std::vector<std::string> listed =
      cfg.source_kind == "dataset" ? c.strings(*source, "recordings", "source.") : std::vector<std::string>{};
  for_each_table(c, root, "table",
                 [&](const toml::table& t, const std::string& path) { cfg.tables.push_back(parse_table(c, t, path, cfg, listed)); });
  for (const auto& e : cfg.algorithms)  // a table that lists its rows shows an added row after them
    if (e.in_every_table)
      for (auto& ts : cfg.tables)
        if (!ts.rows.empty() && std::find(ts.rows.begin(), ts.rows.end(), e.label) == ts.rows.end()) ts.rows.push_back(e.label);
}

}  // namespace

ExperimentConfig parse_config(const std::string& text, const std::string& origin, const LoadOptions& opt) {
  Ctx c{origin};
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}: TOML syntax error: {}", origin, e.source().begin.line, e.description()));
  }
  c.only_keys(root, "",
              {"name", "study", "description", "needs", "trials", "master_seed", "metric", "split", "source", "synth", "sweep", "algorithm",
               "table", "quick"});
  ExperimentConfig cfg;
  cfg.path = origin;
  cfg.text = text;
  cfg.quick = opt.quick;
  parse_header(c, root, cfg);
  parse_source(c, root, cfg);
  const std::size_t grid_stride = parse_quick(c, root, opt, cfg);
  parse_sweeps(c, root, cfg);
  if (static_cast<double>(cfg.cells.size()) * static_cast<double>(cfg.trials) > static_cast<double>(kMaxWorkItems))
    c.fail(root.get("trials"), "trials",
           fmt::format("{} source cells x {} trials is more than {} work items", cfg.cells.size(), cfg.trials, kMaxWorkItems));
  parse_algorithms(c, root, grid_stride, cfg);
  parse_tables(c, root, cfg);
  return cfg;
}

std::vector<std::string> dependency_order(const std::vector<std::string>& paths) {
  struct Node {
    std::string path, name;
    std::vector<std::string> needs;
  };
  std::vector<Node> nodes;
  for (const auto& p : paths) {
    toml::table t;
    try {
      t = toml::parse(read_file(p), p);
    } catch (const toml::parse_error& e) {
      throw ConfigError(fmt::format("{}:{}: TOML syntax error: {}", p, e.source().begin.line, e.description()));
    } catch (const std::exception& e) {
      throw ConfigError(e.what());
    }
    const Ctx c{p};
    nodes.push_back({p, c.str(t, "name", "", std::filesystem::path(p).stem().string()), c.strings(t, "needs", "")});
  }
  std::vector<std::string> out;
  std::vector<bool> done(nodes.size(), false);
  auto ready = [&](const Node& n) {
    for (const auto& need : n.needs)
      for (std::size_t j = 0; j < nodes.size(); ++j)
        if (!done[j] && nodes[j].name == need) return false;
    return true;
  };
  while (out.size() < nodes.size()) {
    bool progressed = false;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (!done[i] && ready(nodes[i])) {
        done[i] = progressed = true;
        out.push_back(nodes[i].path);
        break;  // restart from the first: input order among the ready ones
      }
    if (!progressed) {
      std::string cycle;
      for (std::size_t i = 0; i < nodes.size(); ++i)
        if (!done[i]) cycle += (cycle.empty() ? "" : ", ") + nodes[i].name;
      throw ConfigError("needs: the configs " + cycle + " need each other in a cycle");
    }
  }
  return out;
}

ExperimentConfig load_config(const std::string& path, const LoadOptions& options) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::exception& e) {
    throw ConfigError(e.what());
  }
  return parse_config(text, path, options);
}

}  // namespace imubench::engine
