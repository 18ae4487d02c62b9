#include "cli/config.hpp"

// yaml-cpp 0.7's node iteration trips GCC 12's -Wdangling-pointer (a false positive in its
// headers, reported at the inlined call sites here).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
#pragma GCC diagnostic ignored "-Wdangling-pointer"
#endif
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <utility>

namespace edbd::cli {
namespace {

// ---------------------------------------------------------------------------------------------
// Text helpers
// ---------------------------------------------------------------------------------------------

// A problem with one value; the caller prefixes where it came from.
struct ValueError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

std::string quoted(std::string_view s) {
  std::string r;
  r.reserve(s.size() + 2);
  r += '\'';
  r += s;
  r += '\'';
  return r;
}

// A real number in YAML or plain notation: 1, -2.5, 1e-3, .5, .inf/inf/infinity (any case, with
// sign), and multiples of pi for angles: "pi", "0.8 pi", "0.8pi", "0.8*pi". NaN is rejected.
bool parse_real_text(std::string_view text, double& out) {
  std::string_view s = trim(text);
  if (s.empty()) return false;
  double factor = 1.0;
  const std::string ls = lower(s);
  if (ls.size() >= 2 && ls.compare(ls.size() - 2, 2, "pi") == 0) {
    s = trim(s.substr(0, s.size() - 2));
    if (!s.empty() && s.back() == '*') s = trim(s.substr(0, s.size() - 1));
    factor = pi;
    if (s.empty()) {
      out = pi;
      return true;
    }
    if (s == "-") {
      out = -pi;
      return true;
    }
  }
  bool negative = false;
  if (s.front() == '+' || s.front() == '-') {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  if (s.empty()) return false;
  const std::string body = lower(s);
  double v = 0.0;
  if (body == ".inf" || body == "inf" || body == "infinity") {
    if (factor != 1.0) return false;
    v = infinity;
  } else {
    if (body.front() == '+' || body.front() == '-') return false;
    std::string digits(s);
    if (digits.front() == '.') digits.insert(digits.begin(), '0');  // ".5"
    const char* first = digits.data();
    const char* last = digits.data() + digits.size();
    const auto [ptr, ec] = std::from_chars(first, last, v, std::chars_format::general);
    if (ec != std::errc() || ptr != last) return false;
    if (std::isnan(v)) return false;
    v *= factor;
  }
  out = negative ? -v : v;
  return true;
}

double parse_real(std::string_view text) {
  double v;
  if (!parse_real_text(text, v))
    throw ValueError("expected a real number, got " + quoted(trim(text)));
  return v;
}

// A non-negative integer: digits, or a real that is an exact integer (1e6, 1372.0).
uint64_t parse_integer(std::string_view text) {
  const std::string_view s = trim(text);
  uint64_t v = 0;
  std::string_view digits = s;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (!digits.empty() && ec == std::errc() && ptr == digits.data() + digits.size()) return v;
  if (ec == std::errc::result_out_of_range)
    throw ValueError("integer " + quoted(s) + " is too large (maximum 18446744073709551615)");
  double r;
  if (parse_real_text(s, r)) {
    if (r < 0) throw ValueError("expected a non-negative integer, got " + quoted(s));
    if (std::isfinite(r) && r == std::floor(r) && r <= 9007199254740992.0)
      return static_cast<uint64_t>(r);
  }
  throw ValueError("expected a non-negative integer, got " + quoted(s));
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + cost});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string join(const std::vector<std::string>& v, std::string_view sep) {
  std::string r;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) r += sep;
    r += v[i];
  }
  return r;
}

// Shortest round-trip form without a forced ".0" (for range texts): 0, 0.74, 1.
std::string short_real(double x) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, ec == std::errc() ? ptr : buf);
}

// ---------------------------------------------------------------------------------------------
// Ranges
// ---------------------------------------------------------------------------------------------

struct RealRange {
  double lo, hi;
  bool lo_closed, hi_closed;  // hi = infinity with hi_closed: infinity allowed
  bool contains(double x) const {
    return (lo_closed ? x >= lo : x > lo) && (hi_closed ? x <= hi : x < hi);
  }
  std::string text() const {
    return std::string(lo_closed ? "[" : "(") + short_real(lo) + ", " +
           (std::isinf(hi) ? std::string("inf") : short_real(hi)) + (hi_closed ? "]" : ")");
  }
};

constexpr RealRange positive{0.0, infinity, false, false};        // (0, inf)
constexpr RealRange positive_or_inf{0.0, infinity, false, true};  // (0, inf]
constexpr RealRange non_negative{0.0, infinity, true, false};     // [0, inf)
constexpr RealRange unit_closed{0.0, 1.0, true, true};            // [0, 1]
constexpr RealRange unit_half_open{0.0, 1.0, false, true};        // (0, 1]

struct IntRange {
  uint64_t lo, hi;
  std::string text() const {
    std::string r = "[";
    r += std::to_string(lo);
    r += ", ";
    r += std::to_string(hi);
    r += ']';
    return r;
  }
};

// ---------------------------------------------------------------------------------------------
// The registry
// ---------------------------------------------------------------------------------------------

struct Param {
  ParameterInfo info;
  std::function<std::string(const Config&)> get;
  std::function<void(Config&, std::string_view)> set;  // parse + range check; throws ValueError
  std::function<void(const Config&)> check;            // range check; throws ValueError
};

