#pragma once
// Compressibility factor from the cumulative collision virial of a trajectory (physics.md
// sec. 6): Z = 1 + dW / (3 N kT dt) over blocks of frames, with the block standard error; the
// collision rate per particle from the cumulative collision count, over the same blocks.
#include <vector>

namespace edbd::analysis {

struct BlockEstimate {
  double mean = 0.0;
  double error = 0.0;  // standard error from the spread of the block values
  int blocks = 0;
};

// times, cumulative virial W(t) and kT(t) per frame (kT of the bath, or the kinetic
// temperature in Newtonian runs: its block average is used); n_blocks equal-time blocks whose
// ends are the frames nearest to the block boundaries.
BlockEstimate compressibility_factor(const std::vector<double>& times, const std::vector<double>& virial,
                                     const std::vector<double>& kT, double n_particles, int n_blocks = 10);

// Collisions per particle and unit time, Gamma = 2 dC / (N dt) (each collision involves two
// particles), over the same blocks from the cumulative collision count C(t). For hard spheres in
// equilibrium Gamma = 4 rho sigma^2 g(sigma+) sqrt(pi kT / m) (Enskog; physics.md sec. 6); the
// mean free time is 1 / Gamma.
BlockEstimate collision_rate(const std::vector<double>& times, const std::vector<double>& collisions,
                             double n_particles, int n_blocks = 10);

}  // namespace edbd::analysis
