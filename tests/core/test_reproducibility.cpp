// Bitwise reproducibility of Brownian rough runs (physics.md sec. 4; simulation.hpp promises that
// splitting a run into several run_until calls gives bitwise the same trajectory, and that
// observation never changes it):
//  - same seed and configuration: bitwise the same positions, velocities, spins, orientations;
//  - run_until(T) split into many pieces, including pieces ending exactly on translational and
//    rotational redraw times: bitwise the same state;
//  - observation calls interleaved between the pieces: bitwise the same state;
//  - a different seed: a different state.
// System: binary mixture (a, m, k) = (0.8, 1.7, 0.3) / (0.6, 1.1, 0.45), N = 256, phi = 0.3,
// Coulomb friction mu = 0.5 (e_n = 1), dt_t = 0.05 t0, dt_r = 0.3 dt_t, kT = 0.65.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/collision_rules.hpp"
#include "core/initial_state.hpp"
#include "core/particles.hpp"
#include "core/simulation.hpp"
#include "support/systems.hpp"

using namespace edbd;
using namespace edbd::test_support;

namespace {

constexpr double kT = 0.65;

Simulation make_run(uint64_t redraw_seed) {
  ParticleState s = rough_mixture(256);
  const Box box = fcc_start(s, 0.3, kT, 901);
  SimulationOptions options;
  options.kT = kT;
  options.rule = coulomb_rule(0.5, 1.0);
  const double t0 = 0.8 * std::sqrt(1.7 / kT);
  options.translational_redraw_interval = 0.05 * t0;
  options.rotational_redraw_interval = 0.3 * options.translational_redraw_interval;
  options.seed = redraw_seed;
  return Simulation(std::move(s), box, options);
}

// Number of particles whose observable state differs in any bit (and whether time differs).
int differing(const Simulation& a, const Simulation& b) {
  if (a.time() != b.time() || a.counters().collisions != b.counters().collisions) return -1;
  int d = 0;
  for (uint32_t i = 0; i < a.size(); ++i)
    d += !(a.position(i) == b.position(i) && a.unwrapped_position(i) == b.unwrapped_position(i) &&
           a.velocity(i) == b.velocity(i) && a.spin(i) == b.spin(i) &&
           a.orientation(i).coeffs() == b.orientation(i).coeffs());
  return d;
}

// Piece ends: exact translational redraw times k dt_t, exact rotational redraw times j dt_r
// (computed as the engine does, index * interval), and times in between, sorted, < t_end.
std::vector<double> piece_ends(const Simulation& sim, double t_end) {
  const double dt_t = sim.options().translational_redraw_interval;
  const double dt_r = sim.options().rotational_redraw_interval;
  std::vector<double> ends;
  for (int k = 1; k * dt_t < t_end; k += 7) ends.push_back(static_cast<double>(k) * dt_t);
  for (int j = 2; j * dt_r < t_end; j += 11) ends.push_back(static_cast<double>(j) * dt_r);
  for (double x = 0.0123 * t_end; x < t_end; x += 0.0371 * t_end) ends.push_back(x);
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  return ends;
}

}  // namespace

TEST_CASE("reproducibility: Brownian rough runs are bitwise reproducible, split or observed",
          "[reproducibility]") {
  Simulation a = make_run(77);
  const double t_end = 300 * a.options().translational_redraw_interval;
  a.run_until(t_end);
  INFO("run A: " << a.counters().collisions << " collisions, " << a.counters().translational_redraws
                 << " translational redraws");
  REQUIRE(a.counters().collisions > 1000);  // the rough rule acts on (lazily redrawn) spins

  SECTION("same seed and configuration") {
    Simulation b = make_run(77);
    b.run_until(t_end);
    CHECK(differing(a, b) == 0);
  }
  SECTION("split into pieces, some ending exactly on redraw times") {
    Simulation c = make_run(77);
    const std::vector<double> ends = piece_ends(c, t_end);
    INFO(ends.size() << " pieces");
    CHECK(ends.size() > 50);
    for (double t : ends) c.run_until(t);
    c.run_until(t_end);
    CHECK(differing(a, c) == 0);
  }
  SECTION("observation calls interleaved between the pieces") {
    Simulation d = make_run(77);
    double sink = 0.0;
    for (double t : piece_ends(d, t_end)) {
      d.run_until(t);
      for (uint32_t i = 0; i < d.size(); i += 3) {
        sink += d.orientation(i).w() + d.spin(i).x() + d.position(i).y() + d.unwrapped_position(i).z();
      }
      sink += d.rotational_kinetic_energy() + d.translational_kinetic_energy() + d.min_separation_ratio() +
              d.total_momentum().x();
    }
    d.run_until(t_end);
    CHECK(std::isfinite(sink));
    CHECK(differing(a, d) == 0);
  }
  SECTION("a different seed gives a different state") {
    Simulation e = make_run(78);
    e.run_until(t_end);
    int changed = 0;
    for (uint32_t i = 0; i < e.size(); ++i)
      changed += !(e.velocity(i) == a.velocity(i)) && !(e.spin(i) == a.spin(i)) &&
                 !(e.position(i) == a.position(i)) && !(e.orientation(i).coeffs() == a.orientation(i).coeffs());
    CHECK(changed == static_cast<int>(e.size()));
    CHECK(differing(a, e) != 0);  // the comparison itself can detect a difference
  }
}