std::string subject(const ParameterInfo& info) {
  return info.symbol.empty() ? std::string("value") : info.symbol;
}

// The description common to every kind of parameter.
ParameterInfo describe(const char* section, const char* key, ParameterType type, const char* type_name,
                       const char* unit, const char* symbol, std::string range, std::string doc) {
  ParameterInfo info;
  info.section = section;
  info.key = key;
  info.name = std::string(section) + "." + key;
  info.type = type;
  info.type_name = type_name;
  info.unit = unit;
  info.symbol = symbol;
  info.range = std::move(range);
  info.doc = std::move(doc);
  return info;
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

template <class E>
using ChoiceTable = std::vector<std::pair<std::string, E>>;

template <class S, class E>
Param choice_param(const char* section, S Config::*sp, const char* key, E S::*fp,
                   ChoiceTable<E> table, std::string what, std::string doc) {
  std::vector<std::string> choices;
  for (const auto& [name, value] : table) choices.push_back(name);
  Param p;
  p.info = describe(section, key, ParameterType::choice, "choice", "name", "", join(choices, " | "), std::move(doc));
  p.info.choices = choices;
  const std::vector<std::string> names = p.info.choices;
  p.get = [sp, fp, table](const Config& c) {
    for (const auto& [name, value] : table)
      if (value == (c.*sp).*fp) return name;
    return std::string("?");
  };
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
    throw ValueError("invalid " + what + " (enumerator out of range)");
  };
  return p;
}

const ChoiceTable<InitMethod> init_methods = {
    {"fcc", InitMethod::fcc}, {"random", InitMethod::random}, {"compress", InitMethod::compress}};
const ChoiceTable<DynamicsMode> dynamics_modes = {{"brownian", DynamicsMode::brownian},
                                                  {"newtonian", DynamicsMode::newtonian}};
const ChoiceTable<RuleKind> rule_kinds = {{"smooth", RuleKind::smooth},
                                          {"walton", RuleKind::walton},
                                          {"coulomb", RuleKind::coulomb},
                                          {"constant-beta", RuleKind::constant_beta},
                                          {"perfectly-rough", RuleKind::perfectly_rough},
                                          {"thesis-coulomb", RuleKind::thesis_coulomb},
                                          {"energy-conserving", RuleKind::energy_conserving}};
const ChoiceTable<EquilibrationDynamics> equilibration_dynamics = {
    {"newtonian-elastic", EquilibrationDynamics::newtonian_elastic},
    {"production", EquilibrationDynamics::production}};

template <class E>
std::string choice_name(const ChoiceTable<E>& table, E e) {
  for (const auto& [name, value] : table)
    if (value == e) return name;
  return "?";
}

