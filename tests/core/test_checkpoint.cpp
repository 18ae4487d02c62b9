// Checkpoint and resume: a resumed run continues bit for bit (no saved generator state needed).
#include <catch2/catch.hpp>

#include "core/initial_state.hpp"
#include "core/simulation.hpp"

using namespace edbd;

namespace {

Simulation make_system(const SimulationOptions& options) {
  ParticleState s = ParticleState::uniform(256, 0.8, 1.7, 0.3);
  for (uint32_t i = 0; i < s.size(); i += 2) s.radius[i] = 0.6, s.mass[i] = 1.1, s.inertia[i] = 0.35 * 1.1 * 0.36;
  const Box box = place_on_fcc_lattice(s, 0.4, 11);
  assign_maxwell_boltzmann(s, 0.65, 12);
  assign_random_orientations(s, 13);
  return Simulation(std::move(s), box, options);
}

void require_identical(const Simulation& a, const Simulation& b) {
  REQUIRE(a.time() == b.time());
  REQUIRE(a.counters().collisions == b.counters().collisions);
  REQUIRE(a.counters().virial == b.counters().virial);
  for (uint32_t i = 0; i < a.size(); ++i) {
    REQUIRE(a.unwrapped_position(i) == b.unwrapped_position(i));
    REQUIRE(a.velocity(i) == b.velocity(i));
    REQUIRE(a.spin(i) == b.spin(i));
    REQUIRE(a.orientation(i).coeffs() == b.orientation(i).coeffs());
  }
}

}  // namespace

TEST_CASE("checkpoint: resumed runs are bitwise identical to uninterrupted ones", "[checkpoint]") {
  SimulationOptions newtonian_rough;
  newtonian_rough.rule = coulomb_rule(0.3, 0.9);
  newtonian_rough.tc_time = 1e-3;
  SimulationOptions brownian_rough;
  brownian_rough.rule = coulomb_rule(0.5, 1.0);
  brownian_rough.kT = 0.65;
  brownian_rough.translational_redraw_interval = 0.01;
  brownian_rough.rotational_redraw_interval = 0.003;
  brownian_rough.seed = 99;
  const SimulationOptions newtonian_smooth{};
  for (const auto& options : {newtonian_smooth, newtonian_rough, brownian_rough}) {
    Simulation straight = make_system(options);
    straight.run_until(3.0);
    Simulation first = make_system(options);
    first.run_until(1.234);
    Simulation second = Simulation::resume(first.checkpoint(), options);
    second.run_until(2.0);  // a redraw time for the Brownian case
    Simulation third = Simulation::resume(second.checkpoint(), options);
    third.run_until(3.0);
    REQUIRE(straight.counters().collisions > 500);  // not a trivial run
    require_identical(straight, third);
  }
}

TEST_CASE("checkpoint: inconsistent states are rejected", "[checkpoint]") {
  const SimulationOptions options{};
  Simulation sim = make_system(options);
  sim.run_until(0.5);
  EngineState truncated = sim.checkpoint();
  truncated.neighbour_ids.pop_back();
  CHECK_THROWS_WITH(Simulation::resume(truncated, options), Catch::Contains("inconsistent checkpoint"));
  EngineState bad_partner = sim.checkpoint();
  bad_partner.event_partner[3] = 100000;
  CHECK_THROWS_WITH(Simulation::resume(bad_partner, options), Catch::Contains("partner out of range"));
  SimulationOptions brownian = options;
  brownian.translational_redraw_interval = 0.01;
  CHECK_THROWS_WITH(Simulation::resume(sim.checkpoint(), brownian), Catch::Contains("horizon"));
  EngineState overlapping = sim.checkpoint();
  overlapping.particles.position[1] = overlapping.particles.position[0];
  overlapping.particles.local_time[1] = overlapping.particles.local_time[0];
  overlapping.particles.velocity[1] = overlapping.particles.velocity[0];
  CHECK_THROWS(Simulation::resume(overlapping, options));
}
