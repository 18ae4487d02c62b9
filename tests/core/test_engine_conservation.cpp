// Conservation laws of the Newtonian smooth elastic engine (physics.md sections 1-3, 7):
// total momentum and kinetic energy constant to rounding, spins untouched by smooth collisions,
// and no pair ever closer than sigma (1 - 1e-10), over 10^6 collisions.
//
// Parameters are deliberately not unity: radius 0.7, mass 2.3, kT 0.6, and a binary mixture with
// radii 0.5/0.7, masses 1/3 and inertia factor 0.4.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/initial_state.hpp"
#include "core/particles.hpp"
#include "core/simulation.hpp"
#include "support/systems.hpp"

using namespace edbd;
using namespace edbd::test_support;

namespace {

constexpr double kT = 0.6;

ParticleState monodisperse(std::size_t n) { return ParticleState::uniform(n, 0.7, 2.3, 0.4); }

void check_conservation(ParticleState s, double phi, uint64_t seed) {
  const Box box = fcc_start(s, phi, kT, seed);
  double momentum_scale = 0.0;  // sum_i m_i |v_i|, the scale of momentum rounding
  for (std::size_t i = 0; i < s.size(); ++i) momentum_scale += s.mass[i] * s.velocity[i].norm();
  SimulationOptions options;
  options.kT = kT;
  Simulation sim(std::move(s), box, options);
  const Vec3 p0 = sim.total_momentum();
  const double e0 = sim.translational_kinetic_energy();
  const double erot0 = sim.rotational_kinetic_energy();
  // A time between collisions: the mean collision interval of the whole system, measured on
  // a short first leg, times an irrational-ish factor so samples fall between events.
  sim.run_collisions(10000);
  const double dt_between = 0.37 * sim.time() / 10000.0;
  const auto start = std::chrono::steady_clock::now();
  double worst_ratio = infinity, worst_dp = 0.0, worst_de = 0.0;
  int samples = 0;
  for (int k = 0; k < 100; ++k) {
    // Right after a collision (a pair in contact) ...
    sim.run_collisions(10000);
    worst_ratio = std::min(worst_ratio, sim.min_separation_ratio());
    // ... and at a time between events.
    sim.run_until(sim.time() + dt_between);
    worst_ratio = std::min(worst_ratio, sim.min_separation_ratio());
    samples += 2;
    worst_dp = std::max(worst_dp, (sim.total_momentum() - p0).norm());
    worst_de = std::max(worst_de, std::abs(sim.translational_kinetic_energy() - e0));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& c = sim.counters();
  WARN("N = " << sim.size() << ", phi = " << phi << ": " << c.collisions << " collisions in "
              << seconds << " s; max |P - P0| / sum m|v| = " << worst_dp / momentum_scale
              << ", max |E - E0| / E0 = " << worst_de / e0 << ", counters().energy_change / E0 = "
              << c.energy_change / e0 << ", min separation ratio = " << worst_ratio << " ("
              << samples << " samples)");
  REQUIRE(c.collisions >= 1000000);
  CHECK(samples >= 100);
  // Momentum: each collision adds rounding ~ eps |dp| to P; over 1e6 collisions even linear
  // accumulation stays ~1e6 * 2e-16 * (sum m|v|)/N * few < 1e-11 sum m|v|.
  CHECK(worst_dp < 1e-9 * momentum_scale);
  // Energy: each collision rounds the pair energy (~ 4 E0/N) by a few eps; worst-case linear
  // accumulation over 1e6 collisions at N = 500 is ~1e6 * 4 * 2.2e-16 * 4/500 = 7e-12 E0, a
  // random walk ~1e-14 E0. Bound: 1e-10 (physics.md sec. 7 asks constancy to rounding).
  CHECK(worst_de < 1e-10 * e0);
  CHECK(std::abs(c.energy_change) < 1e-10 * e0);
  // Smooth collisions never touch spins (physics.md sec. 3, beta = -1). Bitwise constancy is
  // tested separately below; here only to rounding.
  CHECK(std::abs(sim.rotational_kinetic_energy() - erot0) < 1e-12 * erot0);
  // No pair closer than sigma (1 - 1e-10) (physics.md sec. 7).
  CHECK(worst_ratio >= 1.0 - 1e-10);
  CHECK(worst_ratio < 1.0 + 1e-9);  // and the post-collision samples really had a touching pair
}

}  // namespace

TEST_CASE("engine: smooth elastic run conserves momentum and energy, no overlaps (monodisperse)",
          "[engine][slow]") {
  check_conservation(monodisperse(500), 0.3, 101);
}

TEST_CASE("engine: smooth elastic run conserves momentum and energy, no overlaps (binary mixture)",
          "[engine][slow]") {
  check_conservation(smooth_mixture(500), 0.3, 202);
}

// Smooth collisions (dp parallel to n) must leave every spin bitwise unchanged (physics.md
// sec. 3 and 7: "beta = -1 leaves spins unchanged"), and the engine relies on it:
// Simulation::orientation() rotates the start orientation with the current spin. Storing
// apply_impulse's w' = w - (a/I) n x dp would kick spins by rounding (n x dp = O(eps |dp|)).
TEST_CASE("engine: smooth collisions leave spins bitwise unchanged", "[engine]") {
  ParticleState s = smooth_mixture(256);
  const Box box = place_on_fcc_lattice(s, 0.3, 303);
  assign_maxwell_boltzmann(s, kT, 304);
  const std::vector<Vec3> spins0 = s.spin;
  SimulationOptions options;
  options.kT = kT;
  Simulation sim(std::move(s), box, options);
  sim.run_collisions(20000);
  int changed = 0;
  double worst = 0.0;
  for (uint32_t i = 0; i < sim.size(); ++i) {
    changed += sim.spin(i) != spins0[i];
    worst = std::max(worst, (sim.spin(i) - spins0[i]).norm() / spins0[i].norm());
  }
  INFO(changed << " of " << sim.size() << " spins changed, max relative change " << worst);
  CHECK(worst < 1e-13);  // the kicks are rounding-level (passes) ...
  CHECK(changed == 0);   // ... but the spins should not change at all (fails)
}

// The converse: smooth spheres' translational motion must not depend on their spins at all, not
// even by rounding (a trajectory is chaotic: one ulp of a normal impulse changes it completely).
// Spins scaled by 1.7 and by 0 leave every position and velocity bitwise the same.
TEST_CASE("engine: smooth trajectories are bitwise independent of the spins", "[engine]") {
  ParticleState s = smooth_mixture(256);
  const Box box = place_on_fcc_lattice(s, 0.3, 305);
  assign_maxwell_boltzmann(s, kT, 306);
  std::vector<std::vector<Vec3>> positions, velocities;
  for (const double spin_scale : {1.0, 1.7, 0.0}) {
    ParticleState start = s;
    for (auto& w : start.spin) w *= spin_scale;
    SimulationOptions options;
    options.kT = kT;
    Simulation sim(std::move(start), box, options);
    sim.run_collisions(20000);
    sim.run_until(sim.time());  // bring every particle to one time
    positions.emplace_back(), velocities.emplace_back();
    for (uint32_t i = 0; i < sim.size(); ++i) {
      positions.back().push_back(sim.unwrapped_position(i));
      velocities.back().push_back(sim.velocity(i));
    }
  }
  for (std::size_t k = 1; k < positions.size(); ++k) {
    INFO("spin scale " << (k == 1 ? 1.7 : 0.0));
    CHECK(positions[k] == positions[0]);
    CHECK(velocities[k] == velocities[0]);
  }
}

namespace {

// Two free particles (too far apart to collide) in a box of edge 10: returns the largest
// |unwrapped displacement of particle 0 - v t| over the run.
Simulation two_free_particles(const Vec3& r0, const Vec3& v0) {
  ParticleState s = ParticleState::uniform(2, 0.7, 2.3, 0.4);
  s.position[0] = r0, s.velocity[0] = v0;
  s.position[1] = r0 + Vec3(5.0, 5.0, 5.0), s.velocity[1] = v0;  // same velocity: never meet
  SimulationOptions options;
  options.kT = kT;
  return Simulation(std::move(s), Box(10.0), options);
}

double free_flight_error(const Vec3& r0, const Vec3& v0, double t_end, int samples) {
  Simulation sim = two_free_particles(r0, v0);
  const Vec3 u0 = sim.unwrapped_position(0);
  double worst = 0.0;
  for (int k = 1; k <= samples; ++k) {
    sim.run_until(t_end * k / samples);
    worst = std::max(worst, (sim.unwrapped_position(0) - u0 - v0 * sim.time()).norm());
  }
  return worst;
}

}  // namespace

TEST_CASE("engine: unwrapped positions follow free flight across many box crossings", "[engine]") {
  // Oblique flight through ~40 box lengths per component: many list rebuilds and folds.
  const double err = free_flight_error(Vec3(3.3, 0.2, 9.9), Vec3(-1.7, 2.9, 4.1), 100.0, 1000);
  INFO("max |unwrapped displacement - v t| = " << err);
  CHECK(err < 1e-9);  // positions ~400 in magnitude: rounding ~1e-13 per step, 1e4 steps
}

// Regression: a list rebuild folds a coordinate r < 0 by r += L and --image; for
// -ulp(L)/2 < r < 0 the sum rounds to exactly L, which must count as one more image, not fold
// silently to 0 (the unwrapped position would jump by -L). Particle 0 starts a few ulps below
// skin/2 from the face x = 0 and moves in -x, so its first list exit lands a few ulps below 0.
TEST_CASE("engine: unwrapped position has no jump when a list exit lands just below a face",
          "[engine]") {
  const double half_skin = 0.5 * two_free_particles(Vec3(1, 2, 3), Vec3(-1, 0, 0)).neighbour_skin();
  int jumps = 0;
  double worst = 0.0;
  double x0 = half_skin;
  for (int k = 0; k < 8; ++k) {
    x0 = std::nextafter(x0, 0.0);
    const double err = free_flight_error(Vec3(x0, 2.0, 3.0), Vec3(-1.0, 0.0, 0.0), 0.5, 5);
    jumps += err > 1.0;
    worst = std::max(worst, err);
  }
  INFO(jumps << " of 8 start points give a jump; max error " << worst);
  CHECK(worst < 1e-12);
}