std::vector<Param> build_registry() {
  using C = Config;
  std::vector<Param> r;
  // ---- system
  r.push_back(
      int_param("system", &C::system, "n_particles", &SystemConfig::n_particles,
                IntRange{2, 4294967295ull}, "count", "N",
                "Number of spheres. init.method fcc needs N = 4 n^3 (32, 108, 256, 500, 864, "
                "1372, 2048, 2916, 4000, ...)."));
  r.push_back(
      real_param("system", &C::system, "packing_fraction", &SystemConfig::packing_fraction,
                 RealRange{0.0, max_packing_fraction, false, false}, "dimensionless", "phi",
                 "Volume fraction N (4/3) pi a^3 / L^3 of the cubic periodic box. Disordered "
                 "starts (random, compress) are limited to random close packing (0.64); "
                 "freezing 0.494, melting 0.545."));
  r.push_back(real_param("system", &C::system, "radius", &SystemConfig::radius, positive, "length",
                         "a", "Sphere radius a; the contact distance is sigma = 2 a."));
  r.push_back(real_param("system", &C::system, "mass", &SystemConfig::mass, positive, "mass", "m",
                         "Sphere mass m."));
  r.push_back(real_param("system", &C::system, "inertia_factor", &SystemConfig::inertia_factor,
                         RealRange{0.0, 2.0 / 3.0, false, true}, "dimensionless", "k",
                         "Moment of inertia I = k m a^2: 0.4 solid sphere, 2/3 thin shell (the "
                         "largest physical value)."));
  r.back().info.range = "(0, 2/3]";
  r.push_back(real_param("system", &C::system, "kT", &SystemConfig::kT, positive, "energy", "kT",
                         "Thermal energy: Maxwell-Boltzmann start and Brownian bath."));
  // ---- init
  r.push_back(
      choice_param("init", &C::init, "method", &InitConfig::method, init_methods, "init method",
                   "Initial configuration: fcc = FCC lattice with a random displacement that "
                   "cannot overlap (N = 4 n^3); random = random sequential insertion (low phi, "
                   "up to init.random_max_packing_fraction); compress = random insertion at "
                   "init.compress_initial_packing_fraction, then short Newtonian runs "
                   "alternating with affine shrinks of the box to the target (amorphous, up to "
                   "init.compress_max_packing_fraction)."));
  r.push_back(real_param("init", &C::init, "fcc_displacement", &InitConfig::fcc_displacement,
                         unit_closed, "dimensionless", "",
                         "fcc: radius of the random displacement ball as a fraction of the largest "
                         "non-overlapping one, r_max - a (r_max = half the nearest-neighbour "
                         "distance); 0 = perfect lattice."));
  r.push_back(int_param("init", &C::init, "random_max_attempts", &InitConfig::random_max_attempts,
                        IntRange{1, std::numeric_limits<uint64_t>::max()}, "count", "",
                        "random/compress: total insertion trials for all particles before random "
                        "insertion gives up."));
  r.push_back(real_param(
      "init", &C::init, "random_max_packing_fraction", &InitConfig::random_max_packing_fraction,
      RealRange{0.0, random_close_packing, false, true}, "dimensionless", "",
      "random: largest phi accepted for random sequential insertion (it jams near "
      "0.38); above it use fcc or compress."));
  r.push_back(
      real_param("init", &C::init, "compress_initial_packing_fraction",
                 &InitConfig::compress_initial_packing_fraction,
                 RealRange{0.0, random_close_packing, false, false}, "dimensionless", "",
                 "compress: packing fraction of the random insertion the compression starts from "
                 "(at most init.random_max_packing_fraction)."));
  r.push_back(real_param("init", &C::init, "compress_collisions_per_particle",
                         &InitConfig::compress_collisions_per_particle, positive, "count", "",
                         "compress: collisions per particle of the Newtonian smooth elastic run "
                         "between two shrinks of the box (more = closer to equilibrium)."));
  r.push_back(real_param("init", &C::init, "compress_gap_fraction",
                         &InitConfig::compress_gap_fraction, RealRange{0.0, 1.0, false, false},
                         "dimensionless", "",
                         "compress: each shrink closes this fraction of the closest pair's "
                         "relative gap."));
  r.push_back(int_param("init", &C::init, "compress_max_steps", &InitConfig::compress_max_steps,
                        IntRange{1, std::numeric_limits<uint64_t>::max()}, "count", "",
                        "compress: shrinks before the compression counts as jammed (an error)."));
  r.push_back(real_param("init", &C::init, "compress_max_packing_fraction",
                         &InitConfig::compress_max_packing_fraction,
                         RealRange{0.0, random_close_packing, false, true}, "dimensionless", "",
                         "compress: largest target phi accepted (glassy states up to ~0.58 are "
                         "reached in seconds; compression jams before random close packing)."));
  // ---- dynamics
  r.push_back(choice_param("dynamics", &C::dynamics, "mode", &DynamicsConfig::mode, dynamics_modes,
                           "dynamics mode",
                           "brownian = velocity redraws every dt_t and spin redraws every dt_r "
                           "(Scala et al. 2007); newtonian = no redraws (dt_t, dt_r unused)."));
  r.push_back(real_param("dynamics", &C::dynamics, "dt_t", &DynamicsConfig::dt_t, positive, "time",
                         "dt_t",
                         "Interval of the Brownian velocity redraws; D_t = kT dt_t / (2 m) "
                         "(thesis standard 0.01)."));
  r.push_back(real_param("dynamics", &C::dynamics, "dt_r", &DynamicsConfig::dt_r, positive_or_inf,
                         "time", "dt_r",
                         "Interval of the Brownian spin redraws; D_r = kT dt_r / (2 I); "
                         "Stokes-Einstein-Debye gives dt_t/dt_r = 10/3 for solid spheres (thesis "
                         "0.003); .inf = no rotational bath."));
  r.push_back(choice_param("dynamics", &C::dynamics, "rule", &DynamicsConfig::rule, rule_kinds,
                           "collision rule",
                           "Collision rule (physics.md sec. 3): smooth (e_n); walton (e_n, mu, "
                           "beta_0); coulomb (e_n, finite mu, beta_0); constant-beta (e_n, beta; "
                           "mu = inf); perfectly-rough (e_n = 1, beta = +1); thesis-coulomb (mu, "
                           "gamma_0; REPRODUCTION ONLY: the thesis's wrong rule, e_n = 1); "
                           "energy-conserving (g'). Parameters the rule does not use must keep "
                           "their defaults."));
  r.push_back(
      real_param("dynamics", &C::dynamics, "normal_restitution",
                 &DynamicsConfig::normal_restitution, unit_closed, "dimensionless", "e_n",
                 "Normal restitution coefficient (smooth, walton, coulomb, constant-beta)."));
  r.push_back(real_param("dynamics", &C::dynamics, "friction", &DynamicsConfig::friction,
                         RealRange{0.0, infinity, true, true}, "dimensionless", "mu",
                         "Coulomb friction coefficient (walton: .inf allowed; coulomb and "
                         "thesis-coulomb: finite)."));
  r.push_back(real_param("dynamics", &C::dynamics, "max_tangential_restitution",
                         &DynamicsConfig::max_tangential_restitution,
                         RealRange{-1.0, 1.0, true, true}, "dimensionless", "beta_0",
                         "Maximal (sticking) tangential restitution (walton, coulomb)."));
  r.push_back(real_param("dynamics", &C::dynamics, "tangential_restitution",
                         &DynamicsConfig::tangential_restitution, RealRange{-1.0, 1.0, true, true},
                         "dimensionless", "beta",
                         "Constant tangential restitution of constant-beta (-1 smooth, +1 "
                         "perfectly rough)."));
  r.push_back(real_param("dynamics", &C::dynamics, "impulse_angle", &DynamicsConfig::impulse_angle,
                         RealRange{0.0, std::atan(std::sqrt(0.4)), true, false}, "radians", "g'",
                         "energy-conserving: angle of the impulse with the normal; below "
                         "arctan(sqrt(m_t/m_ij)) (0.4909 for solid spheres); 0 = smooth elastic."));
  r.back().info.range =
      "[0, arctan(sqrt(2/5)) = 0.5639); for the configured spheres below arctan(sqrt(m_t/m_ij))";
  r.push_back(real_param("dynamics", &C::dynamics, "thesis_cutoff_angle",
                         &DynamicsConfig::thesis_cutoff_angle, RealRange{pi / 2, pi, false, true},
                         "radians", "gamma_0",
                         "thesis-coulomb: cut-off of the contact angle, default 0.8 pi (values may "
                         "be written as '0.8 pi')."));
  r.back().info.range = "(pi/2, pi]";
  r.push_back(real_param("dynamics", &C::dynamics, "tc_time", &DynamicsConfig::tc_time,
                         non_negative, "time", "t_c",
                         "TC model (Luding & McNamara 1998): a collision of a particle that "
                         "collided within t_c is elastic and smooth; 0 = off. Against inelastic "
                         "collapse in newtonian runs with e_n < 1."));
  r.push_back(
      real_param("dynamics", &C::dynamics, "neighbour_skin", &DynamicsConfig::neighbour_skin,
                 unit_half_open, "sigma", "",
                 "Minimum near-neighbour list skin in units of the largest contact distance "
                 "(performance only; results do not depend on it beyond rounding)."));
  // ---- equilibrate
  r.push_back(choice_param("equilibrate", &C::equilibrate, "dynamics", &EquilibrateConfig::dynamics,
                           equilibration_dynamics, "equilibration dynamics",
                           "newtonian-elastic = smooth elastic Newtonian dynamics (fastest loss of "
                           "the start's memory, as in the thesis); production = the dynamics "
                           "section's mode and rule."));
  r.push_back(real_param("equilibrate", &C::equilibrate, "max_time", &EquilibrateConfig::max_time,
                         positive, "time", "",
                         "Simulated-time budget; a system that has not met every criterion by then "
                         "is an error (non-zero exit)."));
  r.push_back(real_param("equilibrate", &C::equilibrate, "check_interval",
                         &EquilibrateConfig::check_interval, positive, "time", "",
                         "Simulated time between evaluations of the criteria."));
  r.push_back(real_param("equilibrate", &C::equilibrate, "min_msd_sigma2",
                         &EquilibrateConfig::min_msd_sigma2, non_negative, "sigma^2", "",
                         "Criterion: mean-squared displacement since the start at least this many "
                         "sigma^2 (0 disables)."));
  r.push_back(real_param("equilibrate", &C::equilibrate, "fs_k_sigma",
                         &EquilibrateConfig::fs_k_sigma, positive, "1/sigma", "k sigma",
                         "Wave number of the self-intermediate scattering function F_s(k, t), in "
                         "units of 1/sigma (structure-factor peak ~7)."));
  r.push_back(real_param("equilibrate", &C::equilibrate, "fs_threshold",
                         &EquilibrateConfig::fs_threshold, unit_half_open, "dimensionless", "",
                         "Criterion: F_s(k, t) relative to the start decayed below this value (1 "
                         "disables)."));
  r.push_back(real_param("equilibrate", &C::equilibrate, "q6_max", &EquilibrateConfig::q6_max,
                         unit_half_open, "dimensionless", "Q6",
                         "Criterion: global Steinhardt bond order Q6 below this plus three times "
                         "its value for random bond directions, sqrt(2 / bonds) (perfect fcc "
                         "0.575); flags crystal remnants (1 disables)."));
  r.push_back(real_param(
      "equilibrate", &C::equilibrate, "q6_cutoff_sigma", &EquilibrateConfig::q6_cutoff_sigma,
      RealRange{1.0, infinity, false, false}, "sigma", "",
      "Bond length cut-off of Q6 in units of sigma (first minimum of g(r) ~ 1.4)."));
  // ---- produce
  r.push_back(real_param("produce", &C::produce, "duration", &ProduceConfig::duration, positive,
                         "time", "", "Simulated time of the production run."));
  r.push_back(real_param("produce", &C::produce, "min_lag", &ProduceConfig::min_lag, positive,
                         "time", "",
                         "First lag of the log-spaced frames after each time origin (below dt_t "
                         "resolves the ballistic regime)."));
  r.push_back(int_param("produce", &C::produce, "frames_per_decade",
                        &ProduceConfig::frames_per_decade, IntRange{1, 1000}, "count", "",
                        "Log-spaced frames per decade of lag: lags min_lag 10^(j / "
                        "frames_per_decade), j = 0, 1, ..."));
  r.push_back(int_param("produce", &C::produce, "n_origins", &ProduceConfig::n_origins,
                        IntRange{1, 100000}, "count", "",
                        "Time origins t_k = k duration / n_origins (k = 0 .. n_origins - 1); each "
                        "gets a frame at t_k and at t_k + each lag up to the end of the run."));
  r.push_back(real_param("produce", &C::produce, "observable_interval",
                         &ProduceConfig::observable_interval, positive, "time", "",
                         "Simulated time between the regularly spaced frames written besides the "
                         "log-spaced ones (energies, pressure and structure are sampled there)."));
  // ---- analyse
  r.push_back(real_param("analyse", &C::analyse, "fs_k_sigma", &AnalyseConfig::fs_k_sigma, positive,
                         "1/sigma", "k sigma",
                         "Wave number of the self-intermediate scattering function F_s(k, t), in "
                         "units of 1/sigma (the thesis's 7: the main peak of S(k))."));
  r.push_back(real_param("analyse", &C::analyse, "rdf_bin_sigma", &AnalyseConfig::rdf_bin_sigma,
                         positive, "sigma", "", "Bin width of g(r) in units of sigma."));
  r.push_back(real_param("analyse", &C::analyse, "sk_max_sigma", &AnalyseConfig::sk_max_sigma,
                         non_negative, "1/sigma", "",
                         "Largest k sigma of S(k); it must stay below half the FFT grid's Nyquist "
                         "wave number, pi M / (2 L); 0 = that limit."));
  r.push_back(int_param("analyse", &C::analyse, "fft_grid", &AnalyseConfig::fft_grid,
                        IntRange{8, 1024}, "count", "M", "FFT grid points per side for S(k)."));
  r.push_back(int_param("analyse", &C::analyse, "structure_frames", &AnalyseConfig::structure_frames,
                        IntRange{1, 1000000}, "count", "",
                        "Frames, evenly picked from the trajectory, over which g(r), S(k) and Q6 "
                        "are averaged."));
  // ---- run
  r.push_back(int_param("run", &C::run, "seed", &RunConfig::seed,
                        IntRange{0, std::numeric_limits<uint64_t>::max()}, "integer", "",
                        "Seed of every random number of the run (each stage uses its own stream "
                        "derived from it); --seed overrides it."));
  r.push_back(real_param("run", &C::run, "progress_interval_s", &RunConfig::progress_interval_s,
                         positive, "wall-clock seconds", "",
                         "Interval between progress lines (one plain line each)."));
  r.push_back(real_param("run", &C::run, "checkpoint_interval_s", &RunConfig::checkpoint_interval_s,
                         positive_or_inf, "wall-clock seconds", "",
                         "Interval between periodic checkpoints of long runs (--resume continues "
                         "from the last); .inf = none."));
  const Config defaults;
  for (Param& p : r) p.info.default_value = p.get(defaults);
  return r;
}

