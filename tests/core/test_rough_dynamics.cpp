// Rough-collision dynamics of the engine (docs/physics.md sections 3 and 7):
//  4. perfectly rough elastic spheres (Walton e_n = 1, mu = infinity, beta_0 = +1) from a start
//     with all energy in translation: total energy and momentum conserved to rounding, and
//     equipartition T_tr = T_rot after relaxation (for any inertia factor);
//  5. collision-level oracles inside the engine: counters().energy_change equals the measured
//     change of E_tr + E_rot in a dissipative Coulomb run (TC model on); beta = -1 rules leave
//     spins (and hence the free rotation of the orientations) untouched;
//  6. homogeneous cooling with constant beta vs the cooling ODE of theory/homogeneous_cooling.hpp;
//  7. the thesis's Newtonian friction run (ThesisCoulombRule, mu = 0.5, phi = 0.494) finishes
//     10^6 collisions with bounded memory and no overlaps.
//
// Statistics: fixed seeds; SEs from block averages (time series) or from the spread over
// independent runs, 3 SE tolerances; the derivation is next to each check.
// Units are deliberately not 1: kT = 0.65; (a, m, k) = (0.8, 1.7, 0.3) and, in mixtures,
// (0.6, 1.1, 0.45) for the second species (alternating by index), I = k m a^2.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "core/collision_rules.hpp"
#include "core/initial_state.hpp"
#include "core/particles.hpp"
#include "core/simulation.hpp"
#include "theory/hard_sphere_theory.hpp"
#include "theory/homogeneous_cooling.hpp"
#include "support/stats.hpp"
#include "support/systems.hpp"

using namespace edbd;
using namespace edbd::test_support;

namespace {

constexpr double kT = 0.65;
constexpr double radius = 0.8, mass = 1.7, kfac = 0.3;

ParticleState monodisperse(std::size_t n, double k = kfac) { return ParticleState::uniform(n, radius, mass, k); }

double total_energy(const Simulation& sim) {
  return sim.translational_kinetic_energy() + sim.rotational_kinetic_energy();
}

// The engine's state at time() as a fresh start (all local times 0, folded positions), to
// continue an equilibrated configuration under different options.
ParticleState snapshot(const Simulation& sim) {
  const std::size_t n = sim.size();
  ParticleState s = ParticleState::uniform(n, 1.0, 1.0, 1.0);
  for (uint32_t i = 0; i < n; ++i) {
    s.position[i] = sim.position(i);
    s.velocity[i] = sim.velocity(i);
    s.spin[i] = sim.spin(i);
    s.orientation[i] = sim.orientation(i);
    s.radius[i] = sim.radius(i);
    s.mass[i] = sim.mass(i);
    s.inertia[i] = sim.inertia(i);
  }
  return s;
}

}  // namespace

// ------------------------------------------------------------------------------------------
// 4. Perfectly rough elastic spheres
// ------------------------------------------------------------------------------------------

