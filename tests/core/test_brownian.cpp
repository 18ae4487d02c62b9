// Brownian (Scala-Voigtmann-De Michele) dynamics of the engine against exact oracles of
// docs/physics.md sections 4 and 7:
//  - free Brownian particle: MSD(t) from a redraw (with its cusps) and F_s(k,t) = exp(-k^2 MSD/6);
//  - free Brownian rotor: <P_l(u(0).u(t))> = f_l(dt_r)^n f_l(s) and <E_rot> = 3/2 kT;
//  - a dense Brownian gas of rough (Coulomb) spheres: the baths set <E_tr> = <E_rot> = 3/2 kT.
//
// "Free" = a gas of tiny spheres so dilute that the expected number of collisions over the whole
// run is << 1 (estimated in the test); the tests assert counters().collisions == 0, so the free-
// particle oracles are exact and the only error is statistical.
//
// Statistics: every comparison uses the standard error measured from the particle-to-particle
// (and origin-to-origin) spread, SE = sd / sqrt(samples), with samples that are independent by
// construction (different particles, or time windows that share no velocity/spin draw), and a
// 3 SE tolerance with fixed seeds. Each test also asserts that the oracle is resolved, i.e. that
// a plausible wrong answer (6 D t instead of the cusped MSD, Newtonian instead of Brownian
// rotation, ...) lies many SE away.
//
// Units are deliberately not 1: kT = 0.65; two species alternating by index,
// (a, m, k) = (8e-4, 1.7, 0.3) and (5e-4, 0.9, 0.5) (I = k m a^2) in the free gas, and
// (0.8, 1.7, 0.3) / (0.6, 1.1, 0.45) in the dense gas.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/initial_state.hpp"
#include "core/particles.hpp"
#include "core/random.hpp"
#include "core/simulation.hpp"
#include "theory/free_brownian.hpp"
#include "theory/hard_sphere_theory.hpp"
#include "support/stats.hpp"
#include "support/systems.hpp"

using namespace edbd;
using namespace edbd::test_support;

namespace {

constexpr double kT = 0.65;

double p2(double x) { return 0.5 * (3.0 * x * x - 1.0); }

}  // namespace

// ------------------------------------------------------------------------------------------
// 1. Free Brownian particle
// ------------------------------------------------------------------------------------------

