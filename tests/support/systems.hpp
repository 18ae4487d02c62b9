// Particle systems shared by several core (and io) tests: two-species mixtures, the free dilute
// gas of the Brownian/rotation oracles, and the usual FCC start. Header-only.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/collision_rules.hpp"
#include "core/initial_state.hpp"
#include "core/particles.hpp"
#include "core/random.hpp"
#include "core/simulation.hpp"
#include "theory/hard_sphere_theory.hpp"

namespace edbd::test_support {

// Sites of a perfect FCC lattice of cells^3 cubic cells of side `lattice` (no displacement).
inline std::vector<Vec3> fcc_sites(int cells, double lattice) {
  static const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::vector<Vec3> r;
  for (int z = 0; z < cells; ++z)
    for (int y = 0; y < cells; ++y)
      for (int x = 0; x < cells; ++x)
        for (const auto& b : basis) r.emplace_back(lattice * Vec3(x + b[0], y + b[1], z + b[2]));
  return r;
}

struct Species {
  double radius, mass, k;
  constexpr double inertia() const { return k * mass * radius * radius; }
};

// Equimolar two-species state: species 0 at even, species 1 at odd indices (I = k m a^2).
inline ParticleState two_species(std::size_t n, const Species (&sp)[2]) {
  ParticleState s = ParticleState::uniform(n, sp[0].radius, sp[0].mass, sp[0].k);
  for (std::size_t i = 1; i < n; i += 2) {
    s.radius[i] = sp[1].radius;
    s.mass[i] = sp[1].mass;
    s.inertia[i] = sp[1].inertia();
  }
  return s;
}

// The mixture of the smooth engine tests: (a, m) = (0.5, 1) and (0.7, 3), k = 0.4.
inline constexpr Species smooth_mixture_species[2] = {{0.5, 1.0, 0.4}, {0.7, 3.0, 0.4}};
inline ParticleState smooth_mixture(std::size_t n) { return two_species(n, smooth_mixture_species); }

// The mixture of the rough / Brownian tests: (a, m, k) = (0.8, 1.7, 0.3) and (0.6, 1.1, 0.45).
inline constexpr Species rough_mixture_species[2] = {{0.8, 1.7, 0.3}, {0.6, 1.1, 0.45}};
inline ParticleState rough_mixture(std::size_t n) { return two_species(n, rough_mixture_species); }

// The usual start: FCC lattice at packing fraction phi (seed), Maxwell-Boltzmann velocities and
// spins at kT (seed + 1), random orientations (seed + 2). Returns the box.
inline Box fcc_start(ParticleState& s, double phi, double kT, uint64_t seed) {
  const Box box = place_on_fcc_lattice(s, phi, seed);
  assign_maxwell_boltzmann(s, kT, seed + 1);
  assign_random_orientations(s, seed + 2);
  return box;
}

// Free gas: tiny spheres of two species, (a, m, k) = (8e-4, 1.7, 0.3) and (5e-4, 0.9, 0.5), in a
// box of edge 10 (N = 1000: n = 1, phi ~ 1.4e-9), so dilute that collisions are << 1 per run.
inline constexpr Species free_gas_species[2] = {{8e-4, 1.7, 0.3}, {5e-4, 0.9, 0.5}};
inline constexpr double free_gas_box_edge = 10.0;

// Uniform random positions in the box (place_randomly's insertion grid would have ~1e11 cells at
// this dilution; overlaps are checked by the Simulation constructor), Maxwell-Boltzmann
// velocities and spins at kT, random orientations.
inline Simulation free_gas(std::size_t n, double kT, uint64_t seed, const SimulationOptions& options) {
  ParticleState s = two_species(n, free_gas_species);
  for (std::size_t i = 0; i < n; ++i) {
    RandomStream rng(seed, make_stream_id(RandomPurpose::general, 0), i);
    for (int k = 0; k < 3; ++k) s.position[i][k] = free_gas_box_edge * rng.uniform_closed_open();
  }
  assign_maxwell_boltzmann(s, kT, seed + 1);
  assign_random_orientations(s, seed + 2);
  return Simulation(std::move(s), Box(free_gas_box_edge), options);
}

// Upper estimate of the number of collisions of the free gas in a time span: N/2 particles'
// worth of the dilute ballistic rate n pi sigma^2 <v_rel>, with the largest sigma and the
// smallest reduced mass (in the Brownian mode the flight between redraws, |v| dt ~ 6 sigma,
// is longer than sigma, so the ballistic rate is the relevant one).
inline double expected_free_collisions(std::size_t n, double kT, double span) {
  const double sigma = 2.0 * free_gas_species[0].radius;
  const double mu_min = 0.5 * free_gas_species[1].mass;
  const double density = static_cast<double>(n) / std::pow(free_gas_box_edge, 3);
  const double rate = density * theory::kPi * sigma * sigma * std::sqrt(8.0 * kT / (theory::kPi * mu_min));
  return 0.5 * static_cast<double>(n) * rate * span;
}

// The rough dynamics of the checkpoint / resume tests: Newtonian Coulomb friction (mu = 0.3,
// e_n = 0.9, TC model t_c = 1e-3) and Brownian Coulomb friction (mu = 0.5, e_n = 1, kT = 0.65,
// dt_t = 0.01, dt_r = 0.003, redraw seed 99).
inline SimulationOptions newtonian_rough_options() {
  SimulationOptions o;
  o.rule = coulomb_rule(0.3, 0.9);
  o.tc_time = 1e-3;
  return o;
}
inline SimulationOptions brownian_rough_options() {
  SimulationOptions o;
  o.rule = coulomb_rule(0.5, 1.0);
  o.kT = 0.65;
  o.translational_redraw_interval = 0.01;
  o.rotational_redraw_interval = 0.003;
  o.seed = 99;
  return o;
}

}  // namespace edbd::test_support