const std::vector<Param>& registry() {
  static const std::vector<Param> r = build_registry();
  return r;
}

const Param* find(std::string_view name) {
  for (const Param& p : registry())
    if (p.info.name == name) return &p;
  return nullptr;
}

std::vector<std::string> all_names() {
  std::vector<std::string> v;
  for (const Param& p : registry()) v.push_back(p.info.name);
  return v;
}

std::vector<std::string> keys_of(std::string_view section) {
  std::vector<std::string> v;
  for (const Param& p : registry())
    if (p.info.section == section) v.push_back(p.info.key);
  return v;
}

// "unknown parameter 'x.y' (did you mean 'x.z'?)"
std::string unknown_parameter_message(std::string_view name) {
  std::string msg = "unknown parameter " + quoted(name);
  const auto dot = name.find('.');
  if (dot == std::string_view::npos) {
    msg += " (parameters are named section.key";
    std::vector<std::string> keys;
    for (const Param& p : registry()) keys.push_back(p.info.key);
    const std::string guess = did_you_mean(name, keys);
    if (!guess.empty())
      for (const Param& p : registry())
        if (p.info.key == guess) {
          msg += "; did you mean '" + p.info.name + "'?";
          break;
        }
    msg += ")";
    return msg;
  }
  const std::string_view sec = name.substr(0, dot);
  const auto& secs = sections();
  if (std::find(secs.begin(), secs.end(), sec) == secs.end()) {
    msg = "unknown section " + quoted(sec) + " in " + quoted(name);
    const std::string guess = did_you_mean(sec, secs);
    if (!guess.empty())
      msg += " (did you mean '" + guess + "'?)";
    else
      msg += " (sections: " + join(secs, ", ") + ")";
    return msg;
  }
  const std::string guess = did_you_mean(name, all_names());
  if (!guess.empty()) msg += " (did you mean '" + guess + "'?)";
  return msg;
}

