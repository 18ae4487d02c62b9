#pragma once
// Compression by event-driven growth of the spheres (Lubachevsky and Stillinger 1990; physics.md
// sec. 5): in the fixed start box every radius grows linearly in time, a_i(t) = a_i (1 + g t)
// (unequal sizes keep their ratios), with exact event-driven collisions of the growing spheres
// (prediction.hpp, predict_growing_collision), near-neighbour lists whose reach includes the
// growth up to the next global list rebuild, and the velocities rescaled to kT every few
// collisions per particle (the growth heats the system). Growth stops a hair (1e-9 relative)
// beyond the target; the state is then mapped onto the exact box of the target phi with the
// original radii, which can only widen every gap, and checked for overlaps.
//
// Cost: O(1) per event (bucket calendar, event_calendar.hpp), O(N) per rescale and per global
// list rebuild; the number of collisions is about N times the collision rate per particle
// integrated over the growth time, ~ (sigma_end - sigma_start) / (g sigma_start).
#include <cstdint>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "core/vec.hpp"

namespace edbd {

struct GrowthCompressionOptions {
  double growth_rate = 0.0;                      // g in a_i(t) = a_i (1 + g t), 1/time; > 0
  double kT = 1.0;                               // velocities are rescaled to this temperature
  double rescale_collisions_per_particle = 2.0;  // collisions per particle between rescales
  double neighbour_skin = 0.3;                   // list skin, in final largest contact distances
  double max_collisions_per_particle = 1e5;      // give up (jammed) after this many
};

struct GrowthCompressionResult {
  Box box;                  // the exact box of the target phi
  uint64_t collisions = 0;
  uint64_t rescales = 0;    // velocity rescalings to kT
  uint64_t list_epochs = 0; // global rebuilds of the neighbour lists
  double growth_time = 0.0; // duration of the growth
};

// Growth rate g for which the largest contact distance grows at `rate_over_thermal` times the
// thermal speed sqrt(kT/m) (m the mass of the largest sphere): d sigma_max/dt = 2 a_max g.
double growth_rate_for(const ParticleState& s, double kT, double rate_over_thermal);

// s must be a non-overlapping configuration in `box` with velocities set (all at one local
// time); on return it holds the compressed configuration with its own radii, masses, spins and
// orientations, positions folded into the returned box, local times 0 and velocities rescaled to
// translational kinetic energy (3/2)(N - 1) kT. Throws std::invalid_argument for a target outside
// (phi_start, 0.74) or bad options, and when the compression jams (collision limit reached).
GrowthCompressionResult compress_by_growth(ParticleState& s, const Box& box, double phi_target,
                                           const GrowthCompressionOptions& options);

// The Lubachevsky-Stillinger collision of smooth spheres whose contact distance grows at
// sigma_rate: elastic in the frame of the growing surfaces. With n = (r_i - r_j)/|r_i - r_j| and
// u = (v_i - v_j).n, the normal relative velocity becomes u' = sigma_rate + max(sigma_rate - u,
// 1e-6 sigma_rate) >= sigma_rate (the pair separates faster than its contact distance grows; the
// floor only matters for grazing pairs at rounding level). Returns the impulse dp on i (-dp on j):
// dp = mu (u' - u) n, mu = m_i m_j / (m_i + m_j).
Vec3 growing_collision_impulse(const Vec3& n, const Vec3& v_i, const Vec3& v_j, double m_i, double m_j,
                               double sigma_rate);

}  // namespace edbd
