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

// sort_along_z_curve renumbers whole particles: the same particles (every array moved together), in
// an order whose neighbours are close in id, and a second sort changes nothing (stable, sorted).
TEST_CASE("init: sorting along a Z-curve renumbers whole particles and brings neighbours together", "[init]") {
  const std::size_t n = 2000;
  ParticleState s = ParticleState::uniform(n, 0.7, 2.3, 0.4);
  for (std::size_t i = 0; i < n; i += 3) s.radius[i] = 0.9, s.mass[i] = 5.1, s.inertia[i] = 1.0 + i;
  const Box box = place_randomly(s, 0.2, 7);
  assign_maxwell_boltzmann(s, 1.0, 8);
  assign_random_orientations(s, 9);
  for (std::size_t i = 0; i < n; ++i) s.local_time[i] = 0.5 * i, s.image[i] = {int32_t(i), -int32_t(i), 3};
  // Fraction of the pairs within 1.2 contact distances whose ids differ by less than 64.
  const auto near_in_id = [&](const ParticleState& p) {
    std::size_t pairs = 0, close = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (box.minimum_image(p.position[i] - p.position[j]).norm() < 1.2 * (p.radius[i] + p.radius[j]))
          ++pairs, close += j - i < 64;
    return static_cast<double>(close) / static_cast<double>(pairs);
  };
  const ParticleState before = s;
  sort_along_z_curve(s, box);
  REQUIRE(s.size() == n);
  std::vector<bool> taken(n, false);
  for (std::size_t k = 0; k < n; ++k) {  // each particle k is one of before, with all its data
    std::size_t i = 0;
    while (i < n && !(before.position[i] == s.position[k])) ++i;
    REQUIRE(i < n);
    CHECK_FALSE(taken[i]);
    taken[i] = true;
    CHECK(before.velocity[i] == s.velocity[k]);
    CHECK(before.local_time[i] == s.local_time[k]);
    CHECK(before.image[i] == s.image[k]);
    CHECK(before.radius[i] == s.radius[k]);
    CHECK(before.mass[i] == s.mass[k]);
    CHECK(before.inertia[i] == s.inertia[k]);
    CHECK(before.spin[i] == s.spin[k]);
    CHECK(before.orientation[i].coeffs() == s.orientation[k].coeffs());
  }
  // Random insertion: about 2 * 64 / N = 6 % of the close pairs by chance; in Z-curve order most.
  const double random_order = near_in_id(before), z_order = near_in_id(s);
  INFO("close pairs within 64 ids: random insertion " << random_order << ", Z-curve " << z_order);
  CHECK(random_order < 0.1);
  CHECK(z_order > 0.5);
  const ParticleState once = s;
  sort_along_z_curve(s, box);
  CHECK(s.position == once.position);
}

TEST_CASE("init: renumbering refuses an order that is not a permutation, leaving the state", "[init]") {
  ParticleState s = ParticleState::uniform(4, 0.5, 1.0, 0.4);
  for (std::size_t i = 0; i < 4; ++i) s.position[i] = Vec3(double(i), 0.0, 0.0);
  const ParticleState before = s;
  for (const std::vector<uint32_t>& bad : {std::vector<uint32_t>{0, 1, 1, 3}, {0, 1, 2}, {0, 1, 2, 4}, {0, 1, 2, 3, 0}, {}})
    CHECK_THROWS_WITH(renumber_particles(s, bad), Catch::Contains("not a permutation"));
  CHECK(s.position == before.position);
  renumber_particles(s, {3, 2, 1, 0});
  CHECK(s.position[0] == before.position[3]);
  CHECK(s.position[3] == before.position[0]);
}