TEST_CASE("rough: perfectly rough elastic spheres conserve energy and reach T_tr = T_rot",
          "[rough]") {
  const auto start = std::chrono::steady_clock::now();
  ParticleState s = rough_mixture(500);
  const double phi = 0.25;
  const Box box = fcc_start(s, phi, kT, 401);
  for (auto& w : s.spin) w = Vec3::Zero();  // all energy in translation
  double momentum_scale = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) momentum_scale += s.mass[i] * s.velocity[i].norm();
  SimulationOptions options;
  options.kT = kT;
  options.rule = WaltonRule{1.0, infinity, 1.0};
  Simulation sim(std::move(s), box, options);
  const double n = static_cast<double>(sim.size());
  const double e0 = total_energy(sim);
  const Vec3 p0 = sim.total_momentum();
  REQUIRE(sim.rotational_kinetic_energy() == 0.0);
  // Relaxation: 60 collisions per particle (the lattice melts and T_rot/T_tr relaxes within ~10).
  sim.run_collisions(static_cast<uint64_t>(60 * n / 2));
  // Production: samples every ~0.5 collisions per particle.
  const double rate = sim.counters().collisions / sim.time();  // collisions per unit time
  const double dt_sample = 0.5 * (n / 2) / rate;
  const int samples = 800;
  // Degrees of freedom: total momentum is conserved (zero), so translation has 3(N - 1), rotation
  // 3N (angular momentum is not conserved with periodic images); microcanonical equipartition
  // gives every quadratic degree of freedom the same mean energy T/2:
  //   T_tr = 2 E_tr / (3 (N - 1)) and T_rot = 2 E_rot / (3 N) have equal means.
  std::vector<double> diff, t_tr, t_rot, sp_tr[2], sp_rot[2];
  double worst_de = 0.0, worst_dp = 0.0;
  const double t0 = sim.time();
  double total_mass = 0.0;
  for (uint32_t i = 0; i < sim.size(); ++i) total_mass += sim.mass(i);
  for (int k = 1; k <= samples; ++k) {
    sim.run_until(t0 + k * dt_sample);
    const double etr = sim.translational_kinetic_energy(), erot = sim.rotational_kinetic_energy();
    worst_de = std::max(worst_de, std::abs(etr + erot - e0) / e0);
    worst_dp = std::max(worst_dp, (sim.total_momentum() - p0).norm() / momentum_scale);
    t_tr.push_back(2.0 * etr / (3.0 * (n - 1.0)));
    t_rot.push_back(2.0 * erot / (3.0 * n));
    diff.push_back(t_tr.back() - t_rot.back());
    // Per species: <m v^2/2> = (3/2) T (1 - m_i/M) with the momentum constraint; <I w^2/2> = 3/2 T.
    double e_tr_s[2] = {0, 0}, dof_s[2] = {0, 0}, e_rot_s[2] = {0, 0};
    for (uint32_t i = 0; i < sim.size(); ++i) {
      e_tr_s[i % 2] += 0.5 * sim.mass(i) * sim.velocity(i).squaredNorm();
      dof_s[i % 2] += 1.0 - sim.mass(i) / total_mass;
      e_rot_s[i % 2] += 0.5 * sim.inertia(i) * sim.spin(i).squaredNorm();
    }
    for (int sp = 0; sp < 2; ++sp) {
      sp_tr[sp].push_back(2.0 * e_tr_s[sp] / (3.0 * dof_s[sp]));
      sp_rot[sp].push_back(2.0 * e_rot_s[sp] / (3.0 * n / 2));
    }
  }
  // Block averaging: 40 blocks of 20 samples (10 collisions per particle each, far longer than
  // the energy-exchange correlation time of ~1 collision); the 20-block SE checks convergence.
  const MeanSe d40 = block_mean_se(diff, 20), d20 = block_mean_se(diff, 40);
  const MeanSe ttr = block_mean_se(t_tr, 20), trot = block_mean_se(t_rot, 20);
  const double temp = 0.5 * (ttr.mean + trot.mean);
  WARN("perfectly rough: T_tr = " << ttr.mean << " +- " << ttr.se << ", T_rot = " << trot.mean << " +- "
                                  << trot.se << ", T_tr - T_rot = " << d40.mean << " +- " << d40.se
                                  << " (20-block SE " << d20.se << "); expected T = 2E/(3(2N-1)) = "
                                  << 2 * e0 / (3 * (2 * n - 1)) << "; max |E - E0|/E0 = " << worst_de
                                  << ", max |P - P0|/sum m|v| = " << worst_dp << ", energy_change/E0 = "
                                  << sim.counters().energy_change / e0 << "; " << sim.counters().collisions
                                  << " collisions, " << seconds_since(start) << " s");
  CHECK(worst_de < 1e-11);
  CHECK(std::abs(sim.counters().energy_change) < 1e-11 * e0);
  CHECK(worst_dp < 1e-12);
  CHECK(d20.se < 2.0 * d40.se);  // blocks long enough: coarser blocks give a consistent SE
  const double se = std::max(d40.se, d20.se);
  CHECK(se < 0.01 * temp);  // resolves equipartition to 1 %
  CHECK(std::abs(d40.mean) < 3.0 * se);
  // Energy bookkeeping of the sampled temperatures: (N - 1) T_tr + N T_rot = 2 E0/3 exactly.
  const double weighted = ((n - 1.0) * ttr.mean + n * trot.mean) / (2.0 * n - 1.0);
  CHECK(std::abs(weighted - 2 * e0 / (3 * (2 * n - 1))) < 1e-10 * temp);
  // Per species (different radii, masses and inertia factors 0.3 / 0.45): all four equal T.
  for (int sp = 0; sp < 2; ++sp) {
    const MeanSe a = block_mean_se(sp_tr[sp], 20), b = block_mean_se(sp_rot[sp], 20);
    WARN("perfectly rough, species " << sp << ": T_tr = " << a.mean << " +- " << a.se << ", T_rot = " << b.mean
                                     << " +- " << b.se << " (T = " << temp << ")");
    CHECK(std::abs(a.mean - temp) < 3.0 * std::hypot(a.se, ttr.se));
    CHECK(std::abs(b.mean - temp) < 3.0 * std::hypot(b.se, ttr.se));
  }
}

