// States compressed by event-driven growth (core/growth_compression.hpp, the init stage's
// init.method compress) equilibrate to the same fluid as the FCC start of the engine's pressure
// tests (tests/core/test_engine_equilibrium.cpp): at phi = 0.45 the collision-virial Z agrees with
// Carnahan-Starling under that test's tolerances, and Z and g(r) agree with an FCC-started run
// within their standard errors. Units not 1 (a = 0.7, m = 2.3, kT = 0.6), fixed seeds.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "analysis/rdf.hpp"
#include "core/growth_compression.hpp"
#include "core/initial_state.hpp"
#include "core/simulation.hpp"
#include "support/stats.hpp"
#include "theory/hard_sphere_theory.hpp"

using namespace edbd;
using namespace edbd::test_support;

namespace {

constexpr double kT = 0.6, radius = 0.7, mass = 2.3, phi = 0.45;
constexpr std::size_t n_particles = 1372;

struct FluidRun {
  MeanSe z, z_first, z_second;
  double se_fine = 0, se_coarse = 0;
  analysis::RdfAccumulator rdf{3.0 * 2.0 * radius, 2.0 * radius / 50.0};
  analysis::RdfAccumulator fine{1.2 * 2.0 * radius, 2.0 * radius / 100.0};
  uint64_t compression_collisions = 0;
};

// measure_pressure's protocol (test_engine_equilibrium.cpp): 200 collisions per particle of
// Newtonian smooth elastic equilibration, then 40 blocks of about 80, Z_b = 1 + W_b/(2 E tau_b);
// one g(r) frame at the end of each block (frames at fixed times, not at collisions).
void run_fluid(ParticleState s, const Box& box, FluidRun& out) {
  SimulationOptions options;
  options.kT = kT;
  Simulation sim(std::move(s), box, options);
  const double half_n = 0.5 * static_cast<double>(sim.size());
  sim.run_collisions(static_cast<uint64_t>(0.5 * 200 * half_n));
  const double t_half = sim.time();
  const uint64_t c_half = sim.counters().collisions;
  sim.run_collisions(static_cast<uint64_t>(0.5 * 200 * half_n));
  const double rate = static_cast<double>(sim.counters().collisions - c_half) / (sim.time() - t_half);
  const double tau = 80 * half_n / rate;
  const double energy = sim.translational_kinetic_energy();
  const std::size_t blocks = 40;
  std::vector<double> z(blocks);
  double w_prev = sim.counters().virial, t_prev = sim.time();
  const double t0 = sim.time();
  std::vector<Vec3> r(sim.size());
  for (std::size_t b = 0; b < blocks; ++b) {
    sim.run_until(t0 + static_cast<double>(b + 1) * tau);
    const double w = sim.counters().virial;
    z[b] = 1.0 + (w - w_prev) / (2.0 * energy * (sim.time() - t_prev));
    w_prev = w, t_prev = sim.time();
    for (uint32_t i = 0; i < sim.size(); ++i) r[i] = sim.position(i);
    out.rdf.add_frame(r, sim.box());
    out.fine.add_frame(r, sim.box());
  }
  const MeanSe fine = block_mean_se(z, 0, blocks, 1), coarse = block_mean_se(z, 0, blocks, 2);
  out.z = fine;
  out.z.se = std::max(fine.se, coarse.se);
  out.se_fine = fine.se, out.se_coarse = coarse.se;
  out.z_first = block_mean_se(z, 0, blocks / 2, 1);
  out.z_second = block_mean_se(z, blocks / 2, blocks, 1);
}

}  // namespace

