#pragma once
// The machinery of the parameter registry (inside the config layer): a parameter is its
// description (ParameterInfo) with typed get, set and check functions over a Config. The table
// of parameters itself is build_registry() in config_parameters.cpp; lookups are here.
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "base/number_text.hpp"
#include "cli/config.hpp"
#include "cli/config_text.hpp"

namespace edbd::cli {

struct RealRange {
  double lo, hi;
  bool lo_closed, hi_closed;  // hi = infinity with hi_closed: infinity allowed
  bool contains(double x) const {
    return (lo_closed ? x >= lo : x > lo) && (hi_closed ? x <= hi : x < hi);
  }
  // "[0, 1]", "(0, inf)"
  std::string text() const {
    return std::string(lo_closed ? "[" : "(") + format_real(lo, RealStyle::plain) + ", " +
           format_real(hi, RealStyle::plain) + (hi_closed ? "]" : ")");
  }
};

inline constexpr RealRange positive{0.0, infinity, false, false};        // (0, inf)
inline constexpr RealRange positive_or_inf{0.0, infinity, false, true};  // (0, inf]
inline constexpr RealRange non_negative{0.0, infinity, true, false};     // [0, inf)
inline constexpr RealRange unit_closed{0.0, 1.0, true, true};            // [0, 1]
inline constexpr RealRange unit_half_open{0.0, 1.0, false, true};        // (0, 1]

struct IntRange {
  uint64_t lo, hi;
  std::string text() const {  // appended, not "[" + ...: GCC 12 warns falsely (-Wrestrict) on that
    std::string t = "[";
    t.append(std::to_string(lo)).append(", ").append(std::to_string(hi)).append("]");
    return t;
  }
};

struct Param {
  ParameterInfo info;
  std::function<std::string(const Config&)> get;
  std::function<void(Config&, std::string_view)> set;  // parse + range check; throws ValueError
  std::function<void(const Config&)> check;            // range check; throws ValueError
};

// Every parameter, in the order of to_yaml (defined in config_parameters.cpp).
std::vector<Param> build_registry();
// build_registry() with the default values filled in, built once.
const std::vector<Param>& registry();
// nullptr when there is no such parameter.
const Param* find(std::string_view name);
// The keys of one section, in registry order.
std::vector<std::string> keys_of(std::string_view section);
// "unknown parameter 'x.y' (did you mean 'x.z'?)", or an unknown section with its suggestion.
std::string unknown_parameter_message(std::string_view name);

// ---- parameter kinds: a field of a section struct S of Config -------------------------------

// The description common to every kind of parameter.
ParameterInfo describe(const char* section, const char* key, ParameterType type, const char* type_name,
                       const char* unit, const char* symbol, std::string range, std::string doc);

inline std::string subject(const ParameterInfo& info) {
  return info.symbol.empty() ? std::string("value") : info.symbol;
}

template <class S>
Param real_param(const char* section, S Config::*sp, const char* key, double S::*fp,
                 RealRange range, const char* unit, const char* symbol, std::string doc) {
  Param p;
  p.info = describe(section, key, ParameterType::real, "real", unit, symbol, range.text(), std::move(doc));
  const std::string what = subject(p.info);
  auto check_value = [range, what](double v) {
    if (!range.contains(v))
      throw ValueError(what + " must be in " + range.text() + ", got " + format_real(v));
  };
  p.get = [sp, fp](const Config& c) { return format_real((c.*sp).*fp); };
  p.set = [sp, fp, check_value](Config& c, std::string_view text) {
    const double v = parse_real(text);
    check_value(v);
    (c.*sp).*fp = v;
  };
  p.check = [sp, fp, check_value](const Config& c) { check_value((c.*sp).*fp); };
  return p;
}

template <class S>
Param int_param(const char* section, S Config::*sp, const char* key, uint64_t S::*fp,
                IntRange range, const char* unit, const char* symbol, std::string doc) {
  Param p;
  p.info = describe(section, key, ParameterType::integer, "integer", unit, symbol, range.text(), std::move(doc));
  const std::string what = subject(p.info);
  auto check_value = [range, what](uint64_t v) {
    if (v < range.lo || v > range.hi)
      throw ValueError(what + " must be in " + range.text() + ", got " + std::to_string(v));
  };
  p.get = [sp, fp](const Config& c) { return std::to_string((c.*sp).*fp); };
  p.set = [sp, fp, check_value](Config& c, std::string_view text) {
    const uint64_t v = parse_integer(text);
    check_value(v);
    (c.*sp).*fp = v;
  };
  p.check = [sp, fp, check_value](const Config& c) { check_value((c.*sp).*fp); };
  return p;
}

// The names a choice parameter accepts and the values they stand for (E an enum or the name).
template <class E>
using ChoiceTable = std::vector<std::pair<std::string, E>>;

template <class E>
std::string choice_name(const ChoiceTable<E>& table, const E& e) {
  for (const auto& [name, value] : table)
    if (value == e) return name;
  return "?";
}

template <class S, class E>
Param choice_param(const char* section, S Config::*sp, const char* key, E S::*fp,
                   ChoiceTable<E> table, std::string what, std::string doc) {
  std::vector<std::string> choices;
  for (const auto& [name, value] : table) choices.push_back(name);
  Param p;
  p.info = describe(section, key, ParameterType::choice, "choice", "name", "", join(choices, " | "), std::move(doc));
  p.info.choices = choices;
  const std::vector<std::string> names = p.info.choices;
  p.get = [sp, fp, table](const Config& c) { return choice_name(table, (c.*sp).*fp); };
  p.set = [sp, fp, table, names, what](Config& c, std::string_view text) {
    const std::string_view t = trim(text);
    for (const auto& [name, value] : table)
      if (name == t) {
        (c.*sp).*fp = value;
        return;
      }
    std::string msg = "unknown " + what + " " + quoted(t);
    const std::string guess = did_you_mean(t, names);
    if (!guess.empty()) msg += " (did you mean '" + guess + "'?)";
    msg += "; allowed: " + join(names, ", ");
    throw ValueError(msg);
  };
  p.check = [sp, fp, table, what](const Config& c) {
    for (const auto& [name, value] : table)
      if (value == (c.*sp).*fp) return;
    throw ValueError("invalid " + what + " (not one of the allowed values)");
  };
  return p;
}

}  // namespace edbd::cli
