#include "base/number_text.hpp"
#include "core/growth_compression.hpp"
#include "core/initial_state.hpp"
#include "core/random.hpp"
#include "pipeline/stages.hpp"

namespace edbd::pipeline {

io::StateFile initial_state(const cli::Invocation& invocation) {
  const cli::Config& config = invocation.config;
  const uint64_t seed = stage_seed(config.run.seed, RunStage::init);
  const double phi = config.system.packing_fraction;
  ParticleState particles = cli::make_particles(config);
  // The engine needs a box of at least ~4 contact distances (its neighbour search): say so
  // before writing a state that no later stage could run.
  const double edge = box_for_packing_fraction(sphere_volume(particles), phi).edge;
  if (edge < 4.1 * 2.0 * config.system.radius)
    throw cli::ConfigError("box edge L = " + format_real(edge) +
                           " is below 4.1 contact distances: use more particles or a lower "
                           "system.packing_fraction");
  Box box(1.0);
  switch (config.init.method) {
    case cli::InitMethod::fcc:
      box = place_on_fcc_lattice(particles, phi, seed, config.init.fcc_displacement);
      assign_maxwell_boltzmann(particles, config.system.kT, seed + 1);
      break;
    case cli::InitMethod::random:
      box = place_randomly(particles, phi, seed, config.init.random_max_attempts);
      assign_maxwell_boltzmann(particles, config.system.kT, seed + 1);
      break;
    case cli::InitMethod::compress: {
      const double start = std::min(phi, config.init.compress_initial_packing_fraction);
      box = place_randomly(particles, start, seed, config.init.random_max_attempts);
      assign_maxwell_boltzmann(particles, config.system.kT, seed + 1);
      if (phi > start) {
        invocation.log() << invocation.program << ": compressing from phi = " << start << " to "
                         << phi << "\n";
        box = compress_by_growth(particles, box, phi, cli::compression_options(config)).box;
      }
      break;
    }
  }
  // Random insertion numbers particles in random order in space (the lattice is in Z-curve order).
  if (config.init.method != cli::InitMethod::fcc) sort_along_z_curve(particles, box);
  assign_random_orientations(particles, seed + 2);
  io::StateFile state;
  state.particles = std::move(particles);
  state.box_edge = box.edge;
  state.time = 0.0;
  state.provenance = provenance(invocation);
  return state;
}

int init(const cli::Invocation& invocation) {
  check_memory(invocation);  // before anything is allocated
  const io::OutputLock lock = claim_outputs(invocation, {{"--output", invocation.output}}, {});
  io::write_state_file(invocation.output, initial_state(invocation));
  invocation.log() << invocation.program << ": wrote " << invocation.output << "\n";
  return 0;
}

}  // namespace edbd::pipeline