// ------------------------------------------------------------------------------------------
// 5. Collision-level oracles inside the engine
// ------------------------------------------------------------------------------------------

TEST_CASE("rough: energy_change counter equals the measured kinetic-energy change (Coulomb, TC)",
          "[rough]") {
  const auto start = std::chrono::steady_clock::now();
  ParticleState s = rough_mixture(500);
  const Box box = fcc_start(s, 0.2, kT, 501);
  SimulationOptions options;
  options.kT = kT;
  options.rule = coulomb_rule(0.3, 0.9);
  // TC model: t_c = 1e-3 of the initial Enskog mean free time.
  options.tc_time = 1e-3 * theory::enskog_mean_free_time_cs(0.2, 2 * radius, kT, mass);
  Simulation sim(std::move(s), box, options);
  const double e0 = total_energy(sim);
  const Vec3 p0 = sim.total_momentum();
  double momentum_scale = 0.0;
  for (uint32_t i = 0; i < sim.size(); ++i) momentum_scale += sim.mass(i) * sim.velocity(i).norm();
  double worst = 0.0, worst_dp = 0.0;
  double e_prev = e0;
  bool monotone = true;
  // 10 legs of 500 collisions (10 per particle): E drops ~10x (the gas cools by ~14 % per
  // collision per particle; longer runs end in a collapsed state with E ~ 1e-17 E0).
  for (int leg = 0; leg < 10; ++leg) {
    sim.run_collisions(500);
    const double e = total_energy(sim);
    worst = std::max(worst, std::abs((e - e0) - sim.counters().energy_change) / e0);
    worst_dp = std::max(worst_dp, (sim.total_momentum() - p0).norm() / momentum_scale);
    monotone = monotone && e <= e_prev;
    e_prev = e;
  }
  const double e1 = total_energy(sim);
  WARN("Coulomb mu = 0.3, e_n = 0.9: " << sim.counters().collisions << " collisions ("
                                       << sim.counters().elastic_tc_collisions << " TC-elastic), E/E0 = " << e1 / e0
                                       << ", E_rot/E_tr = "
                                       << sim.rotational_kinetic_energy() / sim.translational_kinetic_energy()
                                       << ", max |(E - E0) - energy_change|/E0 = " << worst
                                       << ", max |P - P0|/sum m|v| = " << worst_dp << ", "
                                       << seconds_since(start) << " s");
  REQUIRE(e1 < 0.5 * e0);  // a real dissipative run (the counter accumulates a large change)
  // Rounding: 5000 collisions each add ~eps E0/N to both sides; 1e-12 is ~1e3 above that.
  CHECK(worst < 1e-12);
  CHECK(worst_dp < 1e-12);
  CHECK(monotone);  // every collision of this rule dissipates
}

namespace {

// beta = -1 rules: spins bitwise constant, orientations the closed-form free rotation of the
// initial spin, E_rot constant, and the energy change purely normal (counter = measured change).
void check_spins_untouched(const CollisionRule& rule, const char* label) {
  ParticleState s = rough_mixture(500);
  const Box box = fcc_start(s, 0.2, kT, 601);
  const std::vector<Vec3> w0 = s.spin;
  const std::vector<Quat> q0 = s.orientation;
  SimulationOptions options;
  options.kT = kT;
  options.rule = rule;
  options.tc_time = 1e-3 * theory::enskog_mean_free_time_cs(0.2, 2 * radius, kT, mass);
  Simulation sim(std::move(s), box, options);
  const double erot0 = sim.rotational_kinetic_energy();
  const double etr0 = sim.translational_kinetic_energy();
  sim.run_collisions(20000);
  bool spins_equal = true;
  double worst_q = 0.0;
  for (uint32_t i = 0; i < sim.size(); ++i) {
    spins_equal = spins_equal && sim.spin(i) == w0[i];
    const double angle = w0[i].norm() * sim.time();
    const Quat ref = Quat(Eigen::AngleAxisd(angle, w0[i].normalized())) * q0[i];
    const Quat q = sim.orientation(i);
    worst_q = std::max(worst_q, std::min((q.coeffs() - ref.coeffs()).norm(), (q.coeffs() + ref.coeffs()).norm()));
  }
  const double etr = sim.translational_kinetic_energy();
  WARN(label << ": " << sim.counters().collisions << " collisions, E_tr/E_tr0 = " << etr / etr0
             << ", E_rot - E_rot0 = " << sim.rotational_kinetic_energy() - erot0 << ", max |q - q_free| = " << worst_q);
  CHECK(etr < 0.7 * etr0);  // collisions did dissipate (e_n < 1)
  CHECK(spins_equal);
  CHECK(sim.rotational_kinetic_energy() == erot0);
  CHECK(std::abs((etr - etr0) - sim.counters().energy_change) < 1e-11 * etr0);
  // Free rotation over |w| t ~ 1e3 rad, composed or from one reference: rounding ~ eps * angle.
  CHECK(worst_q < 1e-10);
}

}  // namespace

