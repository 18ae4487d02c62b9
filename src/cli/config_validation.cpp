// Cross-key validation of a config (config.hpp, "Layers of checking" 2): the single-key ranges
// again, then everything that involves several keys.
#include <algorithm>
#include <cmath>

#include "cli/config.hpp"
#include "cli/config_registry.hpp"
#include "core/collision_rule_table.hpp"

namespace edbd::cli {

namespace {

[[noreturn]] void config_fail(const std::string& msg) { throw ConfigError(msg); }

bool is_fcc_count(uint64_t n, uint64_t& cells) {
  const uint64_t m = n / 4;  // cells = floor(cbrt(floor(N / 4))): 4 cells^3 <= N < 4 (cells + 1)^3
  uint64_t c = static_cast<uint64_t>(std::llround(std::cbrt(static_cast<double>(m))));
  while (c * c * c > m) --c;
  while ((c + 1) * (c + 1) * (c + 1) <= m) ++c;
  cells = c;
  return n % 4 == 0 && c * c * c == m;
}

// dynamics.method and the bd_* keys: each key only where it has an effect.
void validate_brownian_dynamics(const Config& c, const Config& defaults, const ParameterFilter& covered) {
  const DynamicsConfig& d = c.dynamics;
  const auto unused = [&](const char* key, const std::string& why) {
    const std::string name = std::string("dynamics.") + key;
    if (get_value(c, name) != get_value(defaults, name))
      config_fail(name + " = " + get_value(c, name) + " has no effect " + why + "; remove it");
  };
  if (d.method == DynamicsMethod::event_driven) {
    for (const char* key : {"bd_potential", "bd_integrator", "bd_time_step", "bd_exponent", "bd_epsilon_over_kT", "bd_cutoff"})
      unused(key, "with dynamics.method = event-driven (the bd_* keys serve brownian-dynamics)");
    return;
  }
  if (d.mode != DynamicsMode::brownian)
    config_fail("dynamics.method = brownian-dynamics is overdamped Brownian motion: it needs dynamics.mode = brownian");
  if (d.rule != defaults.dynamics.rule || d.tc_time != defaults.dynamics.tc_time)
    config_fail("dynamics.method = brownian-dynamics has no collisions: dynamics.rule must stay " +
                defaults.dynamics.rule + " and dynamics.tc_time 0");
  if (d.bd_potential == BdPotential::pseudo_hard_sphere)
    for (const char* key : {"bd_exponent", "bd_epsilon_over_kT", "bd_cutoff"})
      unused(key, "with dynamics.bd_potential = pseudo-hard-sphere (Mie 50/49 at kT = 1.5 epsilon, fixed)");
  // Time origins on the time-step grid, so that every origin is a frame time of the trajectory.
  if (!covered("produce.duration") || !covered("produce.n_origins")) return;
  const double spacing = c.produce.duration / static_cast<double>(c.produce.n_origins);
  const double steps = spacing / d.bd_time_step;
  if (!(steps >= 1.0 - 1e-9) || std::abs(steps - std::round(steps)) > 1e-9 * steps)
    config_fail("produce.duration / produce.n_origins = " + format_real(spacing) +
                " must be a multiple of dynamics.bd_time_step = " + format_real(d.bd_time_step) +
                " (the time origins lie on the time-step grid)");
}

// Whether every key of the section is covered.
bool covers_section(const ParameterFilter& covered, std::string_view section) {
  const std::vector<std::string> keys = keys_of(section);
  return std::all_of(keys.begin(), keys.end(),
                     [&](const std::string& key) { return covered(std::string(section) + "." + key); });
}

void validate_start(const Config& c) {
  const double phi = c.system.packing_fraction;
  const std::string phi_text = "phi = " + format_real(phi);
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
}

// Collision rule (core/collision_rule_table.hpp): parameters the rule does not read must keep
// their defaults, and values the rule cannot take.
void validate_rule(const Config& c, const ParameterFilter& covered) {
  const RuleDescription& rule = *find_collision_rule(c.dynamics.rule);  // checked above
  std::vector<std::string> used;
  for (const char* key : rule.keys) used.emplace_back(key);
  const Config defaults;
  for (const RuleParameterDescription& parameter : rule_parameter_table()) {
    if (rule.reads(parameter.key)) continue;
    const std::string name = std::string("dynamics.") + parameter.key;
    const std::string value = get_value(c, name), def = get_value(defaults, name);
    if (value != def) {
      std::string msg = name + " = " + value + " has no effect with dynamics.rule = " + rule.name + " (";
      msg += used.empty() ? std::string("it takes no parameters") : "it uses " + join(used, ", ");
      for (const auto& [key, note] : rule.fixed)
        if (std::string_view(key) == parameter.key) msg += std::string("; ") + note;
      msg += "); remove it or choose another rule";
      config_fail(msg);
    }
  }
  if (rule.check)
    if (const std::string problem = rule.check(c.dynamics); !problem.empty())
      config_fail("dynamics." + problem);
  validate_brownian_dynamics(c, defaults, covered);
}

}  // namespace

void validate(const Config& c) {
  validate(c, [](std::string_view) { return true; });
}

void validate(const Config& c, const ParameterFilter& covered) {
  for (const Param& p : registry()) {
    if (!covered(p.info.name)) continue;
    try {
      p.check(c);
    } catch (const ValueError& e) {
      config_fail(p.info.name + ": " + e.what());
    }
  }
  if (covered("system.n_particles") && covered("system.packing_fraction") && covers_section(covered, "init"))
    validate_start(c);
  if (covers_section(covered, "dynamics")) validate_rule(c, covered);
  // Equilibration and production times.
  if (covered("equilibrate.check_interval") && covered("equilibrate.max_time") &&
      c.equilibrate.check_interval > c.equilibrate.max_time)
    config_fail("equilibrate.check_interval = " + format_real(c.equilibrate.check_interval) +
                " is longer than equilibrate.max_time = " + format_real(c.equilibrate.max_time));
  if (covered("produce.min_lag") && covered("produce.duration") && !(c.produce.min_lag < c.produce.duration))
    config_fail("produce.min_lag = " + format_real(c.produce.min_lag) +
                " must be shorter than produce.duration = " + format_real(c.produce.duration));
  if (covered("produce.observable_interval") && covered("produce.duration") &&
      c.produce.observable_interval > c.produce.duration)
    config_fail("produce.observable_interval = " + format_real(c.produce.observable_interval) +
                " is longer than produce.duration = " + format_real(c.produce.duration));
}

}  // namespace edbd::cli