TEST_CASE("brownian: free particle MSD and F_s from a redraw match the exact cusped law",
          "[brownian]") {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = 1000;
  const double dt = 0.01;
  SimulationOptions options;
  options.kT = kT;
  options.translational_redraw_interval = dt;
  options.seed = 11;
  Simulation sim = free_gas(n, kT, 10, options);
  // Lags in units of dt: inside the first interval (cusp), on a redraw, between redraws, long.
  const std::vector<double> lags = {0.3, 1.0, 1.5, 10.0, 100.0};
  // Independent time windows: origin at redraw K_w = 1 + 101 w, window [K_w, K_w + 100] dt.
  // Windows share no velocity draw, so their displacements are independent.
  const int windows = 8;
  const int window_length = 101;
  REQUIRE(expected_free_collisions(n, kT, windows * window_length * dt) < 0.1);
  // Per species and lag: squared displacements and F_s values of all particles and windows.
  // F_s at the wavenumber k_s with k_s^2 MSD(10 dt)/6 = 1 (F_s ~ 1/e there), isotropic estimator
  // (cos k dx + cos k dy + cos k dz)/3 (its mean is exactly exp(-k^2 MSD/6) for Gaussian dr).
  double k_s[2];
  for (int s = 0; s < 2; ++s)
    k_s[s] = std::sqrt(6.0 / theory::free_msd_from_redraw(10 * dt, kT, free_gas_species[s].mass, dt));
  std::vector<std::vector<double>> sq[2], fs[2];
  for (int s = 0; s < 2; ++s) sq[s].resize(lags.size()), fs[s].resize(lags.size());
  std::vector<Vec3> origin(n);
  for (int w = 0; w < windows; ++w) {
    const double k0 = 1.0 + window_length * w;
    const double t0 = k0 * dt;  // the engine's redraw time index * dt_t
    sim.run_until(t0);          // executes the redraw at t0
    REQUIRE(sim.counters().translational_redraws == static_cast<uint64_t>(k0));
    for (uint32_t i = 0; i < n; ++i) origin[i] = sim.unwrapped_position(i);
    for (std::size_t l = 0; l < lags.size(); ++l) {
      sim.run_until((k0 + lags[l]) * dt);
      for (uint32_t i = 0; i < n; ++i) {
        const Vec3 d = sim.unwrapped_position(i) - origin[i];
        const int s = static_cast<int>(i % 2);
        sq[s][l].push_back(d.squaredNorm());
        const double k = k_s[s];
        fs[s][l].push_back((std::cos(k * d.x()) + std::cos(k * d.y()) + std::cos(k * d.z())) / 3.0);
      }
    }
  }
  INFO("collisions " << sim.counters().collisions);
  REQUIRE(sim.counters().collisions == 0);  // the oracle is exact
  for (int s = 0; s < 2; ++s) {
    const double m = free_gas_species[s].mass;
    const double d_t = theory::edbd_translational_diffusion(kT, m, dt);
    for (std::size_t l = 0; l < lags.size(); ++l) {
      const double t = lags[l] * dt;
      const double theory_msd = theory::free_msd_from_redraw(t, kT, m, dt);
      const double theory_fs = theory::free_self_intermediate_scattering(k_s[s], theory_msd);
      const MeanSe msd = mean_se(sq[s][l]);
      const MeanSe f = mean_se(fs[s][l]);
      WARN("free particle, species " << s << " (m = " << m << "), t = " << lags[l] << " dt: MSD = "
                                     << msd.mean << " +- " << msd.se << " (" << msd.n
                                     << " samples), exact " << theory_msd << " (dev "
                                     << (msd.mean - theory_msd) / msd.se << " SE), 6 D t = " << 6 * d_t * t
                                     << "; F_s(k = " << k_s[s] << ") = " << f.mean << " +- " << f.se
                                     << ", exact " << theory_fs);
      // Relative SE ~ sqrt(2/3 / samples) = 1.3 % for 4000 samples (|dr|^2 = (MSD/3) chi^2_3).
      CHECK(msd.se < 0.02 * theory_msd);
      CHECK(std::abs(msd.mean - theory_msd) < 3.0 * msd.se);
      CHECK(std::abs(f.mean - theory_fs) < 3.0 * f.se);
    }
    // The oracle is resolved: at 0.3 dt the cusped law 3 (kT/m) s^2 is 0.3 of 6 D t and 10 %
    // below the phase-averaged law; at 1.5 dt it is 17 % below 6 D t. These alternatives must
    // be excluded by many SE (>= 6 SE demanded here; expected ~50, ~8 and ~13 SE).
    const MeanSe at03 = mean_se(sq[s][0]);
    const MeanSe at15 = mean_se(sq[s][2]);
    CHECK(std::abs(at03.mean - 6 * d_t * 0.3 * dt) > 6.0 * at03.se);
    CHECK(std::abs(at03.mean - theory::free_msd_phase_averaged(0.3 * dt, kT, m, dt)) > 6.0 * at03.se);
    CHECK(std::abs(at15.mean - 6 * d_t * 1.5 * dt) > 6.0 * at15.se);
  }
  WARN("free Brownian particle test: " << seconds_since(start) << " s, "
                                       << sim.counters().translational_redraws << " redraws");
}

// ------------------------------------------------------------------------------------------
// 2. Free Brownian rotor
// ------------------------------------------------------------------------------------------

