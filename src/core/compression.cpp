#include "core/compression.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/initial_state.hpp"
#include "core/simulation.hpp"

namespace edbd {

CompressionResult compress(ParticleState& s, const Box& box, double phi_target,
                           const CompressionOptions& options) {
  const double volume = sphere_volume(s);
  double phi = volume / box.volume();
  if (!(phi_target > 0.0) || !(phi_target < 0.74))
    throw std::invalid_argument("target packing fraction must lie in (0, 0.74)");
  if (phi_target < phi) throw std::invalid_argument("compression target below the start packing fraction");
  if (!(options.collisions_per_particle > 0.0) || !(options.gap_fraction > 0.0) ||
      !(options.gap_fraction < 1.0))
    throw std::invalid_argument("compression: collisions per step must be positive, gap fraction in (0,1)");
  CompressionResult result{box, 0};
  const auto collisions = static_cast<uint64_t>(options.collisions_per_particle * s.size());
  for (; phi < phi_target; ++result.steps) {
    if (result.steps == options.max_steps)
      throw std::invalid_argument("compression stalled at phi = " + std::to_string(phi) +
                                  " after " + std::to_string(result.steps) +
                                  " steps (jammed?) short of the target " + std::to_string(phi_target));
    Simulation sim(s, result.box, SimulationOptions{});
    sim.run_collisions(collisions);
    // Stop half a mean free time after the last collision, not at it (where a pair touches).
    sim.run_until(sim.time() * (1.0 + 0.5 / options.collisions_per_particle));
    const double closest = sim.min_separation_ratio();  // >= 1
    const double wanted = std::cbrt(phi_target / phi);
    double shrink = std::min(wanted, 1.0 + options.gap_fraction * (closest - 1.0));
    const bool last = shrink == wanted;
    // The last shrink lands on the box of the target exactly (the same edge as any other start
    // at this phi, bit for bit), not on the rounded product of the shrinks.
    const Box next = last ? box_for_packing_fraction(volume, phi_target) : Box(result.box.edge / shrink);
    if (last) shrink = result.box.edge / next.edge;
    result.box = next;
    for (uint32_t i = 0; i < s.size(); ++i) {
      s.position[i] = result.box.wrap(sim.position(i) / shrink);
      s.velocity[i] = sim.velocity(i);
      s.local_time[i] = 0.0;
      s.image[i] = {0, 0, 0};
    }
    phi = last ? phi_target : volume / result.box.volume();
  }
  return result;
}

}  // namespace edbd