TEST_CASE("rough: beta = -1 (smooth rule) leaves spins and free rotation untouched", "[rough]") {
  check_spins_untouched(SmoothRule{0.9}, "SmoothRule e_n = 0.9");
}

TEST_CASE("rough: beta = -1 (Walton beta_0 = -1, finite mu) leaves spins and free rotation untouched",
          "[rough]") {
  check_spins_untouched(WaltonRule{0.9, 0.7, -1.0}, "WaltonRule e_n = 0.9, mu = 0.7, beta_0 = -1");
}

// ------------------------------------------------------------------------------------------
// 6. Homogeneous cooling with constant beta vs the cooling ODE
// ------------------------------------------------------------------------------------------

namespace {

// Identical spheres (a, m, k) = (0.8, 1.7, 0.3) at phi = 0.15, N = 1372 (box 15 sigma: far from
// the clustering instability over a drop of T by 3 at e_n = 0.95), `seeds` independent runs.
// Each run: FCC start, equilibrated for 30 collisions per particle with perfectly rough elastic
// collisions (Maxwellian v and w, T_rot = T_tr, lattice melted), then restarted with
// WaltonRule{e_n, infinity, beta}. T_tr = sum m v^2/(3N), T_rot = sum I w^2/(3N) at 8 times
// up to the time where the ODE's T_tr has dropped by 3; the ODE (theory::integrate_cooling, CS
// contact value) starts from each run's measured temperatures.
void check_cooling(double e_n, double beta, int seeds) {
  const auto start = std::chrono::steady_clock::now();
  const double phi = 0.15;
  const std::size_t n = 1372;
  const theory::CoolingCoefficients coeff = theory::cooling_coefficients_cs(phi, 2 * radius, mass, kfac, e_n, beta);
  // End time: the ODE's T_tr(t) from (kT, kT) reaches kT/3 (bisection on the monotone T_tr).
  double lo = 0.0, hi = 1.0;
  const auto ttr_at = [&](double t) { return theory::integrate_cooling(coeff, kT, kT, {t}, 1e-3 * t + 1e-9)[0].T_tr; };
  while (ttr_at(hi) > kT / 3) hi *= 2;
  for (int it = 0; it < 50; ++it) (ttr_at(0.5 * (lo + hi)) > kT / 3 ? lo : hi) = 0.5 * (lo + hi);
  const double t_end = hi;
  const int samples = 8;
  std::vector<double> times;
  for (int j = 1; j <= samples; ++j) times.push_back(j * t_end / samples);
  std::vector<std::vector<double>> r_tr(samples), r_rot(samples), ratio(samples), ode_ratio(samples);
  std::vector<double> rate_ratio;
  for (int sd = 0; sd < seeds; ++sd) {
    ParticleState s = monodisperse(n);
    const Box box = place_on_fcc_lattice(s, phi, 700 + sd);
    assign_maxwell_boltzmann(s, kT, 800 + sd);
    assign_random_orientations(s, 900 + sd);
    SimulationOptions elastic;
    elastic.kT = kT;
    elastic.rule = WaltonRule{1.0, infinity, 1.0};
    Simulation eq(std::move(s), box, elastic);
    eq.run_collisions(30 * n / 2);
    SimulationOptions options;
    options.kT = kT;
    options.rule = WaltonRule{e_n, infinity, beta};
    Simulation sim(snapshot(eq), box, options);
    const double ttr0 = 2 * sim.translational_kinetic_energy() / (3.0 * n);
    const double trot0 = 2 * sim.rotational_kinetic_energy() / (3.0 * n);
    const auto ode = theory::integrate_cooling(coeff, ttr0, trot0, times, 1e-4 * t_end);
    // Enskog collision count with the measured T_tr(t): (N/2) int w_E(T_tr(t)) dt, trapezoidal
    // in sqrt(T_tr) on the sample grid (T_tr is smooth; grid error << 0.1 %).
    const double density = n / box.volume();
    const double w_unit = theory::enskog_collision_frequency(density, 2 * radius, theory::cs_contact_value(phi), 1.0, mass);
    double expected = 0.0, t_prev = 0.0, sq_prev = std::sqrt(ttr0);
    for (int j = 0; j < samples; ++j) {
      sim.run_until(times[j]);
      const double ttr = 2 * sim.translational_kinetic_energy() / (3.0 * n);
      const double trot = 2 * sim.rotational_kinetic_energy() / (3.0 * n);
      r_tr[j].push_back(ttr / ode[j].T_tr);
      r_rot[j].push_back(trot / ode[j].T_rot);
      ratio[j].push_back(trot / ttr);
      ode_ratio[j].push_back(ode[j].T_rot / ode[j].T_tr);
      expected += 0.5 * n * w_unit * 0.5 * (std::sqrt(ttr) + sq_prev) * (times[j] - t_prev);
      t_prev = times[j], sq_prev = std::sqrt(ttr);
    }
    rate_ratio.push_back(sim.counters().collisions / expected);
    CHECK(sim.min_separation_ratio() >= 1.0 - 1e-10);
  }
  // SE across the independent runs (block size 1 = one run).
  const MeanSe rate = block_mean_se(rate_ratio, 1);
  WARN("cooling e_n = " << e_n << ", beta = " << beta << " (A = " << coeff.A << ", B = " << coeff.B << ", C = "
                        << coeff.C << ", asymptotic T_rot/T_tr = " << theory::cooling_asymptotic_ratio(coeff)
                        << "), " << seeds << " runs of N = " << n << ", t_end = " << t_end
                        << ": collisions / Enskog(measured T_tr) = " << rate.mean << " +- " << rate.se << ", "
                        << seconds_since(start) << " s");
  for (int j = 0; j < samples; ++j) {
    const MeanSe a = block_mean_se(r_tr[j], 1), b = block_mean_se(r_rot[j], 1);
    const MeanSe rr = block_mean_se(ratio[j], 1), orr = block_mean_se(ode_ratio[j], 1);
    WARN("  t = " << times[j] << ": T_tr/T_tr,ODE = " << a.mean << " +- " << a.se << ", T_rot/T_rot,ODE = " << b.mean
                  << " +- " << b.se << ", T_rot/T_tr = " << rr.mean << " +- " << rr.se << " (ODE " << orr.mean << ")");
    // Tolerance: 3 SE (run-to-run spread; ~0.5 % each) plus an allowance of 4 % for the
    // approximations of the ODE (Enskog rate, molecular chaos, Maxwellian v and w). Measured
    // (investigation, see the report): the engine's collision rate is 0.5-1.5 % below Enskog
    // with the measured T_tr, and the deviations grow from < 1 % at the first sample (about one
    // collision per particle after the Maxwellian start, where molecular chaos holds) to ~2 %
    // (T_tr) and up to ~8 % +- 1.7 % (T_rot at beta = -0.5) at the end, always the sign of
    // slower cooling than the ODE.
    CHECK(std::abs(a.mean - 1.0) < 3.0 * a.se + 0.04);
    CHECK(std::abs(b.mean - 1.0) < 3.0 * b.se + 0.04);
    if (j == 0) {  // near the Maxwellian start the ODE is accurate: 1 % allowance
      CHECK(std::abs(a.mean - 1.0) < 3.0 * a.se + 0.01);
      CHECK(std::abs(b.mean - 1.0) < 3.0 * b.se + 0.01);
    }
  }
  // Enskog collision frequency: 3 SE plus 2 % (velocity correlations of the cooling state).
  CHECK(std::abs(rate.mean - 1.0) < 3.0 * rate.se + 0.02);
}

}  // namespace

