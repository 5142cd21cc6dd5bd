// Algorithm parameters: a typed Params struct per algorithm (in-class defaults, a doc comment per
// field) bound to names by a ParamTable, so the registry can list, validate and parse them.
//
//   struct Params { int window = 10;  ///< samples, >= 2
//                   double threshold = 0.01; };
//   static const ParamTable<Params>& param_table() {
//     static const ParamTable<Params> t{
//         integer("window", &Params::window, 2, 100000, "samples", "moving-window length W"),
//         real("threshold", &Params::threshold, 0.0, 1e9, "g^2", "decision threshold")};
//     return t; }
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace imubench {

using ParamValue = std::variant<bool, std::int64_t, double, std::string>;
/// Name -> value (ordered, so every listing and hash is deterministic).
using ParamSet = std::map<std::string, ParamValue>;

std::string param_value_str(const ParamValue& v);
/// Parses "k=v" text from the command line: true/false, integers, reals, else a string.
ParamValue parse_param_text(const std::string& text);

/// Error naming the parameter; the engine prefixes the config key path.
struct ParamError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

enum class ParamType { boolean, integer, real, choice };

/// Description of one parameter (for `imubench list`, validation and grids).
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::real;
  ParamValue default_value;
  double min = -INFINITY, max = INFINITY;  ///< inclusive range (integer, real)
  std::vector<std::string> choices;        ///< choice only
  std::string unit;                        ///< "samples", "dps", "g", "", ...
  std::string doc;                         ///< meaning and reference
};

template <class P>
class ParamTable {
 public:
  struct Field {
    ParamSpec spec;
    std::function<void(P&, const ParamValue&)> set;
    std::function<ParamValue(const P&)> get;
  };

  ParamTable(std::initializer_list<Field> fields) : fields_(fields) {
    const P defaults{};
    for (auto& f : fields_) f.spec.default_value = f.get(defaults);
  }

  std::vector<ParamSpec> specs() const {
    std::vector<ParamSpec> out;
    for (const auto& f : fields_) out.push_back(f.spec);
    return out;
  }

  /// Defaults overridden by `ps`; unknown names, wrong types and out-of-range values throw ParamError.
  P parse(const ParamSet& ps, const std::string& who) const {
    P p{};
    for (const auto& [name, value] : ps) {
      const Field* f = find(name);
      if (f == nullptr) throw ParamError(who + ": unknown parameter '" + name + "' (known: " + names() + ")");
      f->set(p, value);
    }
    return p;
  }

  /// Each field's name and its value in p, in table order (e.g. the key of a precomputation that
  /// parameter sets with equal values share).
  std::vector<std::pair<std::string, ParamValue>> values(const P& p) const {
    std::vector<std::pair<std::string, ParamValue>> out;
    for (const auto& f : fields_) out.emplace_back(f.spec.name, f.get(p));
    return out;
  }

  std::string names() const {
    std::string s;
    for (const auto& f : fields_) s += (s.empty() ? "" : ", ") + f.spec.name;
    return s;
  }

 private:
  const Field* find(const std::string& name) const {
    for (const auto& f : fields_)
      if (f.spec.name == name) return &f;
    return nullptr;
  }
  std::vector<Field> fields_;
};

namespace param_detail {
double as_real(const ParamValue& v, const ParamSpec& s);
std::int64_t as_integer(const ParamValue& v, const ParamSpec& s);
bool as_bool(const ParamValue& v, const ParamSpec& s);
std::string as_choice(const ParamValue& v, const ParamSpec& s);
}  // namespace param_detail

template <class P>
typename ParamTable<P>::Field real(std::string name, double P::*member, double min, double max, std::string unit,
                                   std::string doc) {
  ParamSpec spec{std::move(name), ParamType::real, 0.0, min, max, {}, std::move(unit), std::move(doc)};
  return {spec, [member, spec](P& p, const ParamValue& v) { p.*member = param_detail::as_real(v, spec); },
          [member](const P& p) { return ParamValue(p.*member); }};
}

template <class P, class Int>
typename ParamTable<P>::Field integer(std::string name, Int P::*member, double min, double max, std::string unit,
                                      std::string doc) {
  ParamSpec spec{std::move(name), ParamType::integer, std::int64_t{0}, min, max, {}, std::move(unit), std::move(doc)};
  return {spec, [member, spec](P& p, const ParamValue& v) { p.*member = static_cast<Int>(param_detail::as_integer(v, spec)); },
          [member](const P& p) { return ParamValue(static_cast<std::int64_t>(p.*member)); }};
}

template <class P>
typename ParamTable<P>::Field boolean(std::string name, bool P::*member, std::string doc) {
  ParamSpec spec{std::move(name), ParamType::boolean, false, 0, 1, {}, "", std::move(doc)};
  return {spec, [member, spec](P& p, const ParamValue& v) { p.*member = param_detail::as_bool(v, spec); },
          [member](const P& p) { return ParamValue(p.*member); }};
}

/// The accepted texts of a choice held as an enum, each with its value, in the order `list` shows them.
template <class E>
using ChoiceNames = std::vector<std::pair<std::string, E>>;

/// The text of `e` in `names` (what configs, run folders and keys see); a value outside `names` as
/// its number.
template <class E>
std::string choice_text(const ChoiceNames<E>& names, E e) {
  for (const auto& [t, v] : names)
    if (v == e) return t;
  return std::to_string(static_cast<long long>(e));
}

/// A choice held as an enum: `names` pairs each accepted text with its value (in the order `list`
/// shows them); the text is what configs, run folders and tables see. The member may belong to a
/// base of P (the parameters several algorithms share).
template <class P, class E, class Owner>
requires std::is_enum_v<E> && std::is_base_of_v<Owner, P>
typename ParamTable<P>::Field choice(std::string name, E Owner::*member, ChoiceNames<E> names, std::string doc) {
  std::vector<std::string> texts;
  for (const auto& n : names) texts.push_back(n.first);
  ParamSpec spec{std::move(name), ParamType::choice, std::string(), -INFINITY, INFINITY, std::move(texts), "", std::move(doc)};
  return {spec,
          [member, spec, names](P& p, const ParamValue& v) {
            const std::string text = param_detail::as_choice(v, spec);  // one of the names, else ParamError
            for (const auto& [t, e] : names)
              if (t == text) p.*member = e;
          },
          [member, names](const P& p) { return ParamValue(choice_text(names, p.*member)); }};
}

template <class P>
typename ParamTable<P>::Field choice(std::string name, std::string P::*member, std::vector<std::string> choices,
                                     std::string doc) {
  ParamSpec spec{std::move(name), ParamType::choice, std::string(), -INFINITY, INFINITY, std::move(choices), "", std::move(doc)};
  return {spec, [member, spec](P& p, const ParamValue& v) { p.*member = param_detail::as_choice(v, spec); },
          [member](const P& p) { return ParamValue(p.*member); }};
}

}  // namespace imubench
