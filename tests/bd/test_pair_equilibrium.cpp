// Two particles in a periodic box: the exact low-density limit of the Brownian dynamics engine's
// equilibrium (docs/physics.md section 8). With the interaction range below L/2 the minimum-image
// separation d is distributed over the cube [-L/2, L/2)^3 as exp(-V(|d|)/kT) / Q,
// Q = L^3 - 2 B_2, so exactly (for any box, no O(rho) corrections)
//   g(r) = L^3 exp(-V(r)/kT) / Q                      (pair correlation, r < L/2)
//   Z = 1 + <r.F> / (3 N kT) = 1 + B_2 / Q            (N = 2: <r.F> = 6 kT B_2 / Q; the
//                                                      N-particle form is Z = 1 + (N-1) B_2/V + ...)
// with B_2 the closed form of the inverse power law (the cut at 2.5 sigma changes it by < 1e-3,
// see test_pair_potential.cpp). Many independent boxes (different seeds) give the standard errors
// from the box-to-box spread. Leimkuhler-Matthews at dt = 2e-4 sigma^2/D: its configurational
// error O(dt^2) is far below the statistical one (test_stationarity.cpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "bd/brownian_dynamics.hpp"
#include "support/stats.hpp"

using namespace edbd;
using namespace edbd::bd;
using namespace edbd::test_support;

TEST_CASE("bd engine: two particles sample g(r) = exp(-V/kT) and Z = 1 + B_2/Q exactly", "[bd]") {
  const double kT = 0.7, radius = 0.55, sigma = 2 * radius, D = 1.3;
  const PairPotential potential = inverse_power_law(12, kT);  // epsilon = kT, cutoff 2.5 sigma
  const double edge = 2.0 * (2.5 + 0.3) * sigma * 1.01;         // just above twice the list reach
  const double tau = sigma * sigma / D;
  const double dt = 2e-4 * tau, duration = 300.0 * tau;
  const int boxes = 24;
  const double B2 = inverse_power_law_second_virial(12, kT, kT, sigma);
  const double Q = edge * edge * edge - 2.0 * B2;

  // Histogram of r in [0.85, 1.65) sigma, bins of 0.05 sigma, sampled every 10 steps.
  const double r_lo = 0.85 * sigma, bin = 0.05 * sigma;
  const int bins = 16;
  std::vector<std::vector<double>> fraction(bins);  // per bin: the fraction of samples, per box
  std::vector<double> z_minus_1;
  for (int b = 0; b < boxes; ++b) {
    ParticleState s = ParticleState::uniform(2, radius, 1.0, 0.4);
    s.position[0] = Vec3(0.1, 0.2, 0.3) * edge;
    s.position[1] = Vec3(0.6, 0.7, 0.8) * edge;
    BrownianOptions o;
    o.potential = potential;
    o.kT = kT;
    o.time_step = dt;
    o.integrator = Integrator::leimkuhler_matthews;
    o.translational_diffusion = {D, D};
    o.seed = 1000 + b;
    BrownianDynamics sim(s, Box(edge), o);
    sim.run_until(2.0 * tau);
    sim.reset_counters();
    std::vector<double> counts(bins, 0.0);
    uint64_t samples = 0;
    const uint64_t end = sim.step_at(sim.time() + duration);
    while (sim.step() < end) {
      sim.run_steps(10);
      const double r = sim.box().minimum_image(sim.position(0) - sim.position(1)).norm();
      const int k = static_cast<int>(std::floor((r - r_lo) / bin));
      if (k >= 0 && k < bins) counts[k] += 1.0;
      ++samples;
    }
    for (int k = 0; k < bins; ++k) fraction[k].push_back(counts[k] / samples);
    z_minus_1.push_back(sim.counters().virial_sum / (3.0 * 2.0 * kT * sim.counters().steps));
  }

  // Z: N = 2 exact form, B_2 closed form.
  const MeanSe z = mean_se(z_minus_1);
  INFO("Z - 1 = " << z.mean << " +- " << z.se << ", exact B_2/Q = " << B2 / Q);
  CHECK(std::abs(z.mean - B2 / Q) < 3.0 * z.se + 1e-3 * B2 / Q);
  CHECK(z.se < 0.05 * B2 / Q);  // resolved to better than 5 %

  // g(r): the probability of each shell against its exact integral (Simpson, 64 panels), and the
  // shape alone (each box's shell fractions divided by its total in the window), which removes
  // the fluctuation common to all shells (the time the pair spends close together).
  std::vector<double> exact(bins);
  double exact_total = 0.0;
  for (int k = 0; k < bins; ++k) {
    const double a = r_lo + k * bin;
    const auto density = [&](double r) {
      return 4.0 * 3.14159265358979323846 * r * r * std::exp(-pair_energy(potential, r, sigma) / kT) / Q;
    };
    double p = density(a) + density(a + bin);
    for (int m = 1; m < 64; ++m) p += (m % 2 ? 4.0 : 2.0) * density(a + m * bin / 64.0);
    exact[k] = p * bin / 64.0 / 3.0;
    exact_total += exact[k];
  }
  std::vector<double> box_total(boxes, 0.0);
  for (int k = 0; k < bins; ++k)
    for (int b = 0; b < boxes; ++b) box_total[b] += fraction[k][b];
  for (int k = 0; k < bins; ++k) {
    std::vector<double> shape;
    for (int b = 0; b < boxes; ++b) shape.push_back(fraction[k][b] / box_total[b]);
    const MeanSe f = mean_se(fraction[k]), g = mean_se(shape);
    INFO("shell " << (r_lo + k * bin) / sigma << " sigma: " << f.mean << " +- " << f.se << ", exact " << exact[k]
                  << "; shape " << g.mean << " +- " << g.se << ", exact " << exact[k] / exact_total);
    CHECK(std::abs(f.mean - exact[k]) < 3.5 * f.se);
    CHECK(std::abs(g.mean - exact[k] / exact_total) < 3.5 * g.se);
  }
  // The repulsive core is resolved: the innermost shell holds far fewer pairs than an ideal gas.
  CHECK(mean_se(fraction[0]).mean < 0.1 * 4.0 * 3.14159265358979323846 * r_lo * r_lo * bin / (edge * edge * edge));
}
