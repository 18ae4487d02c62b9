// Compression route to dense and glassy states (physics.md sec. 5).
#include <catch2/catch.hpp>

#include "core/compression.hpp"
#include "core/initial_state.hpp"
#include "core/simulation.hpp"

using namespace edbd;

TEST_CASE("compression: reaches freezing and glassy packing fractions without overlaps", "[compression][slow]") {
  for (const double target : {0.494, 0.56}) {
    ParticleState s = ParticleState::uniform(500, 0.9, 1.3, 0.4);
    for (uint32_t i = 0; i < s.size(); i += 3) s.radius[i] = 0.8, s.inertia[i] = 0.4 * 1.3 * 0.64;
    const Box start = place_randomly(s, 0.25, 5);
    assign_maxwell_boltzmann(s, 0.7, 6);
    const CompressionResult r = compress(s, start, target);
    INFO("target " << target << " reached in " << r.steps << " steps");
    CHECK(sphere_volume(s) / r.box.volume() == Approx(target).epsilon(1e-12));
    // The box is exactly the one of the target (as for any start at this phi): the systems of an
    // ensemble then share their wave vectors bit for bit.
    CHECK(r.box.edge == box_for_packing_fraction(sphere_volume(s), target).edge);
    Simulation sim(s, r.box, SimulationOptions{});  // throws on overlap
    CHECK(sim.min_separation_ratio() >= 1.0 - 1e-9);
    CHECK(r.steps > 1);
  }
}

TEST_CASE("compression: bad targets and stalls give clear errors", "[compression]") {
  ParticleState s = ParticleState::uniform(108, 1.0, 1.0, 0.4);
  const Box start = place_randomly(s, 0.2, 5);
  assign_maxwell_boltzmann(s, 1.0, 6);
  CHECK_THROWS_WITH(compress(s, start, 0.1), Catch::Contains("below the start"));
  CHECK_THROWS_WITH(compress(s, start, 0.8), Catch::Contains("(0, 0.74)"));
  CompressionOptions few;
  few.max_steps = 3;
  CHECK_THROWS_WITH(compress(s, start, 0.6, few), Catch::Contains("stalled"));
}