TEST_CASE("compressed states: growth-compressed fluid at phi = 0.45 has the pressure and g(r) of the FCC start",
          "[analysis][compression][slow]") {
  // The init stage's route: random insertion at phi = 0.2, then growth at the config's default
  // rate d sigma/dt = 0.02 sqrt(kT/m).
  FluidRun grown, fcc;
  {
    ParticleState s = ParticleState::uniform(n_particles, radius, mass, 0.4);
    const Box start = place_randomly(s, 0.2, 4511);
    assign_maxwell_boltzmann(s, kT, 4512);
    GrowthCompressionOptions o;
    o.kT = kT;
    o.growth_rate = growth_rate_for(s, kT, 0.02);
    const GrowthCompressionResult c = compress_by_growth(s, start, phi, o);
    grown.compression_collisions = c.collisions;
    run_fluid(std::move(s), c.box, grown);
  }
  {
    ParticleState s = ParticleState::uniform(n_particles, radius, mass, 0.4);
    const Box box = place_on_fcc_lattice(s, phi, 4504);
    assign_maxwell_boltzmann(s, kT, 4505);
    run_fluid(std::move(s), box, fcc);
  }
  const double cs = theory::cs_compressibility_factor(phi);
  WARN("Z grown = " << grown.z.mean << " +- " << grown.z.se << " (halves " << grown.z_first.mean << " / "
                    << grown.z_second.mean << ", " << grown.compression_collisions
                    << " compression collisions), Z fcc = " << fcc.z.mean << " +- " << fcc.z.se
                    << ", Z_CS = " << cs);
  // The pressure test's checks (test_engine_equilibrium.cpp check_pressure) for the grown start.
  CHECK(grown.se_coarse < 1.6 * grown.se_fine);
  REQUIRE(grown.z.se / grown.z.mean < 1e-3);
  CHECK(std::abs(grown.z_first.mean - grown.z_second.mean) < 4.0 * std::hypot(grown.z_first.se, grown.z_second.se));
  CHECK(std::abs(grown.z.mean - cs) / cs < 5e-3);
  // Same pressure as the FCC start: within 4 combined standard errors.
  CHECK(std::abs(grown.z.mean - fcc.z.mean) < 4.0 * std::hypot(grown.z.se, fcc.z.se));
  // Same g(r) out to 3 sigma: per bin within 5 combined standard errors of the 40 frames (frames
  // nearly independent; the 5 covers the ~1.3 variance inflation the g(r) test measures, over 100
  // bins), and chi2 per bin below 2 (1 expected, ~1.3 with that inflation).
  const double sigma = 2.0 * radius;
  const auto g1 = grown.rdf.g(), e1 = grown.rdf.g_error(), g2 = fcc.rdf.g(), e2 = fcc.rdf.g_error();
  const auto lo = grown.rdf.r_lo();
  double chi2 = 0.0, worst = 0.0;
  int used = 0;
  for (std::size_t b = 0; b < grown.rdf.bins(); ++b) {
    if (lo[b] < sigma * (1 - 1e-9)) {
      CHECK(g1[b] == 0.0);  // no overlaps
      continue;
    }
    const double se = std::hypot(e1[b], e2[b]);
    INFO("r/sigma = " << lo[b] / sigma << ": g grown " << g1[b] << ", g fcc " << g2[b] << ", se " << se);
    CHECK(std::abs(g1[b] - g2[b]) <= 5.0 * se);
    chi2 += (g1[b] - g2[b]) * (g1[b] - g2[b]) / (se * se);
    worst = std::max(worst, std::abs(g1[b] - g2[b]) / se);
    ++used;
  }
  const auto c1 = grown.fine.contact_value(sigma, 0.1 * sigma, 2), c2 = fcc.fine.contact_value(sigma, 0.1 * sigma, 2);
  std::printf("[compressed states] phi = 0.45: g(r) grown vs fcc chi2/bin = %.2f over %d bins, worst %.2f se; "
              "contact %.4f +- %.4f vs %.4f +- %.4f (CS %.4f)\n",
              chi2 / used, used, worst, c1.value, c1.error, c2.value, c2.error, theory::cs_contact_value(phi));
  CHECK(chi2 / used < 2.0);
  CHECK(std::abs(c1.value - c2.value) <= 3.0 * std::hypot(c1.error, c2.error));
}
