// Initial velocities and spins (physics.md sec. 1): assign_maxwell_boltzmann sets the
// translational kinetic energy to exactly (3/2)(N - 1) kT with zero total momentum, and the
// rotational one to exactly (3/2) N kT, for unequal masses and moments of inertia too (issue 11,
// item 12: a seed of N = 1372 used to start at T_rot = 0.956 kT).
#include <catch2/catch.hpp>

#include <cstdint>

#include "core/initial_state.hpp"
#include "core/particles.hpp"

using namespace edbd;

TEST_CASE("init: Maxwell-Boltzmann start has exactly T_tr = T_rot = kT", "[init]") {
  const double kT = 0.65;
  const std::size_t n = 1372;
  ParticleState s = ParticleState::uniform(n, 0.7, 2.3, 0.4);
  for (std::size_t i = 0; i < n; i += 3) {  // a third heavier, larger and with another k
    s.mass[i] = 5.1;
    s.radius[i] = 0.9;
    s.inertia[i] = moment_of_inertia(0.3, s.mass[i], s.radius[i]);
  }
  for (const uint64_t seed : {1, 2, 3, 4}) {
    assign_maxwell_boltzmann(s, kT, seed);
    Vec3 momentum = Vec3::Zero();
    double e_tr = 0.0, e_rot = 0.0;  // summed here, not by the ParticleState members under test
    for (std::size_t i = 0; i < n; ++i) {
      momentum += s.mass[i] * s.velocity[i];
      e_tr += 0.5 * s.mass[i] * s.velocity[i].squaredNorm();
      e_rot += 0.5 * s.inertia[i] * s.spin[i].squaredNorm();
    }
    CHECK(s.translational_kinetic_energy() == Approx(e_tr).epsilon(1e-14));
    CHECK(s.rotational_kinetic_energy() == Approx(e_rot).epsilon(1e-14));
    INFO("seed " << seed);
    CHECK(momentum.norm() < 1e-12 * n);
    CHECK(e_tr / (1.5 * (n - 1) * kT) == Approx(1.0).epsilon(1e-13));
    CHECK(e_rot / (1.5 * n * kT) == Approx(1.0).epsilon(1e-13));
  }
}