// ---------------------------------------------------------------------------------------------
// Cross-key checks
// ---------------------------------------------------------------------------------------------

[[noreturn]] void config_fail(const std::string& msg) { throw ConfigError(msg); }

bool is_fcc_count(uint64_t n, uint64_t& cells) {
  if (n % 4 != 0) {
    cells = 0;
    return false;
  }
  const uint64_t m = n / 4;
  uint64_t c = static_cast<uint64_t>(std::llround(std::cbrt(static_cast<double>(m))));
  while (c * c * c > m) --c;
  while ((c + 1) * (c + 1) * (c + 1) <= m) ++c;
  cells = c;
  return c * c * c == m;
}

// Parameters used by each rule (the rest must keep their defaults).
std::vector<std::string> rule_parameters(RuleKind rule) {
  switch (rule) {
    case RuleKind::smooth:
      return {"normal_restitution"};
    case RuleKind::walton:
    case RuleKind::coulomb:
      return {"normal_restitution", "friction", "max_tangential_restitution"};
    case RuleKind::constant_beta:
      return {"normal_restitution", "tangential_restitution"};
    case RuleKind::perfectly_rough:
      return {};
    case RuleKind::thesis_coulomb:
      return {"friction", "thesis_cutoff_angle"};
    case RuleKind::energy_conserving:
      return {"impulse_angle"};
  }
  return {};
}

