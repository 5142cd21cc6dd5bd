#include "algorithms/core/params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>

namespace imubench {

std::string param_value_str(const ParamValue& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return x;
        else return fmt::format("{}", x);  // shortest round-trip form
      },
      v);
}

ParamValue parse_param_text(const std::string& t) {
  if (t == "true") return true;
  if (t == "false") return false;
  std::int64_t i = 0;
  auto [pi, ei] = std::from_chars(t.data(), t.data() + t.size(), i);
  if (ei == std::errc() && pi == t.data() + t.size()) return i;
  double d = 0;
  auto [pd, ed] = std::from_chars(t.data(), t.data() + t.size(), d);
  if (ed == std::errc() && pd == t.data() + t.size()) return d;
  return t;
}

namespace param_detail {

static std::string type_error(const ParamSpec& s, const ParamValue& v, const char* expected) {
  return fmt::format("parameter '{}' must be {}, got '{}'", s.name, expected, param_value_str(v));
}

static void check_range(const ParamSpec& s, double x) {
  if (!(x >= s.min && x <= s.max))
    throw ParamError(fmt::format("parameter '{}' = {} is out of range [{}, {}]{}", s.name, x, s.min, s.max,
                                 s.unit.empty() ? "" : " " + s.unit));
}

double as_real(const ParamValue& v, const ParamSpec& s) {
  double x = 0;
  if (const auto* d = std::get_if<double>(&v)) x = *d;
  else if (const auto* i = std::get_if<std::int64_t>(&v)) x = static_cast<double>(*i);
  else throw ParamError(type_error(s, v, "a number"));
  check_range(s, x);
  return x;
}

std::int64_t as_integer(const ParamValue& v, const ParamSpec& s) {
  std::int64_t x = 0;
  if (const auto* i = std::get_if<std::int64_t>(&v)) x = *i;
  else if (const auto* d = std::get_if<double>(&v); d && std::floor(*d) == *d && std::abs(*d) < 9e15)
    x = static_cast<std::int64_t>(*d);
  else throw ParamError(type_error(s, v, "an integer"));
  check_range(s, static_cast<double>(x));
  return x;
}

bool as_bool(const ParamValue& v, const ParamSpec& s) {
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  throw ParamError(type_error(s, v, "true or false"));
}

std::string as_choice(const ParamValue& v, const ParamSpec& s) {
  const auto* str = std::get_if<std::string>(&v);
  if (str == nullptr) throw ParamError(type_error(s, v, "a string"));
  if (!s.choices.empty() && std::find(s.choices.begin(), s.choices.end(), *str) == s.choices.end()) {
    std::string list;
    for (const auto& c : s.choices) list += (list.empty() ? "" : ", ") + c;
    throw ParamError(fmt::format("parameter '{}' = '{}' is not one of: {}", s.name, *str, list));
  }
  return *str;
}

}  // namespace param_detail
}  // namespace imubench
