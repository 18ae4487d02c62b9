// Checkpoint and resume: a resumed run continues bit for bit (no saved generator state needed).
#include <catch2/catch.hpp>

#include "core/initial_state.hpp"
#include "core/simulation.hpp"
#include "support/compare.hpp"
#include "support/systems.hpp"

using namespace edbd;
using namespace edbd::test_support;

namespace {

Simulation make_system(const SimulationOptions& options) {
  ParticleState s = ParticleState::uniform(256, 0.8, 1.7, 0.3);
  for (uint32_t i = 0; i < s.size(); i += 2) s.radius[i] = 0.6, s.mass[i] = 1.1, s.inertia[i] = 0.35 * 1.1 * 0.36;
  const Box box = fcc_start(s, 0.4, 0.65, 11);
  return Simulation(std::move(s), box, options);
}

}  // namespace

TEST_CASE("checkpoint: resumed runs are bitwise identical to uninterrupted ones", "[checkpoint]") {
  const SimulationOptions newtonian_rough = newtonian_rough_options();
  const SimulationOptions brownian_rough = brownian_rough_options();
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
