// Stationarity of the canonical distribution under the Brownian dynamics engine, shown by a
// time-step series (docs/physics.md section 8). The oracle is the configurational temperature
// (Rugh 1997; Jepps, Ayton, Evans, physics.md s8): in the canonical ensemble, for any N and density,
//   <sum_i |F_i|^2> = kT <sum_i laplacian_i U>   exactly,
// so T_conf / T - 1 measures how far the sampled distribution is from the canonical one.
// Euler-Maruyama's stationary distribution is off by O(dt): e(dt) = a dt + b dt^2 with a > 0 and no
// dt-independent part; Leimkuhler-Matthews' by O(dt^2), below the resolution of this series
// (a few 1e-3) and far below Euler-Maruyama's. The steep potential makes the O(dt) error large:
// about 13 % at dt = 1e-5 tau (tau = sigma_eff^2 / D) for Euler-Maruyama.
// System: the pseudo-hard-sphere fluid at phi_eff = 0.3 (N = 256), the steepest potential of the
// engine, from a hard-sphere fluid equilibrated by the event-driven engine. Errors from 10 blocks
// of each run (the block means of T_conf are independent to the precision needed here).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "bd/brownian_dynamics.hpp"
#include "support/bd_systems.hpp"
#include "support/stats.hpp"

using namespace edbd;
using namespace edbd::bd;
using namespace edbd::test_support;

namespace {

struct Estimate {
  double value, se;
};

// T_conf / T - 1 over `duration` after `settle`, sampled every 5 steps, with its block error.
Estimate configurational_temperature_error(const FluidStart& start, const BrownianOptions& options,
                                           double settle, double duration) {
  BrownianDynamics sim(start.particles, start.box, options);
  sim.run_until(settle);
  const uint64_t first = sim.step(), last = sim.step_at(sim.time() + duration);
  const int blocks = 10;
  std::vector<double> block_value;
  for (int b = 0; b < blocks; ++b) {
    double f2 = 0.0, lap = 0.0;
    const uint64_t end = first + (last - first) * (b + 1) / blocks;
    while (sim.step() + 5 <= end) {
      sim.run_steps(5);
      const ConfigurationalTerms c = sim.configurational_terms();
      f2 += c.force_squared;
      lap += c.laplacian;
    }
    block_value.push_back(f2 / (options.kT * lap) - 1.0);
  }
  const MeanSe m = mean_se(block_value);
  return {m.mean, m.se};
}

// Weighted least squares y = X beta (a few columns); beta, its standard errors and chi^2.
struct Fit {
  std::vector<double> beta, se;
  double chi2;
};
Fit least_squares(const std::vector<std::vector<double>>& x, const std::vector<Estimate>& y) {
  const std::size_t p = x[0].size(), n = y.size();
  std::vector<std::vector<double>> a(p, std::vector<double>(p, 0.0));
  std::vector<double> rhs(p, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double w = 1.0 / (y[k].se * y[k].se);
    for (std::size_t i = 0; i < p; ++i) {
      rhs[i] += w * x[k][i] * y[k].value;
      for (std::size_t j = 0; j < p; ++j) a[i][j] += w * x[k][i] * x[k][j];
    }
  }
  // Invert the small p x p normal matrix by Gauss-Jordan elimination.
  std::vector<std::vector<double>> inv(p, std::vector<double>(p, 0.0));
  for (std::size_t i = 0; i < p; ++i) inv[i][i] = 1.0;
  for (std::size_t c = 0; c < p; ++c) {
    const double pivot = a[c][c];
    for (std::size_t j = 0; j < p; ++j) a[c][j] /= pivot, inv[c][j] /= pivot;
    for (std::size_t r = 0; r < p; ++r)
      if (r != c) {
        const double f = a[r][c];
        for (std::size_t j = 0; j < p; ++j) a[r][j] -= f * a[c][j], inv[r][j] -= f * inv[c][j];
      }
  }
  Fit fit{std::vector<double>(p, 0.0), std::vector<double>(p, 0.0), 0.0};
  for (std::size_t i = 0; i < p; ++i) {
    for (std::size_t j = 0; j < p; ++j) fit.beta[i] += inv[i][j] * rhs[j];
    fit.se[i] = std::sqrt(inv[i][i]);
  }
  for (std::size_t k = 0; k < n; ++k) {
    double model = 0.0;
    for (std::size_t i = 0; i < p; ++i) model += fit.beta[i] * x[k][i];
    fit.chi2 += (y[k].value - model) * (y[k].value - model) / (y[k].se * y[k].se);
  }
  return fit;
}

}  // namespace