TEST_CASE("rough: homogeneous cooling with beta = 0.5 follows the cooling ODE", "[rough]") {
  check_cooling(0.95, 0.5, 6);
}

TEST_CASE("rough: homogeneous cooling with beta = -0.5 follows the cooling ODE", "[rough]") {
  check_cooling(0.95, -0.5, 6);
}

// ------------------------------------------------------------------------------------------
// 7. The thesis's Newtonian friction run
// ------------------------------------------------------------------------------------------

TEST_CASE("rough: thesis Coulomb rule (mu = 0.5) at phi = 0.494 runs 1e6 collisions with bounded memory",
          "[rough][slow]") {
  const auto start = std::chrono::steady_clock::now();
  // The thesis's system: solid spheres (k = 2/5, the rule's literal constants assume it), FCC
  // start at the freezing density, Newtonian, its Coulomb rule with mu = 0.5 (e_n = 1, cut-off
  // 0.8 pi). The thesis's code died with memory errors on this run.
  // N = 4000, not 500: this rule dissipates in every sliding collision (eps_t in [-1, 0.93]),
  // and without a bath the energy falls exponentially in the number of collisions per particle,
  // by ~6.5x per 10 (measured). At ~850 collisions per particle (2.1e5 for N = 500) the peculiar
  // velocities reach the rounding floor of the total momentum (~eps * thermal speed), all
  // particles then drift together and no collision ever happens again: run_collisions would
  // wait forever. 1e6 collisions are 500 per particle here (E/E0 ~ 1e-12, see the WARN
  // output), well above that floor.
  ParticleState s = monodisperse(4000, 0.4);
  const double phi = 0.494;
  const Box box = fcc_start(s, phi, kT, 1001);
  SimulationOptions options;
  options.kT = kT;
  options.rule = ThesisCoulombRule{0.5};
  Simulation sim(std::move(s), box, options);
  const double n = static_cast<double>(sim.size());
  const double e0 = total_energy(sim);
  const std::size_t memory0 = sim.memory_bytes();
  std::size_t memory_max = memory0, memory_after_first = 0;
  double worst_ratio = infinity, worst_bookkeeping = 0.0, e_prev = e0;
  bool monotone = true;
  const int legs = 20;
  for (int leg = 1; leg <= legs; ++leg) {
    // Guard against the rounding floor described above (fail instead of hanging).
    REQUIRE(e_prev > 1e-26 * e0);
    sim.run_collisions(50000);
    const double etr = sim.translational_kinetic_energy(), erot = sim.rotational_kinetic_energy();
    const double e = etr + erot;
    worst_ratio = std::min(worst_ratio, sim.min_separation_ratio());
    worst_bookkeeping = std::max(worst_bookkeeping, std::abs((e - e0) - sim.counters().energy_change) / e0);
    monotone = monotone && e <= e_prev;  // eps_t in [-1, 0.93] for mu = 0.5: never a gain
    e_prev = e;
    memory_max = std::max(memory_max, sim.memory_bytes());
    if (leg == 1) memory_after_first = sim.memory_bytes();
    if (leg % 4 == 0 || leg == 1)
      WARN("thesis rule, phi = 0.494, N = 4000: " << sim.counters().collisions << " collisions, t = " << sim.time()
                                        << ": E_tr/(N kT) = " << etr / (n * kT) << ", E_rot/(N kT) = " << erot / (n * kT)
                                        << ", memory " << sim.memory_bytes() << " B, stale events "
                                        << sim.counters().stale_events << ", list rebuilds "
                                        << sim.counters().list_rebuilds);
  }
  WARN("thesis rule run: " << sim.counters().collisions << " collisions in " << seconds_since(start)
                           << " s; memory initial/after 5e4/max = " << memory0 << "/" << memory_after_first << "/"
                           << memory_max << " B; min separation ratio " << worst_ratio
                           << "; max |(E - E0) - energy_change|/E0 = " << worst_bookkeeping);
  CHECK(sim.counters().collisions >= 1000000);
  // Bounded memory: every engine array is per particle (one event per particle in the heap);
  // only the neighbour-list capacity may grow (where the cooling gas clusters: +16 % measured).
  CHECK(memory_max <= memory_after_first + memory_after_first / 4);
  CHECK(worst_ratio >= 1.0 - 1e-10);
  CHECK(monotone);
  CHECK(worst_bookkeeping < 1e-10);
}