const std::vector<std::string> all_rule_parameters = {
    "normal_restitution",     "friction",      "max_tangential_restitution",
    "tangential_restitution", "impulse_angle", "thesis_cutoff_angle"};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public helpers
// ---------------------------------------------------------------------------------------------

std::string format_real(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, ec == std::errc() ? ptr : buf);
  // Keep reals recognisable as reals in YAML ("1" -> "1.0"); exponents stay as they are.
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  const std::string w = lower(word);
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(w, lower(c));
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Up to one edit per three characters (at least one), and never a complete rewrite.
  const std::size_t limit = std::max<std::size_t>(1, (w.size() + 1) / 3);
  return best_d <= limit && best_d < w.size() ? best : std::string();
}

std::string to_string(InitMethod m) { return choice_name(init_methods, m); }
std::string to_string(DynamicsMode m) { return choice_name(dynamics_modes, m); }
std::string to_string(RuleKind r) { return choice_name(rule_kinds, r); }
std::string to_string(EquilibrationDynamics d) { return choice_name(equilibration_dynamics, d); }

const std::vector<ParameterInfo>& parameters() {
  static const std::vector<ParameterInfo> v = [] {
    std::vector<ParameterInfo> r;
    for (const Param& p : registry()) r.push_back(p.info);
    return r;
  }();
  return v;
}

const std::vector<std::string>& sections() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> r;
    for (const Param& p : registry())
      if (std::find(r.begin(), r.end(), p.info.section) == r.end()) r.push_back(p.info.section);
    return r;
  }();
  return v;
}

const ParameterInfo* find_parameter(std::string_view name) {
  for (const ParameterInfo& p : parameters())
    if (p.name == name) return &p;
  return nullptr;
}

std::string get_value(const Config& config, std::string_view name) {
  const Param* p = find(name);
  if (!p) throw ConfigError(unknown_parameter_message(name));
  return p->get(config);
}

void set_value(Config& config, std::string_view name, std::string_view text) {
  const Param* p = find(name);
  if (!p) throw ConfigError(unknown_parameter_message(name));
  try {
    p->set(config, text);
  } catch (const ValueError& e) {
    throw ConfigError(p->info.name + ": " + e.what());
  }
}

// ---------------------------------------------------------------------------------------------
// YAML
// ---------------------------------------------------------------------------------------------

namespace {

std::string where(std::string_view source, const YAML::Mark& mark) {
  std::string s(source);
  if (mark.line >= 0) s += ":" + std::to_string(mark.line + 1);
  return s;
}

}  // namespace

Config parse_config(std::string_view yaml_text, std::string_view source, const Config& base) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    std::string msg = std::string(source);
    if (e.mark.line >= 0)
      msg += ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    throw ConfigError(msg + ": YAML syntax error: " + e.msg);
  }
  Config config = base;
  if (!root || root.IsNull()) return config;  // empty file: all defaults
  if (!root.IsMap())
    throw ConfigError(std::string(source) +
                      ": a config must be a mapping of sections (system, init, dynamics, ...)");
  const auto& secs = sections();
  for (auto it = root.begin(); it != root.end(); ++it) {
    const YAML::Node& key_node = it->first;
    const YAML::Node& value = it->second;
    if (!key_node.IsScalar())
      throw ConfigError(where(source, key_node.Mark()) + ": section names must be scalars");
    const std::string sec = key_node.Scalar();
    if (std::find(secs.begin(), secs.end(), sec) == secs.end()) {
      std::string msg = where(source, key_node.Mark()) + ": unknown section " + quoted(sec);
      const std::string guess = did_you_mean(sec, secs);
      if (!guess.empty())
        msg += " (did you mean '" + guess + "'?)";
      else
        msg += " (sections: " + join(secs, ", ") + ")";
      throw ConfigError(msg);
    }
    if (value.IsNull()) continue;  // "init:" with nothing under it
    if (!value.IsMap())
      throw ConfigError(where(source, key_node.Mark()) + ": section " + quoted(sec) +
                        " must be a mapping of keys to values");
    const std::vector<std::string> keys = keys_of(sec);
    for (auto kt = value.begin(); kt != value.end(); ++kt) {
      const YAML::Node& k = kt->first;
      const YAML::Node& v = kt->second;
      if (!k.IsScalar())
        throw ConfigError(where(source, k.Mark()) + ": keys of section " + quoted(sec) +
                          " must be scalars");
      const std::string name = sec + "." + k.Scalar();
      const Param* p = find(name);
      if (!p) {
        std::string msg = where(source, k.Mark()) + ": unknown key " + quoted(name);
        std::string guess = did_you_mean(k.Scalar(), keys);
        if (!guess.empty()) {
          msg += " (did you mean '" + sec + "." + guess + "'?)";
        } else {
          guess = did_you_mean(k.Scalar(), [&] {
            std::vector<std::string> ks;
            for (const ParameterInfo& q : parameters()) ks.push_back(q.key);
            return ks;
          }());
          if (!guess.empty())
            for (const ParameterInfo& q : parameters())
              if (q.key == guess) {
                msg += " (did you mean '" + q.name + "'?)";
                break;
              }
        }
        throw ConfigError(msg);
      }
      if (!v.IsScalar()) {
        const char* got = v.IsNull() ? "nothing" : v.IsSequence() ? "a list" : "a mapping";
        throw ConfigError(where(source, k.Mark()) + ": " + name + ": expected a " +
                          p->info.type_name + " value, got " + got);
      }
      try {
        p->set(config, v.Scalar());
      } catch (const ValueError& e) {
        throw ConfigError(where(source, v.Mark()) + ": " + name + ": " + e.what());
      }
    }
  }
  return config;
}