TEST_CASE("brownian: free rotor orientational correlation from a redraw matches f_l(dt_r)^n f_l(s)",
          "[brownian]") {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = 1000;
  const Species& a = free_gas_species[0];
  // dt_r with x_r = kT dt_r^2 / I = 0.15 for species 0 (0.435 for species 1), so that P_2 is
  // still resolved after a few intervals; dt_t from Stokes-Einstein-Debye for species 0,
  // dt_t / dt_r = 4/(3 k) (physics.md sec. 4; 10/3 for solid spheres), incommensurate with dt_r.
  const double dt_r = std::sqrt(0.15 * a.inertia() / kT);
  const double dt_t = 4.0 / (3.0 * a.k) * dt_r;
  SimulationOptions options;
  options.kT = kT;
  options.translational_redraw_interval = dt_t;
  options.rotational_redraw_interval = dt_r;
  options.seed = 21;
  Simulation sim = free_gas(n, kT, 20, options);
  const std::vector<double> lags = {0.4, 1.0, 2.5, 10.0, 40.0};  // in dt_r
  const int windows = 20;
  const int window_length = 41;  // windows [K_w, K_w + 40] dt_r share no spin draw
  REQUIRE(expected_free_collisions(n, kT, windows * window_length * dt_r) < 0.1);
  std::vector<std::vector<double>> c1[2], c2[2];
  std::vector<double> e_rot[2];
  for (int s = 0; s < 2; ++s) c1[s].resize(lags.size()), c2[s].resize(lags.size());
  std::vector<Vec3> u0(n);
  for (int w = 0; w < windows; ++w) {
    const double k0 = 1.0 + window_length * w;
    sim.run_until(k0 * dt_r);  // the engine's rotational redraw time (epoch + 1) * dt_r
    for (uint32_t i = 0; i < n; ++i) u0[i] = sim.orientation(i) * Vec3::UnitZ();
    for (std::size_t l = 0; l < lags.size(); ++l) {
      sim.run_until((k0 + lags[l]) * dt_r);
      // E_rot samples: the five lags fall in different rotational intervals of one window,
      // hence are independent (lag 1 sits exactly on a redraw: the spin is the new draw).
      double e[2] = {0, 0};
      for (uint32_t i = 0; i < n; ++i) {
        const int s = static_cast<int>(i % 2);
        const double x = u0[i].dot(sim.orientation(i) * Vec3::UnitZ());
        c1[s][l].push_back(x);
        c2[s][l].push_back(p2(x));
        e[s] += 0.5 * sim.inertia(i) * sim.spin(i).squaredNorm();
      }
      for (int s = 0; s < 2; ++s) e_rot[s].push_back(e[s] / (0.5 * n));
    }
  }
  INFO("collisions " << sim.counters().collisions);
  REQUIRE(sim.counters().collisions == 0);
  for (int s = 0; s < 2; ++s) {
    const double inertia = free_gas_species[s].inertia();
    for (std::size_t l = 0; l < lags.size(); ++l) {
      const double t = lags[l] * dt_r;
      const double th1 = theory::brownian_rotor_orientational_correlation(1, t, kT, inertia, dt_r);
      const double th2 = theory::brownian_rotor_orientational_correlation(2, t, kT, inertia, dt_r);
      const double newton2 = theory::newtonian_rotor_orientational_correlation(2, t, kT, inertia);
      const MeanSe m1 = mean_se(c1[s][l]);
      const MeanSe m2 = mean_se(c2[s][l]);
      WARN("Brownian rotor, species " << s << " (x_r = " << kT * dt_r * dt_r / inertia << "), t = "
                                      << lags[l] << " dt_r: <P1> = " << m1.mean << " +- " << m1.se
                                      << " (exact " << th1 << "), <P2> = " << m2.mean << " +- " << m2.se
                                      << " (exact " << th2 << ", Newtonian f_2(t) " << newton2 << ")");
      // SE ~ sd(P_l)/sqrt(10^4) <= 0.006 (sd(P_1) <= 0.58, sd(P_2) <= 0.45 for isotropic u).
      CHECK(m1.se < 0.007);
      CHECK(std::abs(m1.mean - th1) < 3.0 * m1.se);
      CHECK(std::abs(m2.mean - th2) < 3.0 * m2.se);
    }
    // Resolution: at 2.5 dt_r the free (Newtonian) rotor would have decorrelated to f_2(t)
    // (0.047 vs 0.359 Brownian for species 0, ~70 SE; 0.006 vs 0.048 for species 1, ~9 SE):
    // demanded (> 6 SE) for species 0.
    if (s == 0) {
      const MeanSe m2 = mean_se(c2[s][2]);
      CHECK(std::abs(m2.mean - theory::newtonian_rotor_orientational_correlation(2, 2.5 * dt_r, kT, inertia)) >
            6.0 * m2.se);
    }
    // <E_rot> per particle = 3/2 kT (the bath's Maxwell draws; between draws a free spin is
    // constant). Per-particle sd = sqrt(3/2) kT; SE from the spread of the 100 sample means.
    const MeanSe e = mean_se(e_rot[s]);
    WARN("Brownian rotor, species " << s << ": <E_rot> = " << e.mean << " +- " << e.se
                                    << ", 3/2 kT = " << 1.5 * kT);
    CHECK(std::abs(e.mean - 1.5 * kT) < 3.0 * e.se);
  }
  WARN("free Brownian rotor test: " << seconds_since(start) << " s");
}

// ------------------------------------------------------------------------------------------
// 8. Dense Brownian gas of rough (Coulomb) spheres: both baths set 3/2 kT
// ------------------------------------------------------------------------------------------

