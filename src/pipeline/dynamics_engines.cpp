#include "pipeline/dynamics_engines.hpp"

#include <stdexcept>

namespace edbd::pipeline {

bd::BrownianOptions brownian_dynamics_options(const cli::Config& config, const ParticleState& particles,
                                              RunStage stage) {
  cli::validate(config);
  const cli::DynamicsConfig& d = config.dynamics;
  const double kT = config.system.kT;
  bd::BrownianOptions o;
  o.potential = d.bd_potential == cli::BdPotential::pseudo_hard_sphere
                    ? bd::pseudo_hard_sphere(kT / 1.5, kT)  // Jover et al.: kT = 1.5 epsilon
                    : bd::inverse_power_law(static_cast<int>(d.bd_exponent), d.bd_epsilon_over_kT * kT, d.bd_cutoff);
  o.kT = kT;
  o.time_step = d.bd_time_step;
  o.integrator = d.bd_integrator == cli::BdIntegrator::leimkuhler_matthews ? bd::Integrator::leimkuhler_matthews
                                                                           : bd::Integrator::euler_maruyama;
  o.translational_diffusion = bd::event_driven_translational_diffusion(particles, kT, d.dt_t);
  o.rotational_diffusion = bd::event_driven_rotational_diffusion(particles, kT, d.dt_r);
  o.seed = stage_seed(config.run.seed, stage);
  o.neighbour_skin = d.neighbour_skin;
  return o;
}

namespace {
constexpr const char* step_key = "bd_step";
}

bool is_brownian_dynamics_checkpoint(const io::StateFile& state) { return state.observables.count(step_key) > 0; }

std::map<std::string, double> brownian_dynamics_checkpoint_observables(const bd::BrownianDynamics& sim) {
  const bd::BrownianCounters& c = sim.counters();
  return {{step_key, static_cast<double>(sim.step())},
          {"bd_start_time", sim.start_time()},
          {"bd_counted_steps", static_cast<double>(c.steps)},
          {"bd_list_rebuilds", static_cast<double>(c.list_rebuilds)},
          {"bd_virial_sum", c.virial_sum}};
}

bd::BrownianDynamics start_brownian_dynamics(const io::StateFile& state, const bd::BrownianOptions& options) {
  if (is_brownian_dynamics_checkpoint(state)) {
    const auto& o = state.observables;
    bd::BrownianState s;
    s.particles = state.particles;
    s.box_edge = state.box_edge;
    s.start_time = o.at("bd_start_time");
    s.step = static_cast<uint64_t>(o.at(step_key));
    s.counters = {static_cast<uint64_t>(o.at("bd_counted_steps")), static_cast<uint64_t>(o.at("bd_list_rebuilds")),
                  o.at("bd_virial_sum")};
    return bd::BrownianDynamics::resume(std::move(s), options);
  }
  if (state.engine) throw std::invalid_argument("state file: a checkpoint of the event-driven engine");
  for (double t : state.particles.local_time)
    if (t != state.time) throw std::invalid_argument("state file: particles are not all at the file's time");
  return bd::BrownianDynamics(state.particles, Box(state.box_edge), options, state.time);
}

}  // namespace edbd::pipeline