Config load_config(const std::string& path, const Config& base) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("cannot read config file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError("cannot read config file '" + path + "'");
  return parse_config(ss.str(), path, base);
}

void apply_override(Config& config, std::string_view assignment) {
  const std::string context = "--set '" + std::string(assignment) + "'";
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos)
    throw ConfigError(context + ": expected KEY=VALUE, e.g. dynamics.friction=0.5");
  const std::string_view name = trim(assignment.substr(0, eq));
  const std::string_view value = trim(assignment.substr(eq + 1));
  const Param* p = find(name);
  if (!p) throw ConfigError(context + ": " + unknown_parameter_message(name));
  if (value.empty()) throw ConfigError(context + ": " + p->info.name + ": no value given");
  try {
    p->set(config, value);
  } catch (const ValueError& e) {
    throw ConfigError(context + ": " + p->info.name + ": " + e.what());
  }
}

std::string to_yaml(const Config& config, bool with_comments) {
  std::ostringstream os;
  std::string current;
  for (const Param& p : registry()) {
    const ParameterInfo& info = p.info;
    if (info.section != current) {
      if (!current.empty() && with_comments) os << "\n";
      current = info.section;
      os << current << ":\n";
    }
    if (with_comments) {
      std::string line = "  # " + info.doc + " Range: " + info.range + ".";
      if (info.symbol.size())
        line = "  # " + info.symbol + ": " + info.doc + " Range: " + info.range + ".";
      // Wrap long comments at ~100 columns.
      std::istringstream words(line.substr(4));
      std::string word, out = "  #";
      std::size_t col = out.size();
      while (words >> word) {
        if (col + 1 + word.size() > 100 && col > 4) {
          os << out << "\n";
          out = "  #";
          col = out.size();
        }
        out += " " + word;
        col += 1 + word.size();
      }
      os << out << "\n";
      os << "  " << info.key << ": " << p.get(config) << "  # " << info.unit << "\n";
    } else {
      os << "  " << info.key << ": " << p.get(config) << "\n";
    }
  }
  return os.str();
}

// ---------------------------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------------------------

void validate(const Config& c) {
  for (const Param& p : registry()) {
    try {
      p.check(c);
    } catch (const ValueError& e) {
      config_fail(p.info.name + ": " + e.what());
    }
  }
  const double phi = c.system.packing_fraction;
  const std::string phi_text = "phi = " + format_real(phi);
  // Initial state.
  switch (c.init.method) {
    case InitMethod::fcc: {
      uint64_t cells;
      if (!is_fcc_count(c.system.n_particles, cells)) {
        const uint64_t below = 4 * cells * cells * cells,
                       above = 4 * (cells + 1) * (cells + 1) * (cells + 1);
        std::string msg = "system.n_particles: N = " + std::to_string(c.system.n_particles) +
                          " is not of the form 4 n^3 that init.method = fcc needs (nearest: ";
        if (below > 0) msg += std::to_string(below) + " = 4*" + std::to_string(cells) + "^3, ";
        msg += std::to_string(above) + " = 4*" + std::to_string(cells + 1) + "^3)";
        config_fail(msg);
      }
      break;
    }
    case InitMethod::random:
      if (phi > random_close_packing)
        config_fail("system.packing_fraction: " + phi_text + " is above random close packing (" +
                    format_real(random_close_packing) +
                    "); init.method = random gives disordered packings (use init.method = fcc)");
      if (phi > c.init.random_max_packing_fraction)
        config_fail("system.packing_fraction: " + phi_text +
                    " is not reachable by random insertion (init.random_max_packing_fraction = " +
                    format_real(c.init.random_max_packing_fraction) +
                    "); use init.method = compress or fcc");
      break;
    case InitMethod::compress:
      if (phi > random_close_packing)
        config_fail("system.packing_fraction: " + phi_text + " is above random close packing (" +
                    format_real(random_close_packing) +
                    "); init.method = compress gives disordered packings (use init.method = fcc)");
      if (phi > c.init.compress_max_packing_fraction)
        config_fail("system.packing_fraction: " + phi_text +
                    " is not reachable by compression (init.compress_max_packing_fraction = " +
                    format_real(c.init.compress_max_packing_fraction) + ")");
      if (c.init.compress_initial_packing_fraction > c.init.random_max_packing_fraction)
        config_fail("init.compress_initial_packing_fraction = " +
                    format_real(c.init.compress_initial_packing_fraction) +
                    " is above init.random_max_packing_fraction = " +
                    format_real(c.init.random_max_packing_fraction) +
                    " (the compression starts from a random insertion)");
      break;
  }
  // Collision rule: parameters the rule does not use must keep their defaults.
  const Config defaults;
  const std::vector<std::string> used = rule_parameters(c.dynamics.rule);
  for (const std::string& key : all_rule_parameters) {
    if (std::find(used.begin(), used.end(), key) != used.end()) continue;
    const std::string name = "dynamics." + key;
    const std::string value = get_value(c, name), def = get_value(defaults, name);
    if (value != def) {
      std::string msg = name + " = " + value +
                        " has no effect with dynamics.rule = " + to_string(c.dynamics.rule) + " (";
      msg += used.empty() ? std::string("it takes no parameters") : "it uses " + join(used, ", ");
      if (c.dynamics.rule == RuleKind::thesis_coulomb && key == "normal_restitution")
        msg += "; e_n is fixed at 1";
      msg += "); remove it or choose another rule";
      config_fail(msg);
    }
  }
  if ((c.dynamics.rule == RuleKind::coulomb || c.dynamics.rule == RuleKind::thesis_coulomb) &&
      !std::isfinite(c.dynamics.friction))
    config_fail("dynamics.friction: mu = .inf is not allowed with dynamics.rule = " +
                to_string(c.dynamics.rule) +
                " (mu must be finite; use constant-beta for mu = inf)");
  // Equilibration and production times.
  if (c.equilibrate.check_interval > c.equilibrate.max_time)
    config_fail("equilibrate.check_interval = " + format_real(c.equilibrate.check_interval) +
                " is longer than equilibrate.max_time = " + format_real(c.equilibrate.max_time));
  if (!(c.produce.min_lag < c.produce.duration))
    config_fail("produce.min_lag = " + format_real(c.produce.min_lag) +
                " must be shorter than produce.duration = " + format_real(c.produce.duration));
  if (c.produce.observable_interval > c.produce.duration)
    config_fail("produce.observable_interval = " + format_real(c.produce.observable_interval) +
                " is longer than produce.duration = " + format_real(c.produce.duration));
}

