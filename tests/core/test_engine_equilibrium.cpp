// Equilibrium statistical checks of the engine against hard-sphere theory:
//  - pressure from the collision virial (physics.md sec. 6) vs Carnahan-Starling (sec. 7) at
//    phi = 0.1, 0.3, 0.45, and vs Boublik-Mansoori-Carnahan-Starling-Leland for a binary mixture;
//  - Enskog mean free time at phi = 0.05 (sec. 7);
//  - Brownian mode (sec. 4): no overlaps, equipartition over redraws, momentum not conserved.
//
// Every run uses fixed seeds (deterministic pass/fail); statistical tolerances come from the run's
// own standard error. Units are deliberately not 1: radius 0.7, mass 2.3, kT 0.6; the mixture
// has radii 0.5/0.7 and masses 1/3.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "core/initial_state.hpp"
#include "core/particles.hpp"
#include "core/simulation.hpp"
#include "support/stats.hpp"
#include "support/systems.hpp"
#include "theory/hard_sphere_theory.hpp"

using namespace edbd;
using namespace edbd::test_support;

namespace {

constexpr double kT = 0.6;
constexpr double radius = 0.7;
constexpr double mass = 2.3;

ParticleState monodisperse(std::size_t n) { return ParticleState::uniform(n, radius, mass, 0.4); }

// ---------------------------------------------------------------- pressure

struct PressureRun {
  double z, se, se_fine, se_coarse;  // se = max of the two block-length estimates
  double z_first, se_first, z_second, se_second;
  double energy_drift;  // |E_end - E| / E
  uint64_t collisions;
  double seconds;
  double n;  // number of particles
};

// FCC start at phi, Maxwell-Boltzmann at kT, Newtonian smooth elastic run. Equilibrates for
// `equilibration` collisions per particle, then records `blocks` blocks of equal duration, each
// about `per_block` collisions per particle long. Block value (physics.md sec. 6, with
// kT = 2 E_kin/(3N) and E_kin constant):  Z_b = 1 + W_b / (2 E_kin tau_b),  W_b the sum of
// r_ij . dp_ij over the block's collisions.
PressureRun measure_pressure(ParticleState s, double phi, uint64_t seed, double equilibration,
                             std::size_t blocks, double per_block) {
  const auto start = std::chrono::steady_clock::now();
  const Box box = place_on_fcc_lattice(s, phi, seed);
  assign_maxwell_boltzmann(s, kT, seed + 1);
  SimulationOptions options;
  options.kT = kT;
  Simulation sim(std::move(s), box, options);
  const double half_n = 0.5 * static_cast<double>(sim.size());
  // Equilibration; the collision rate is measured on its second half (lattice memory gone).
  sim.run_collisions(static_cast<uint64_t>(0.5 * equilibration * half_n));
  const double t_half = sim.time();
  const uint64_t c_half = sim.counters().collisions;
  sim.run_collisions(static_cast<uint64_t>(0.5 * equilibration * half_n));
  const double rate = static_cast<double>(sim.counters().collisions - c_half) / (sim.time() - t_half);
  const double tau = per_block * half_n / rate;
  const double energy = sim.translational_kinetic_energy();
  const uint64_t c0 = sim.counters().collisions;
  const double t0 = sim.time();
  std::vector<double> z(blocks);
  double w_prev = sim.counters().virial, t_prev = t0;
  for (std::size_t b = 0; b < blocks; ++b) {
    sim.run_until(t0 + static_cast<double>(b + 1) * tau);
    const double w = sim.counters().virial;
    z[b] = 1.0 + (w - w_prev) / (2.0 * energy * (sim.time() - t_prev));
    w_prev = w, t_prev = sim.time();
  }
  PressureRun r{};
  const MeanSe fine = block_mean_se(z, 0, blocks, 1);
  const MeanSe coarse = block_mean_se(z, 0, blocks, 2);
  const MeanSe first = block_mean_se(z, 0, blocks / 2, 1);
  const MeanSe second = block_mean_se(z, blocks / 2, blocks, 1);
  r.z = fine.mean;
  r.se_fine = fine.se, r.se_coarse = coarse.se, r.se = std::max(fine.se, coarse.se);
  r.z_first = first.mean, r.se_first = first.se, r.z_second = second.mean, r.se_second = second.se;
  r.energy_drift = std::abs(sim.translational_kinetic_energy() - energy) / energy;
  r.collisions = sim.counters().collisions - c0;
  r.n = static_cast<double>(sim.size());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

// The checks shared by all pressure runs against an equation of state z_theory.
void check_pressure(const PressureRun& r, double z_theory, const char* theory_name, double phi) {
  WARN("phi = " << phi << ": Z = " << r.z << " +- " << r.se << " (SE " << 100 * r.se / r.z
                << " %; fine/coarse blocks " << r.se_fine << "/" << r.se_coarse << "), "
                << theory_name << " = " << z_theory << ", deviation "
                << 100 * (r.z - z_theory) / z_theory << " %; halves " << r.z_first << " / "
                << r.z_second << "; " << r.collisions << " production collisions, " << r.seconds
                << " s; with kT = 2E/(3(N-1)) instead: Z = " << r.z * (1.0 - 1.0 / r.n));
  // Blocks long enough: halving the number of blocks must not grow the SE beyond its own
  // noise (relative SD of a 20-block SE ~ 1/sqrt(2*19) = 0.16; 1.6 is ~4 of those).
  CHECK(r.se_coarse < 1.6 * r.se_fine);
  // Precision: relative SE below 0.1 %, so that the 0.5 % test below is meaningful.
  REQUIRE(r.se / r.z < 1e-3);
  // No drift (a persisting crystal would show): the halves agree within 4 combined SE.
  CHECK(std::abs(r.z_first - r.z_second) < 4.0 * std::hypot(r.se_first, r.se_second));
  CHECK(r.energy_drift < 1e-10);
  // Accuracy: CS/BMCSL are within ~0.1-0.3 % of exact results below freezing (physics.md sec. 7;
  // from the exact virial coefficients CS is 0.26 % low at phi = 0.3). The finite-N effects
  // (1/N ~ 0.07 %, e.g. kT = 2E/(3N) as used here vs 2E/(3(N-1)), the temperature that
  // assign_maxwell_boltzmann sets) are smaller still; 0.5 % is 5 SE or more.
  CHECK(std::abs(r.z - z_theory) / z_theory < 5e-3);
}

}  // namespace

TEST_CASE("engine: pressure matches Carnahan-Starling at phi = 0.1", "[engine][slow]") {
  // N = 1372 = 4 7^3; 200 collisions per particle of equilibration, 40 blocks of 25 (the
  // collision virial converges fastest at low density; SE ~0.05 %).
  const PressureRun r = measure_pressure(monodisperse(1372), 0.1, 1001, 200, 40, 25);
  check_pressure(r, theory::cs_compressibility_factor(0.1), "Z_CS", 0.1);
}

TEST_CASE("engine: pressure matches Carnahan-Starling at phi = 0.3", "[engine][slow]") {
  const PressureRun r = measure_pressure(monodisperse(1372), 0.3, 3003, 200, 40, 60);
  check_pressure(r, theory::cs_compressibility_factor(0.3), "Z_CS", 0.3);
}

TEST_CASE("engine: pressure matches Carnahan-Starling at phi = 0.45", "[engine][slow]") {
  const PressureRun r = measure_pressure(monodisperse(1372), 0.45, 4504, 200, 40, 80);
  check_pressure(r, theory::cs_compressibility_factor(0.45), "Z_CS", 0.45);
}

TEST_CASE("engine: binary-mixture pressure matches BMCSL at phi = 0.3", "[engine][slow]") {
  const double phi = 0.3;
  ParticleState s = smooth_mixture(1372);
  std::vector<double> diameters;
  for (double a : s.radius) diameters.push_back(2.0 * a);
  const double volume = sphere_volume(s) / phi;  // the box place_on_fcc_lattice builds
  const double n = static_cast<double>(s.size()) / volume;
  // Longer blocks than the one-component phi = 0.3 run: BMCSL, like CS, sits ~0.3 % below
  // the exact Z here, so the SE is pushed to ~0.06 % to keep the 0.5 % test decisive.
  const PressureRun r = measure_pressure(std::move(s), phi, 5005, 200, 40, 120);
  check_pressure(r, theory::bmcsl_compressibility_factor(diameters, n), "Z_BMCSL", phi);
}

// ---------------------------------------------------------------- Enskog

TEST_CASE("engine: mean free time matches Enskog at phi = 0.05", "[engine][slow]") {
  // Random insertion start (physics.md sec. 5), N = 1000, radius 0.7, mass 2.3, kT 0.6.
  const double phi = 0.05, sigma = 2.0 * radius;
  ParticleState s = monodisperse(1000);
  const Box box = place_randomly(s, phi, 6006);
  assign_maxwell_boltzmann(s, kT, 6007);
  SimulationOptions options;
  options.kT = kT;
  Simulation sim(std::move(s), box, options);
  const double n_particles = static_cast<double>(sim.size());
  sim.run_collisions(static_cast<uint64_t>(50 * n_particles / 2));  // 50 per particle
  // The kinetic temperature: assign_maxwell_boltzmann sets E = (3/2)(N - 1) kT exactly, and with
  // zero total momentum the relative velocity of a pair has variance 2 kT/m with this kT.
  const double kT_kin = 2.0 * sim.translational_kinetic_energy() / (3.0 * (n_particles - 1.0));
  REQUIRE(kT_kin == Approx(kT).epsilon(1e-12));
  const double w_enskog = theory::enskog_collision_frequency_cs(phi, sigma, kT_kin, mass);
  // 40 blocks of ~10 collisions per particle each; per block the collision frequency per
  // particle w_b = 2 (collisions) / (N tau).
  const std::size_t blocks = 40;
  const double tau = 10.0 / w_enskog;
  const double t0 = sim.time();
  std::vector<double> w(blocks);
  uint64_t c_prev = sim.counters().collisions;
  double t_prev = t0;
  for (std::size_t b = 0; b < blocks; ++b) {
    sim.run_until(t0 + static_cast<double>(b + 1) * tau);
    w[b] = 2.0 * static_cast<double>(sim.counters().collisions - c_prev) /
           (n_particles * (sim.time() - t_prev));
    c_prev = sim.counters().collisions, t_prev = sim.time();
  }
  const MeanSe fine = block_mean_se(w, 0, blocks, 1);
  const MeanSe coarse = block_mean_se(w, 0, blocks, 2);
  const double rel_se = std::max(fine.se, coarse.se) / fine.mean;
  const double mean_free_time = 1.0 / fine.mean;  // = N t / (2 collisions) over the whole run
  const double enskog_time = 1.0 / w_enskog;
  WARN("phi = 0.05: mean free time " << mean_free_time << " +- " << rel_se * 100 << " %, Enskog "
                                     << enskog_time << ", deviation "
                                     << 100 * (mean_free_time / enskog_time - 1) << " %");
  CHECK(coarse.se < 1.6 * fine.se);  // blocks long enough (see check_pressure)
  REQUIRE(rel_se < 0.006);           // the 3 % tolerance is >= 5 SE
  CHECK(std::abs(mean_free_time / enskog_time - 1.0) < 0.03);
}

// ---------------------------------------------------------------- Brownian mode

namespace {

// Brownian run (physics.md sec. 4) with redraw interval dt_t = 0.01 t_0, t_0 = a sqrt(m/kT) of
// the larger species. Samples once inside each of `redraws` intervals: equipartition per species
// (<m v^2/2> = 3/2 kT), kinetic energy constant between redraws (elastic collisions), total
// momentum thermal (|P|^2 = 3 kT sum m on average: it is not conserved), no overlaps.
void check_brownian(ParticleState s, double phi, uint64_t seed, int redraws) {
  const Box box = place_on_fcc_lattice(s, phi, seed);
  assign_maxwell_boltzmann(s, kT, seed + 1);
  const double t_unit = s.max_radius() * std::sqrt(*std::max_element(s.mass.begin(), s.mass.end()) / kT);
  SimulationOptions options;
  options.kT = kT;
  options.translational_redraw_interval = 0.01 * t_unit;
  options.seed = seed + 2;
  const double dt = options.translational_redraw_interval;
  Simulation sim(std::move(s), box, options);
  const std::size_t n = sim.size();
  // Species by (radius, mass); per-species sample sums of <m v^2/2> per particle.
  std::vector<int> species(n);
  double total_mass = 0.0;
  for (uint32_t i = 0; i < n; ++i) {
    species[i] = sim.radius(i) == sim.radius(0) && sim.mass(i) == sim.mass(0) ? 0 : 1;
    total_mass += sim.mass(i);
  }
  std::vector<double> e_species[2], p2;
  double worst_ratio = infinity, worst_interval_change = 0.0;
  for (int k = 1; k <= redraws; ++k) {
    sim.run_until((k + 0.5) * dt);  // inside interval k (after redraw k)
    double e[2] = {0, 0};
    int count[2] = {0, 0};
    for (uint32_t i = 0; i < n; ++i)
      e[species[i]] += 0.5 * sim.mass(i) * sim.velocity(i).squaredNorm(), ++count[species[i]];
    for (int sp = 0; sp < 2; ++sp)
      if (count[sp] > 0) e_species[sp].push_back(e[sp] / count[sp]);
    p2.push_back(sim.total_momentum().squaredNorm() / (3.0 * kT * total_mass));
    const double e_mid = sim.translational_kinetic_energy();
    if (k % 10 == 0) worst_ratio = std::min(worst_ratio, sim.min_separation_ratio());
    sim.run_until((k + 0.95) * dt);  // still before redraw k + 1: only collisions since
    worst_interval_change =
        std::max(worst_interval_change, std::abs(sim.translational_kinetic_energy() - e_mid) / e_mid);
    if (k % 10 == 5) worst_ratio = std::min(worst_ratio, sim.min_separation_ratio());
  }
  const auto& c = sim.counters();
  INFO("N = " << n << ", phi = " << phi << ", dt_t = " << dt << ": " << c.translational_redraws
              << " redraws, " << c.collisions << " collisions, min separation ratio "
              << worst_ratio << ", max energy change within an interval " << worst_interval_change);
  CHECK(c.translational_redraws == static_cast<uint64_t>(redraws));
  CHECK(c.collisions > 1000);  // the run is dense enough to test collisions with redraws
  CHECK(worst_ratio >= 1.0 - 1e-10);
  CHECK(worst_interval_change < 1e-12);
  // Samples from different intervals are independent (every velocity is redrawn), so the plain
  // SE over samples applies. Expected SE of <m v^2/2> per particle: kT sqrt(3/2 / (N_sp R)).
  for (int sp = 0; sp < 2; ++sp) {
    if (e_species[sp].empty()) continue;
    const MeanSe m = block_mean_se(e_species[sp], 0, e_species[sp].size(), 1);
    WARN("Brownian N = " << n << ", species " << sp << ": <m v^2/2> = " << m.mean << " +- " << m.se
                         << ", 3/2 kT = " << 1.5 * kT);
    CHECK(std::abs(m.mean - 1.5 * kT) < 4.0 * m.se);
  }
  // |P|^2 / (3 kT sum m) is chi^2_3 / 3 per sample: mean 1, variance 2/3.
  const MeanSe mp = block_mean_se(p2, 0, p2.size(), 1);
  WARN("Brownian N = " << n << ": <|P|^2> / (3 kT sum m) = " << mp.mean << " +- " << mp.se);
  CHECK(std::abs(mp.mean - 1.0) < 4.0 * std::sqrt(2.0 / 3.0 / static_cast<double>(p2.size())));
}

}  // namespace

TEST_CASE("engine: Brownian run never overlaps and keeps equipartition (monodisperse)",
          "[engine][brownian]") {
  check_brownian(monodisperse(256), 0.3, 7007, 1500);
}

TEST_CASE("engine: Brownian run never overlaps and keeps equipartition (binary mixture)",
          "[engine][brownian]") {
  check_brownian(smooth_mixture(256), 0.3, 8008, 1500);
}
