// Tests of src/theory/homogeneous_cooling.hpp: the rough-sphere cooling ODE of physics.md s7, its RK4
// integrator, and a Monte Carlo check of the ODE coefficients against the constant-beta collision rule.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "theory/hard_sphere_theory.hpp"
#include "theory/homogeneous_cooling.hpp"

using namespace edbd::theory;

namespace {
using V = std::array<double, 3>;
V operator+(V a, V b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V operator-(V a, V b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V operator*(double s, V a) { return {s * a[0], s * a[1], s * a[2]}; }
double dot(V a, V b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V cross(V a, V b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }

struct McResult {
  double dEtr, dEtr_se, dErot, dErot_se, rate, rate_se, max_rule_err, max_dE_err;
};

// Collision-weighted Monte Carlo: v_i, v_j ~ Maxwell(T_tr/m), w_i, w_j ~ Maxwell(T_rot/I), n uniform on
// the sphere (from j to i); weight Theta(-n.g)|n.g| (hard-sphere collision kernel, g = v_i - v_j). The
// constant-beta rule of physics.md s3 is applied to the full vectors, and the exact changes of
// translational and rotational energy of the pair are averaged with that weight.
McResult collision_monte_carlo(double mass, double radius, double kfac, double e_n, double beta, double T_tr,
                               double T_rot, long samples, unsigned long long seed) {
  const double I = kfac * mass * radius * radius;
  const double m_ij = 0.5 * mass;
  const double m_t = 1.0 / (2.0 / mass + 2.0 * radius * radius / I);  // physics.md s3, identical spheres
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  const double sv = std::sqrt(T_tr / mass), sw = std::sqrt(T_rot / I);
  auto gauss = [&](double s) { return V{s * nd(rng), s * nd(rng), s * nd(rng)}; };
  double W = 0, W2 = 0, WX = 0, W2X = 0, W2XX = 0, WY = 0, W2Y = 0, W2YY = 0;
  double max_rule_err = 0, max_dE_err = 0;
  for (long s = 0; s < samples; ++s) {
    const V vi = gauss(sv), vj = gauss(sv), wi = gauss(sw), wj = gauss(sw);
    V n = gauss(1.0);
    n = (1.0 / std::sqrt(dot(n, n))) * n;
    const V g = vi - vj;
    const double w = std::max(0.0, -dot(n, g));
    W += w;
    W2 += w * w;
    if (w == 0.0) continue;
    const V vc = g - cross(radius * wi + radius * wj, n);
    const V vcn = dot(n, vc) * n;
    const V vct = vc - vcn;
    const V dp = (-m_ij * (1.0 + e_n)) * vcn - (m_t * (1.0 + beta)) * vct;
    const V vi2 = vi + (1.0 / mass) * dp, vj2 = vj - (1.0 / mass) * dp;
    const V wi2 = wi - (radius / I) * cross(n, dp), wj2 = wj - (radius / I) * cross(n, dp);
    const double dEtr = 0.5 * mass * (dot(vi2, vi2) + dot(vj2, vj2) - dot(vi, vi) - dot(vj, vj));
    const double dErot = 0.5 * I * (dot(wi2, wi2) + dot(wj2, wj2) - dot(wi, wi) - dot(wj, wj));
    // sanity of the hand-coded rule: n.v_c' = -e_n n.v_c, v_ct' = -beta v_ct, and the closed-form dE
    const V vc2 = (vi2 - vj2) - cross(radius * wi2 + radius * wj2, n);
    const V vcn2 = dot(n, vc2) * n, vct2 = vc2 - vcn2;
    const double scale = std::sqrt(dot(vc, vc));
    max_rule_err = std::max(max_rule_err, std::abs(dot(n, vc2) + e_n * dot(n, vc)) / scale);
    const V dt_err = vct2 + beta * vct;
    max_rule_err = std::max(max_rule_err, std::sqrt(dot(dt_err, dt_err)) / scale);
    const double dE = -0.5 * m_ij * (1 - e_n * e_n) * dot(vcn, vcn) - 0.5 * m_t * (1 - beta * beta) * dot(vct, vct);
    const double Escale = 0.5 * mass * (dot(vi, vi) + dot(vj, vj)) + 0.5 * I * (dot(wi, wi) + dot(wj, wj));
    max_dE_err = std::max(max_dE_err, std::abs(dEtr + dErot - dE) / Escale);
    WX += w * dEtr;
    W2X += w * w * dEtr;
    W2XX += w * w * dEtr * dEtr;
    WY += w * dErot;
    W2Y += w * w * dErot;
    W2YY += w * w * dErot * dErot;
  }
  const double N = static_cast<double>(samples);
  McResult r{};
  r.dEtr = WX / W;
  r.dErot = WY / W;
  // ratio-estimator standard error: var(sum w (X - mu)) / (sum w)^2
  r.dEtr_se = std::sqrt(W2XX - 2 * r.dEtr * W2X + r.dEtr * r.dEtr * W2) / W;
  r.dErot_se = std::sqrt(W2YY - 2 * r.dErot * W2Y + r.dErot * r.dErot * W2) / W;
  r.rate = W / N;  // <Theta(-n.g)|n.g|> over uniform n
  r.rate_se = std::sqrt((W2 / N - r.rate * r.rate) / N);
  r.max_rule_err = max_rule_err;
  r.max_dE_err = max_dE_err;
  return r;
}
}  // namespace

TEST_CASE("theory: cooling coefficients and energy conservation of the ODE", "[theory][cooling]") {
  for (double k : {0.4, 0.25, 2.0 / 3.0}) {
    // (i) e_n = 1, beta = +1 conserves energy per collision; the ODE must conserve T_tr + T_rot.
    const auto c = cooling_coefficients_cs(0.2, 1.3, 1.7, k, 1.0, 1.0);
    const double expect = k / ((1 + k) * (1 + k));  // A = B = C = k/(1+k)^2 (derived in the header)
    CHECK(c.A == Approx(expect).epsilon(1e-15));
    CHECK(c.B == Approx(expect).epsilon(1e-15));
    CHECK(c.C == Approx(expect).epsilon(1e-15));
    for (double Ttr : {0.3, 1.0, 2.7})
      for (double Trot : {0.0, 0.9, 4.0}) {
        const auto d = cooling_rhs(c, Ttr, Trot);
        CHECK(std::abs(d[0] + d[1]) <= 8e-16 * (std::abs(d[0]) + std::abs(d[1]) + c.G * std::pow(Ttr, 1.5)));
      }
    CHECK(cooling_asymptotic_ratio(c) == Approx(1.0).epsilon(1e-15));  // equipartition
    const auto traj = integrate_cooling(c, 2.0, 0.1, {1.0, 10.0, 100.0}, 0.01);
    for (const auto& s : traj) CHECK(s.T_tr + s.T_rot == Approx(2.1).epsilon(1e-13));
    CHECK(traj.back().T_rot / traj.back().T_tr == Approx(1.0).epsilon(1e-9));
  }
  // smooth spheres: beta = -1 decouples rotation
  const auto s = cooling_coefficients_cs(0.2, 1.3, 1.7, 0.4, 0.9, -1.0);
  CHECK(s.B == 0.0);
  CHECK(s.C == 0.0);
  CHECK(s.A == Approx(0.25 * (1 - 0.81)).epsilon(1e-15));
  CHECK_THROWS(cooling_asymptotic_ratio(s));
  CHECK_THROWS(cooling_coefficients_cs(0.2, 1.3, 1.7, 0.4, 1.1, 0.0));
}

TEST_CASE("theory: cooling ODE exact solutions (Haff's law)", "[theory][cooling]") {
  // beta = -1: dT/dt = -G A T^{3/2} exactly -> T0/(1 + G A sqrt(T0) t/2)^2. RK4 with h = 1e-3 t_0:
  // global error ~ h^4 ~ 1e-12 relative; tolerance 1e-10.
  const auto s = cooling_coefficients_cs(0.25, 2.2, 0.6, 0.4, 0.8, -1.0);
  const double T0 = 1.9;
  const double t0 = 2.0 / (s.G * s.A * std::sqrt(T0));
  std::vector<double> times{0.0, 0.3 * t0, t0, 5 * t0, 30 * t0};
  auto tr = integrate_cooling(s, T0, 0.7, times, 1e-3 * t0);
  for (const auto& st : tr) {
    CHECK(st.T_tr == Approx(haff_temperature(T0, s.G * s.A, st.t)).epsilon(1e-10));
    CHECK(st.T_rot == Approx(0.7).epsilon(1e-15));  // spins untouched
  }
  // rough: starting at the asymptotic ratio r*, the ratio stays put and T_tr follows Haff's law with
  // a_eff = A - B r* (exact reduction of the ODE).
  const auto c = cooling_coefficients_cs(0.25, 2.2, 0.6, 0.4, 0.8, 0.2);
  const double r = cooling_asymptotic_ratio(c);
  const double h = (c.A - c.C) / (2 * c.B);
  CHECK(c.B * r * r + (c.C - c.A) * r - c.B == Approx(0.0).margin(1e-15));  // root of the ratio equation
  CHECK(r == Approx(h + std::sqrt(1 + h * h)).epsilon(1e-15));
  const double aeff = c.A - c.B * r;
  CHECK(aeff == Approx(c.C - c.B / r).epsilon(1e-12));  // the same decay rate for T_rot
  const double t1 = 2.0 / (c.G * aeff * std::sqrt(T0));
  auto rt = integrate_cooling(c, T0, r * T0, {0.5 * t1, 3 * t1, 20 * t1}, 1e-3 * t1);
  for (const auto& st : rt) {
    CHECK(st.T_tr == Approx(haff_temperature(T0, c.G * aeff, st.t)).epsilon(1e-10));
    CHECK(st.T_rot / st.T_tr == Approx(r).epsilon(1e-10));
  }
  // from T_rot = 0 the ratio converges to r* (long run: 1e4 t1)
  auto lt = integrate_cooling(c, T0, 0.0, {1e4 * t1}, 0.01 * t1);
  CHECK(lt.back().T_rot / lt.back().T_tr == Approx(r).epsilon(1e-6));
}

TEST_CASE("theory: cooling RK4 fourth-order convergence", "[theory][cooling]") {
  const auto c = cooling_coefficients_cs(0.15, 1.0, 2.5, 0.35, 0.7, 0.5);
  const double T0 = 3.0;
  const double tau = 1.0 / (c.G * std::sqrt(T0));  // natural time unit
  const std::vector<double> grid{2 * tau, 5 * tau};
  const auto ref = integrate_cooling(c, T0, 0.2, grid, tau / 6400);
  std::vector<double> err;
  for (double h : {tau / 20, tau / 40, tau / 80}) {
    const auto a = integrate_cooling(c, T0, 0.2, grid, h);
    err.push_back(std::abs(a.back().T_tr - ref.back().T_tr) + std::abs(a.back().T_rot - ref.back().T_rot));
  }
  // classical RK4: error ratio 2^4 = 16 per halving; allow [13, 19] (pre-asymptotic terms ~ h^5).
  INFO("errors " << err[0] << " " << err[1] << " " << err[2]);
  CHECK(err[0] / err[1] > 13.0);
  CHECK(err[0] / err[1] < 19.0);
  CHECK(err[1] / err[2] > 13.0);
  CHECK(err[1] / err[2] < 19.0);
  CHECK_THROWS(integrate_cooling(c, T0, 0.2, {1.0, 0.5}, 0.1));
}

TEST_CASE("theory: cooling ODE coefficients against a Monte Carlo of the collision rule", "[theory][cooling][mc][slow]") {
  // Compared quantities (per collision, collision-weighted averages; per unit time by w_E/3):
  //   <dE_tr>_c  (MC) vs ODE  -4 (A T_tr - B T_rot)  == (3/w_E) dT_tr/dt
  //   <dE_rot>_c (MC) vs ODE   4 (B T_tr - C T_rot)  == (3/w_E) dT_rot/dt
  //   collision frequency 4 pi n g sigma^2 <Theta(-n.g)|n.g|> (MC) vs Enskog w_E.
  // Tolerance: 5 standard errors of the MC (ratio estimator). 3e6 samples, fixed seeds.
  struct Case {
    double phi, sigma, mass, k, e_n, beta, T_tr, T_rot;
    unsigned long long seed;
  };
  for (const Case& cs : {Case{0.2, 1.3, 1.7, 0.4, 0.8, 0.3, 1.2, 0.5, 12345ULL},
                         Case{0.1, 2.2, 0.6, 0.25, 0.95, -0.6, 0.7, 1.4, 67890ULL},
                         Case{0.3, 1.0, 1.0, 0.4, 1.0, 1.0, 0.9, 0.2, 4242ULL}}) {
    const double radius = 0.5 * cs.sigma;
    const auto mc = collision_monte_carlo(cs.mass, radius, cs.k, cs.e_n, cs.beta, cs.T_tr, cs.T_rot, 3000000, cs.seed);
    const auto c = cooling_coefficients_cs(cs.phi, cs.sigma, cs.mass, cs.k, cs.e_n, cs.beta);
    const double ode_tr = -4.0 * (c.A * cs.T_tr - c.B * cs.T_rot);
    const double ode_rot = 4.0 * (c.B * cs.T_tr - c.C * cs.T_rot);
    const double n = number_density_from_diameter(cs.phi, cs.sigma);
    const double gc = cs_contact_value(cs.phi);
    const double wE = enskog_collision_frequency(n, cs.sigma, gc, cs.T_tr, cs.mass);
    const double rate_mc = 4.0 * kPi * n * gc * cs.sigma * cs.sigma * mc.rate;
    const double rate_se = 4.0 * kPi * n * gc * cs.sigma * cs.sigma * mc.rate_se;
    const auto rhs = cooling_rhs(c, cs.T_tr, cs.T_rot);
    std::printf(
        "[theory cooling MC] phi=%.2f e_n=%.2f beta=%.2f k=%.2f T_tr=%.2f T_rot=%.2f: "
        "<dE_tr> MC %.6f +- %.6f ODE %.6f | <dE_rot> MC %.6f +- %.6f ODE %.6f | "
        "w MC %.6f +- %.6f Enskog %.6f | dTtr/dt MC %.6f ODE %.6f | dTrot/dt MC %.6f ODE %.6f\n",
        cs.phi, cs.e_n, cs.beta, cs.k, cs.T_tr, cs.T_rot, mc.dEtr, mc.dEtr_se, ode_tr, mc.dErot, mc.dErot_se, ode_rot,
        rate_mc, rate_se, wE, wE / 3 * mc.dEtr, rhs[0], wE / 3 * mc.dErot, rhs[1]);
    INFO("dEtr " << mc.dEtr << " +- " << mc.dEtr_se << " vs " << ode_tr << "; dErot " << mc.dErot << " +- "
                 << mc.dErot_se << " vs " << ode_rot);
    CHECK(mc.max_rule_err < 1e-12);  // the hand-coded rule really gives n.v_c' = -e_n n.v_c, v_ct' = -beta v_ct
    CHECK(mc.max_dE_err < 1e-12);    // and the closed-form dE of physics.md s3
    CHECK(std::abs(mc.dEtr - ode_tr) < 5 * mc.dEtr_se);
    CHECK(std::abs(mc.dErot - ode_rot) < 5 * mc.dErot_se);
    CHECK(std::abs(rate_mc - wE) < 5 * rate_se);
    // the ODE right-hand side is exactly (w_E/3) times the ODE per-collision changes
    CHECK(rhs[0] == Approx(wE / 3 * ode_tr).epsilon(1e-13));
    CHECK(rhs[1] == Approx(wE / 3 * ode_rot).epsilon(1e-13));
  }
}