// ---------------------------------------------------------------------------------------------
// Builders
// ---------------------------------------------------------------------------------------------

CollisionRule collision_rule(const Config& config) {
  validate(config);
  const DynamicsConfig& d = config.dynamics;
  CollisionRule rule;
  switch (d.rule) {
    case RuleKind::smooth:
      rule = SmoothRule{d.normal_restitution};
      break;
    case RuleKind::walton:
      rule = WaltonRule{d.normal_restitution, d.friction, d.max_tangential_restitution};
      break;
    case RuleKind::coulomb:
      rule = coulomb_rule(d.friction, d.normal_restitution, d.max_tangential_restitution);
      break;
    case RuleKind::constant_beta:
      rule = WaltonRule{d.normal_restitution, infinity, d.tangential_restitution};
      break;
    case RuleKind::perfectly_rough:
      rule = WaltonRule{1.0, infinity, 1.0};
      break;
    case RuleKind::thesis_coulomb:
      rule = ThesisCoulombRule{d.friction, d.thesis_cutoff_angle};
      break;
    case RuleKind::energy_conserving:
      rule = EnergyConservingRule{d.impulse_angle};
      break;
  }
  const SystemConfig& s = config.system;
  const double inertia = s.inertia_factor * s.mass * s.radius * s.radius;
  ContactPair pair{Vec3(1, 0, 0), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), s.mass,
                   s.mass,        s.radius,     s.radius,     inertia,      inertia};
  try {
    edbd::validate(rule, pair);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("dynamics: ") + e.what());
  }
  return rule;
}

SimulationOptions simulation_options(const Config& config) {
  SimulationOptions o;
  o.rule = collision_rule(config);  // validates
  o.kT = config.system.kT;
  if (config.dynamics.mode == DynamicsMode::brownian) {
    o.translational_redraw_interval = config.dynamics.dt_t;
    o.rotational_redraw_interval = config.dynamics.dt_r;
  } else {
    o.translational_redraw_interval = infinity;
    o.rotational_redraw_interval = infinity;
  }
  o.tc_time = config.dynamics.tc_time;
  o.seed = stage_seed(config.run.seed, "produce");
  o.neighbour_skin = config.dynamics.neighbour_skin;
  return o;
}

SimulationOptions equilibration_options(const Config& config) {
  SimulationOptions o = simulation_options(config);
  o.seed = stage_seed(config.run.seed, "equilibrate");
  if (config.equilibrate.dynamics == EquilibrationDynamics::newtonian_elastic) {
    o.rule = SmoothRule{1.0};
    o.translational_redraw_interval = infinity;
    o.rotational_redraw_interval = infinity;
    o.tc_time = 0.0;
  }
  return o;
}

CompressionOptions compression_options(const Config& config) {
  validate(config);
  CompressionOptions o;
  o.collisions_per_particle = config.init.compress_collisions_per_particle;
  o.gap_fraction = config.init.compress_gap_fraction;
  o.max_steps = config.init.compress_max_steps;
  return o;
}

ParticleState make_particles(const Config& config) {
  validate(config);
  return ParticleState::uniform(config.system.n_particles, config.system.radius, config.system.mass,
                                config.system.inertia_factor);
}

uint64_t stage_seed(uint64_t seed, std::string_view stage) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a of the stage name
  for (unsigned char ch : stage) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  uint64_t z = seed ^ h;  // splitmix64 finaliser
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace edbd::cli