TEST_CASE("bd engine: the canonical distribution is stationary up to the integrators' order in dt", "[bd]") {
  const double kT = 0.8, radius = 0.6, D = 0.9;  // sigma_eff = 1.2, tau = sigma_eff^2 / D = 1.6
  const double tau = 4.0 * radius * radius / D;
  const FluidStart start = hard_sphere_fluid(256, radius, 0.3, 5);
  const PairPotential phs = pseudo_hard_sphere(kT / 1.5, kT);
  const std::vector<double> steps = {1e-5, 5e-6, 2.5e-6};  // dt / tau
  const std::vector<double> durations = {0.12, 0.16, 0.2};  // tau; longer where the error is small

  std::vector<Estimate> em, lm;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    for (const Integrator integrator : {Integrator::euler_maruyama, Integrator::leimkuhler_matthews}) {
      const bool euler = integrator == Integrator::euler_maruyama;
      if (!euler && k == 2) continue;  // Leimkuhler-Matthews at the two larger steps suffices
      const BrownianOptions o = bd_options(phs, kT, steps[k] * tau, integrator, D, 256, 77);
      const Estimate e = configurational_temperature_error(start, o, 0.01 * tau, durations[k] * tau);
      (euler ? em : lm).push_back(e);
      UNSCOPED_INFO((euler ? "EM" : "LM") << " dt = " << steps[k] << " tau: T_conf/T - 1 = " << e.value << " +- "
                                          << e.se);
    }
  }
  // Euler-Maruyama, first order: e = a dt + b dt^2 describes the series with the first-order
  // term resolved (a > 3 SE), a pure second-order law b dt^2 does not, and a free constant c in
  // e = c + a dt (the dt-independent error) is consistent with zero.
  std::vector<std::vector<double>> x_ab, x_b, x_ca;
  for (const double h : steps) x_ab.push_back({h, h * h}), x_b.push_back({h * h}), x_ca.push_back({1.0, h});
  const Fit ab = least_squares(x_ab, em), b2 = least_squares(x_b, em), ca = least_squares(x_ca, em);
  UNSCOPED_INFO("EM: e = a dt + b dt^2: a = " << ab.beta[0] << " +- " << ab.se[0] << ", b = " << ab.beta[1] << " +- "
                                             << ab.se[1] << ", chi2 = " << ab.chi2 << "; e = b dt^2: chi2 = "
                                             << b2.chi2 << "; e = c + a dt: c = " << ca.beta[0] << " +- "
                                             << ca.se[0] << ", chi2 = " << ca.chi2);
  CHECK(ab.beta[0] > 3.0 * ab.se[0]);
  CHECK(ab.chi2 < 6.6);   // 1 degree of freedom, P(chi2 > 6.6) = 0.01
  CHECK(b2.chi2 > 13.8);  // 2 degrees of freedom, P(chi2 > 13.8) = 0.001
  CHECK(std::abs(ca.beta[0]) < 3.0 * ca.se[0]);
  // Leimkuhler-Matthews (second order): consistent with zero at every dt, and resolved below
  // Euler-Maruyama's error where that is large.
  for (std::size_t k = 0; k < lm.size(); ++k) {
    CHECK(std::abs(lm[k].value) < 3.5 * lm[k].se);
    CHECK(em[k].value - std::abs(lm[k].value) > 3.0 * std::hypot(em[k].se, lm[k].se));
  }
}
