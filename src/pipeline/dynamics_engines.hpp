#pragma once
// The two engines a stage program can drive (dynamics.method): the event-driven Simulation and the
// time-stepping bd::BrownianDynamics. The stage code is written once (templates over the engine);
// these overloads are all it needs beyond what both engines share (time, size, box, position,
// unwrapped_position, snapshot).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>
#include <vector>

#include "bd/brownian_dynamics.hpp"
#include "cli/config.hpp"
#include "core/random.hpp"
#include "core/simulation.hpp"
#include "io/state_file.hpp"
#include "pipeline/chunked_run.hpp"

namespace edbd::pipeline {

// Options of the Brownian dynamics engine for `stage` ("equilibrate" or "produce", whose seed it
// takes) and these particles: the config's potential, time step and integrator, and the free
// diffusion coefficients of the event-driven bath, D_t = kT dt_t / (2 m), D_r = kT dt_r / (2 I)
// (physics.md sections 4 and 8), so that both methods simulate the same colloids.
bd::BrownianOptions brownian_dynamics_options(const cli::Config& config, const ParticleState& particles,
                                              RunStage stage);

// A fresh engine at the input state (all particles at one time), or the checkpointed engine.
bd::BrownianDynamics start_brownian_dynamics(const io::StateFile& state, const bd::BrownianOptions& options);

// The observables of a Brownian dynamics checkpoint (its engine state beside the particles).
std::map<std::string, double> brownian_dynamics_checkpoint_observables(const bd::BrownianDynamics& sim);
bool is_brownian_dynamics_checkpoint(const io::StateFile& state);

// Runs to t_end in chunks of about 2^20 particle steps (a fraction of a second), calling `between`
// after each; the trajectory is that of one run_until(t_end).
template <class F>
void run_chunked(bd::BrownianDynamics& sim, double t_end, F&& between) {
  const uint64_t chunk = std::max<uint64_t>(1, (uint64_t{1} << 20) / std::max<std::size_t>(1, sim.size()));
  const uint64_t target = sim.step_at(t_end);
  while (sim.step() + chunk < target) {
    sim.run_steps(chunk);
    between();
  }
  sim.run_until(t_end);
  between();
}

// The events of the progress lines: collisions, or particle steps.
inline uint64_t events(const Simulation& sim) { return sim.counters().collisions; }
inline uint64_t events(const bd::BrownianDynamics& sim) { return sim.step() * sim.size(); }

// Kinetic energies per particle; overdamped dynamics has no velocities (NaN).
inline double translational_energy_per_particle(const Simulation& sim) {
  return sim.translational_kinetic_energy() / static_cast<double>(sim.size());
}
inline double rotational_energy_per_particle(const Simulation& sim) {
  return sim.rotational_kinetic_energy() / static_cast<double>(sim.size());
}
inline double translational_energy_per_particle(const bd::BrownianDynamics&) {
  return std::numeric_limits<double>::quiet_NaN();
}
inline double rotational_energy_per_particle(const bd::BrownianDynamics&) {
  return std::numeric_limits<double>::quiet_NaN();
}

// The time integral of the virial sum_{i<j} r_ij . F_ij since the engine started, so that
// Z = 1 + (difference over a time span) / (3 N kT span) (physics.md sections 6 and 8):
// collisions' impulses, or the forces at every step (rectangle rule on the step grid).
inline double virial_integral(const Simulation& sim) { return sim.counters().virial; }
inline double virial_integral(const bd::BrownianDynamics& sim) {
  return sim.counters().virial_sum * sim.options().time_step;
}

// The particles' radii and masses (the H5MD setup).
inline const ParticleState& particle_state(const bd::BrownianDynamics& sim) { return sim.state(); }
inline ParticleState particle_state(const Simulation& sim) { return sim.snapshot(); }

}  // namespace edbd::pipeline
