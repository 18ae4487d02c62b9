// Builders of the engine's option types from a validated config.
#include <algorithm>
#include <cmath>

#include "cli/config.hpp"
#include "core/collision_rule_table.hpp"
#include "core/mechanics.hpp"
#include "core/random.hpp"

namespace edbd::cli {

namespace {

// validate() of the parameters of these sections only (a builder checks what it reads).
void validate_sections(const Config& config, std::vector<std::string_view> sections) {
  validate(config, [sections](std::string_view name) {
    return std::find(sections.begin(), sections.end(), name.substr(0, name.find('.'))) != sections.end();
  });
}

}  // namespace

CollisionRule collision_rule(const Config& config) {
  validate_sections(config, {"system", "dynamics"});
  const CollisionRule rule = find_collision_rule(config.dynamics.rule)->build(config.dynamics);
  const SystemConfig& s = config.system;
  const double inertia = moment_of_inertia(config);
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
  o.seed = stage_seed(config.run.seed, RunStage::produce);
  o.neighbour_skin = config.dynamics.neighbour_skin;
  return o;
}

SimulationOptions equilibration_options(const Config& config) {
  if (config.equilibrate.dynamics == EquilibrationDynamics::production) {
    SimulationOptions o = simulation_options(config);
    o.seed = stage_seed(config.run.seed, RunStage::equilibrate);
    return o;
  }
  // Smooth elastic Newtonian dynamics: of the dynamics section only the neighbour skin is read.
  validate_sections(config, {"system", "equilibrate"});
  SimulationOptions o;
  o.rule = SmoothRule{1.0};
  o.kT = config.system.kT;
  o.translational_redraw_interval = infinity;
  o.rotational_redraw_interval = infinity;
  o.tc_time = 0.0;
  o.seed = stage_seed(config.run.seed, RunStage::equilibrate);
  o.neighbour_skin = config.dynamics.neighbour_skin;
  return o;
}

GrowthCompressionOptions compression_options(const Config& config) {
  validate_sections(config, {"system", "init"});
  GrowthCompressionOptions o;
  // d sigma/dt = rate sqrt(kT/m) with sigma = 2 a: g = rate sqrt(kT/m) / (2 a).
  o.growth_rate = config.init.compress_growth_rate * std::sqrt(config.system.kT / config.system.mass) /
                  (2.0 * config.system.radius);
  o.kT = config.system.kT;
  o.rescale_collisions_per_particle = config.init.compress_collisions_per_rescale;
  o.max_collisions_per_particle = config.init.compress_max_collisions_per_particle;
  return o;
}

double moment_of_inertia(const Config& config) {
  return edbd::moment_of_inertia(config.system.inertia_factor, config.system.mass, config.system.radius);
}

ParticleState make_particles(const Config& config) {
  validate_sections(config, {"system"});
  return ParticleState::uniform(config.system.n_particles, config.system.radius, config.system.mass,
                                config.system.inertia_factor);
}

}  // namespace edbd::cli