TEST_CASE("brownian: rough Coulomb spheres in both baths have E_tr = E_rot = 3/2 kT", "[brownian]") {
  const auto start = std::chrono::steady_clock::now();
  ParticleState s = rough_mixture(500);
  const double phi = 0.35;
  const Box box = fcc_start(s, phi, kT, 801);
  const double t0 = rough_mixture_species[0].radius * std::sqrt(rough_mixture_species[0].mass / kT);
  // Melt the lattice with a Newtonian smooth elastic run (100 collisions per particle; the
  // Brownian dynamics at small dt_t would take ~1e5 intervals), then continue from that state.
  {
    SimulationOptions melt;
    melt.kT = kT;
    Simulation eq(std::move(s), box, melt);
    eq.run_collisions(100 * 250);
    s = rough_mixture(500);
    for (uint32_t i = 0; i < eq.size(); ++i) {
      s.position[i] = eq.position(i);
      s.velocity[i] = eq.velocity(i);
      s.spin[i] = eq.spin(i);
      s.orientation[i] = eq.orientation(i);
    }
  }
  SimulationOptions options;
  options.kT = kT;
  options.rule = coulomb_rule(0.5, 1.0);
  options.translational_redraw_interval = 2e-4 * t0;  // small: see the dissipation bias below
  options.rotational_redraw_interval = 0.3 * options.translational_redraw_interval;
  options.seed = 804;
  const double dt = options.translational_redraw_interval;
  Simulation sim(std::move(s), box, options);
  const std::size_t n = sim.size();
  sim.run_until(1000 * dt);  // the baths relax the Newtonian state
  sim.reset_counters();
  // Samples at phases 0.15, 0.45, 0.75 of each translational interval (mid-interval of the
  // rotational clock, dt_r = 0.3 dt_t), one set per interval; all velocities are redrawn every
  // interval and all spins three times per interval, so samples of different intervals are
  // independent (checked with blocks of 10 intervals).
  const int intervals = 5000;
  std::vector<double> etr[2], erot[2];
  const double k_start = 1000;
  for (int k = 0; k < intervals; ++k) {
    for (double phase : {0.15, 0.45, 0.75}) {
      sim.run_until((k_start + k + phase) * dt);
      double a[2] = {0, 0}, b[2] = {0, 0};
      for (uint32_t i = 0; i < n; ++i) {
        a[i % 2] += 0.5 * sim.mass(i) * sim.velocity(i).squaredNorm();
        b[i % 2] += 0.5 * sim.inertia(i) * sim.spin(i).squaredNorm();
      }
      for (int sp = 0; sp < 2; ++sp) etr[sp].push_back(a[sp] / (0.5 * n)), erot[sp].push_back(b[sp] / (0.5 * n));
    }
  }
  const auto& c = sim.counters();
  // Dissipation bias: between redraws the Coulomb collisions remove energy, so mid-interval
  // energies sit below 3/2 kT by at most the energy dissipated per particle since the last
  // redraw; bounded by the energy dissipated per particle per translational interval.
  const double loss = -c.energy_change / (static_cast<double>(n) * (intervals + 0.75));
  WARN("rough Brownian gas, phi = " << phi << ", dt_t = " << dt << ", dt_r = " << options.rotational_redraw_interval
                                    << ": " << c.collisions << " collisions (" << 2.0 * c.collisions / (n * intervals)
                                    << " per particle per dt_t), dissipated energy per particle per dt_t = " << loss
                                    << " = " << loss / kT << " kT, " << seconds_since(start) << " s");
  CHECK(c.collisions > 1000);     // rough collisions really happen between the redraws
  CHECK(c.energy_change < 0.0);   // and dissipate
  for (int sp = 0; sp < 2; ++sp) {
    // SE from the per-sample spread; per-sample sd ~ sqrt(3/2) kT / sqrt(N/2).
    const MeanSe a = mean_se(etr[sp]), b = mean_se(erot[sp]);
    WARN("  species " << sp << ": <E_tr> = " << a.mean << " +- " << a.se << ", <E_rot> = " << b.mean << " +- " << b.se
                      << ", 3/2 kT = " << 1.5 * kT);
    // Tolerance 3 SE plus the dissipation-bias bound, which must itself be below 1 SE (so the
    // test stays a 3-4 SE test of the bath temperatures).
    CHECK(loss < a.se);
    CHECK(std::abs(a.mean - 1.5 * kT) < 3.0 * a.se + loss);
    CHECK(std::abs(b.mean - 1.5 * kT) < 3.0 * b.se + loss);
    CHECK(a.se < 0.002 * kT);
  }
  CHECK(sim.min_separation_ratio() >= 1.0 - 1e-10);
}
