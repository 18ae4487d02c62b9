// Tests of src/theory/hard_sphere_theory.hpp: equations of state, Enskog, PY / Verlet-Weis structure.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "theory/hard_sphere_theory.hpp"

using namespace edbd::theory;

namespace {
constexpr double kEps = 2.220446049250313e-16;

// Composite Simpson of f on [a, b] with n (even) intervals.
template <class F>
double simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}

// S(k) = 1 + 4 pi n int_0^inf r^2 h(r) sin(kr)/(kr) dr from a PY grid: exact inner part (h = -1 on
// [0, sigma)) plus Simpson on each shell [j sigma, (j+1) sigma] (g is smooth inside a shell; kinks at
// the shell ends), truncated at the last complete shell. k = 0 gives the compressibility sum rule.
double structure_factor_from_rdf(const PercusYevickRdf& g, double k) {
  const double phi = g.phi(), sigma = g.sigma();
  const double n = number_density_from_diameter(phi, sigma);
  const auto& v = g.grid_values();
  const double h = g.grid_step();
  const int M = g.contact_index();
  const int shells = static_cast<int>((v.size() - 1) / M) - 1;
  auto kernel = [k](double r) { return k == 0.0 ? 1.0 : std::sin(k * r) / (k * r); };
  double integ = 0.0;
  for (int s = 1; s <= shells; ++s)
    for (int j = 0; j <= M; ++j) {
      const int i = s * M + j;
      const double r = i * h;
      const double w = (j == 0 || j == M) ? 1.0 : (j % 2 ? 4.0 : 2.0);
      integ += w * r * r * (v[i] - 1.0) * kernel(r);
    }
  integ *= h / 3.0;
  const double Q = k * sigma;
  const double inner = (k == 0.0) ? -sigma * sigma * sigma / 3.0 : -(std::sin(Q) - Q * std::cos(Q)) / (k * k * k);
  return 1.0 + 4.0 * kPi * n * (inner + integ);
}
}  // namespace

TEST_CASE("theory: number density from phi and radius", "[theory][hs]") {
  for (double a : {0.5, 1.0, 1.37}) {
    for (double phi : {0.05, 0.3, 0.494}) {
      const double n = number_density(phi, a);
      CHECK(n * (4.0 / 3.0) * kPi * a * a * a == Approx(phi).epsilon(4 * kEps));
      CHECK(number_density_from_diameter(phi, 2.0 * a) == Approx(n).epsilon(4 * kEps));
    }
  }
  CHECK_THROWS(number_density(0.1, 0.0));
}

TEST_CASE("theory: Carnahan-Starling identities", "[theory][hs]") {
  // Z = 1 + 4 phi g(sigma+) holds algebraically; only rounding (a few ulp of Z) can separate them.
  for (double phi = 0.01; phi < 0.6; phi += 0.01) {
    const double Z = cs_compressibility_factor(phi);
    CHECK(Z == Approx(1.0 + 4.0 * phi * cs_contact_value(phi)).epsilon(16 * kEps));
    // S(0) = 1 / d(phi Z)/d phi; central difference with step 1e-5: truncation ~1e-10 * f''' < 1e-8.
    const double hh = 1e-5;
    const double dpz = ((phi + hh) * cs_compressibility_factor(phi + hh) -
                        (phi - hh) * cs_compressibility_factor(phi - hh)) / (2 * hh);
    CHECK(cs_structure_factor_zero(phi) == Approx(1.0 / dpz).epsilon(1e-8));
  }
  // Hand value at phi = 0.3: Z = (1 + 0.3 + 0.09 - 0.027)/0.343 = 1.363/0.343 = 3.973760932944606.
  CHECK(cs_compressibility_factor(0.3) == Approx(3.973760932944606).epsilon(1e-14));
  CHECK_THROWS(cs_contact_value(1.0));
}

TEST_CASE("theory: integral of the Carnahan-Starling contact value", "[theory][hs]") {
  // Against composite Simpson quadrature of cs_contact_value with 2000 intervals: the error
  // h^4 (b - a) max|g''''| / 180 is about 1e-13 of the integral on [0.05, 0.6].
  const double a = 0.05, b = 0.6;
  const int n = 2000;
  const double h = (b - a) / n;
  double simpson = cs_contact_value(a) + cs_contact_value(b);
  for (int k = 1; k < n; ++k) simpson += (k % 2 ? 4.0 : 2.0) * cs_contact_value(a + k * h);
  simpson *= h / 3.0;
  CHECK(cs_contact_value_integral(a, b) == Approx(simpson).epsilon(1e-11));
  CHECK(cs_contact_value_integral(0.3, 0.3) == 0.0);
  CHECK(cs_contact_value_integral(0.2, 0.4) == Approx(-cs_contact_value_integral(0.4, 0.2)).epsilon(1e-15));
  CHECK_THROWS(cs_contact_value_integral(0.0, 0.3));
}

TEST_CASE("theory: Percus-Yevick equation-of-state routes and S(0)", "[theory][hs][py]") {
  for (double phi = 0.02; phi < 0.6; phi += 0.02) {
    // virial route: Z_v = 1 + 4 phi g_PY(sigma+)   (algebraic identity, rounding only)
    CHECK(py_virial_compressibility_factor(phi) == Approx(1.0 + 4.0 * phi * py_contact_value(phi)).epsilon(16 * kEps));
    // compressibility route: S(0) = 1/(d(phi Z_c)/d phi); finite-difference truncation < 1e-8.
    const double hh = 1e-5;
    const double dpz = ((phi + hh) * py_compressibility_route_factor(phi + hh) -
                        (phi - hh) * py_compressibility_route_factor(phi - hh)) / (2 * hh);
    CHECK(py_structure_factor_zero(phi) == Approx(1.0 / dpz).epsilon(1e-8));
    // S(k -> 0) of the closed-form c(q) (series branch) equals (1-phi)^4/(1+2phi)^2: the k^2 term at
    // k sigma = 1e-6 is ~1e-12 relative.
    for (double sigma : {1.0, 2.0, 0.7})
      CHECK(py_structure_factor(1e-6 / sigma, phi, sigma) == Approx(py_structure_factor_zero(phi)).epsilon(1e-11));
  }
}

TEST_CASE("theory: PY c(q) closed form equals quadrature of c(r)", "[theory][hs][py]") {
  // 4 pi int_0^sigma r^2 c(r) sin(qr)/(qr) dr by Simpson with 4000 intervals: error
  // <~ (Q h)^4/180 * max|c| * 4 pi sigma^3 ~ 1e-10 sigma^3 for Q <= 30; tolerance 1e-8 sigma^3.
  for (double sigma : {1.0, 1.3, 2.0}) {
    for (double phi : {0.1, 0.3, 0.45}) {
      for (double Q : {1e-3, 0.5, 1.9999, 2.0, 2.0001, 3.0, 7.0, 15.0, 30.0}) {
        const double q = Q / sigma;
        // integrand on the closed interval [0, sigma] uses the left limit c(sigma-) (c jumps to 0 at
        // sigma); py_direct_correlation_r itself is checked against the polynomial below.
        const auto co = py_direct_correlation_coefficients(phi);
        auto f = [&](double r) {
          const double kern = (r == 0.0) ? 1.0 : std::sin(q * r) / (q * r);
          const double x = r / sigma;
          return -4.0 * kPi * r * r * (co.alpha + co.beta * x + co.gamma * x * x * x) * kern;
        };
        const double num = simpson(f, 0.0, sigma, 4000);
        const double closed = py_direct_correlation_q(q, phi, sigma);
        INFO("sigma " << sigma << " phi " << phi << " Q " << Q);
        CHECK(std::abs(closed - num) / (sigma * sigma * sigma) < 1e-8);
      }
      const auto co = py_direct_correlation_coefficients(phi);
      CHECK(co.gamma == Approx(0.5 * phi * co.alpha).epsilon(1e-15));
      for (double x : {0.0, 0.3, 0.999})
        CHECK(py_direct_correlation_r(x * sigma, phi, sigma) ==
              Approx(-(co.alpha + co.beta * x + co.gamma * x * x * x)).epsilon(1e-14));
      CHECK(py_direct_correlation_r(1.0001 * sigma, phi, sigma) == 0.0);
    }
  }
}

TEST_CASE("theory: PY S(k) large-k limit and peak", "[theory][hs][py]") {
  // Large k: n c(k) -> 24 phi (alpha + beta + gamma) cos(Q)/Q^2 (jump of c(r) at sigma), so
  // |S - 1| <= 24 phi |alpha+beta+gamma| / Q^2 (1 + O(1/Q)).
  const double phi = 0.45, sigma = 1.3;
  const auto c = py_direct_correlation_coefficients(phi);
  const double bound = 24.0 * phi * std::abs(c.alpha + c.beta + c.gamma);
  for (double Q : {1e3, 1e4, 1e5}) {
    const double s = py_structure_factor(Q / sigma, phi, sigma);
    CHECK(std::abs(s - 1.0) <= 1.01 * bound / (Q * Q) + 1e-14);
  }
  // Peak of S(k): physics.md s6 says "near k sigma ~ 7" for dense hard spheres. Coarse sanity check
  // only (the quantitative test is the quadrature above); located on a 1e-3 grid.
  double best = 0.0, kbest = 0.0;
  for (double Q = 4.0; Q < 10.0; Q += 1e-3) {
    const double s = py_structure_factor(Q / sigma, phi, sigma);
    if (s > best) {
      best = s;
      kbest = Q;
    }
  }
  CHECK(kbest > 6.5);
  CHECK(kbest < 7.5);
  CHECK(best > 1.0);
}

TEST_CASE("theory: PY g(r) contact value, convergence and Fourier consistency", "[theory][hs][py]") {
  for (double phi : {0.1, 0.3, 0.45}) {
    const double sigma = 1.7;
    PercusYevickRdf g(phi, sigma, 30.0 * sigma, 400);
    INFO("phi " << phi);
    // Contact value: Baxter's contact integral is done exactly, so only rounding (~1e-15) remains.
    CHECK(g.contact_value() == Approx(py_contact_value(phi)).epsilon(1e-13));
    CHECK(g(sigma) == Approx(py_contact_value(phi)).epsilon(1e-13));
    CHECK(g(0.999 * sigma) == 0.0);
    // Grid convergence (Richardson, O(M^-4)): M = 200 vs 400 agree to < 1e-8 (observed ~1e-11).
    PercusYevickRdf g2(phi, sigma, 5.0 * sigma, 200);
    for (double x : {1.05, 1.5, 2.3, 3.7}) CHECK(std::abs(g2(x * sigma) - g(x * sigma)) < 1e-8);
    // Independent check against the closed-form c(q): forward transform of the real-space solution.
    // Error budget: grid O(h^4) (~1e-10), truncation at 30 sigma where |h| < 1e-10 at phi = 0.45.
    // Tolerance 1e-6 (observed <= 6e-8 at phi = 0.45, 1e-10 at phi <= 0.3).
    CHECK(std::abs(structure_factor_from_rdf(g, 0.0) - py_structure_factor_zero(phi)) < 1e-6);
    for (double Q : {3.0, 7.0, 12.0})
      CHECK(std::abs(structure_factor_from_rdf(g, Q / sigma) - py_structure_factor(Q / sigma, phi, sigma)) < 1e-6);
  }
  CHECK_THROWS(PercusYevickRdf(0.3, 1.0, 0.5));
}

TEST_CASE("theory: Verlet-Weis corrections", "[theory][hs][vw]") {
  for (double phi : {0.2, 0.35, 0.45}) {
    const double sigma = 1.3;
    INFO("phi " << phi);
    const double pw = verlet_weis_phi(phi);
    CHECK(pw == Approx(phi - phi * phi / 16.0).epsilon(4 * kEps));
    const double d = sigma * std::cbrt(pw / phi);
    // S_VW(k) is the PY S of diameter d' at the true number density (n d'^3 pi/6 = phi_VW).
    for (double Q : {0.0, 2.0, 7.0, 20.0})
      CHECK(verlet_weis_structure_factor(Q / sigma, phi, sigma) ==
            Approx(py_structure_factor(Q / sigma, pw, d)).epsilon(1e-13));
    VerletWeisRdf g(phi, sigma, 30.0 * sigma, 1000);
    // Condition (1): contact value equals CS (interpolation error of the PY part cancels exactly,
    // because A is built from the same interpolant): rounding only.
    CHECK(g(sigma) == Approx(cs_contact_value(phi)).epsilon(1e-12));
    CHECK(g(0.99 * sigma) == 0.0);
    // Condition (2): compressibility sum rule reproduces CS S(0). Independent quadrature of
    // r^2 (g_VW - 1): Simpson with 400 intervals per sigma up to 30 sigma (kink of g_PY at 2 d' is
    // off-grid, O(h^2) locally ~1e-6). Tolerance 2e-5 absolute on S(0) (~0.05 % of S(0) at phi = 0.45).
    const double n = number_density_from_diameter(phi, sigma);
    double integ = 0.0;
    for (int s = 1; s < 29; ++s)
      integ += simpson([&](double r) { return r * r * (g(r) - 1.0); }, s * sigma, (s + 1) * sigma, 400);
    const double S0 = 1.0 + 4.0 * kPi * n * (-sigma * sigma * sigma / 3.0 + integ);
    CHECK(std::abs(S0 - cs_structure_factor_zero(phi)) < 2e-5);
    CHECK(g.A() > 0.0);
    CHECK(g.mu() > 0.0);
  }
}

TEST_CASE("theory: Enskog numbers at phi = 0.3 by hand", "[theory][hs][enskog]") {
  // sigma = 1.5, m = 2, kT = 0.8, phi = 0.3 (no unit parameters on purpose):
  //   n = 6 phi/(pi sigma^3) = 1.8/(3.375 pi) = 0.169765272631355
  //   g(sigma+) = 0.85/0.343 = 2.478134110787172
  //   n sigma^2 = 1.2/pi, so w_E = 4 (1.2/pi) g sqrt(0.4 pi) = 4.8 g sqrt(0.4/pi) = 4.244446876911544
  //   1/w_E = 0.235601959218687
  //   D_E = 3/(8 n sigma^2 g) sqrt(kT/(pi m)) = (3 pi/(9.6 g)) sqrt(0.4/pi) = 0.141361175531211
  // (evaluated with bc -l, 15 digits); tolerance 1e-13 relative (rounding of a few operations).
  const double phi = 0.3, sigma = 1.5, m = 2.0, kT = 0.8;
  CHECK(number_density_from_diameter(phi, sigma) == Approx(0.169765272631355).epsilon(1e-13));
  CHECK(cs_contact_value(phi) == Approx(2.478134110787172).epsilon(1e-13));
  CHECK(enskog_collision_frequency_cs(phi, sigma, kT, m) == Approx(4.244446876911544).epsilon(1e-13));
  CHECK(enskog_mean_free_time_cs(phi, sigma, kT, m) == Approx(0.235601959218687).epsilon(1e-13));
  CHECK(enskog_self_diffusion_cs(phi, sigma, kT, m) == Approx(0.141361175531211).epsilon(1e-13));
  // Scaling: w_E ~ sqrt(kT/m)/sigma at fixed phi; D_E ~ sigma sqrt(kT/m).
  CHECK(enskog_collision_frequency_cs(phi, 2 * sigma, 4 * kT, m) ==
        Approx(enskog_collision_frequency_cs(phi, sigma, kT, m)).epsilon(1e-13));
  CHECK(enskog_self_diffusion_cs(phi, 2 * sigma, kT, 4 * m) ==
        Approx(enskog_self_diffusion_cs(phi, sigma, kT, m)).epsilon(1e-13));
}

TEST_CASE("theory: dilute Brownian limit and van Blaaderen formulas", "[theory][hs]") {
  CHECK(dilute_brownian_long_time_ratio(0.0) == 1.0);
  CHECK(dilute_brownian_long_time_ratio(0.05) == Approx(0.9).epsilon(1e-15));
  CHECK(van_blaaderen_short_time_ratio(0.0) == 1.0);
  CHECK(van_blaaderen_long_time_ratio(0.0) == 1.0);
  // phi = 0.2 by hand: short 0.8/1.3; long 0.512/(1 + 0.3 + 0.08 + 0.024) = 0.512/1.404.
  CHECK(van_blaaderen_short_time_ratio(0.2) == Approx(0.8 / 1.3).epsilon(1e-15));
  CHECK(van_blaaderen_long_time_ratio(0.2) == Approx(0.512 / 1.404).epsilon(1e-15));
  // Initial slopes -2.5 (short) and -4.5 (long): central difference at 0, h = 1e-6 (error ~h^2).
  const double h = 1e-6;
  CHECK((van_blaaderen_short_time_ratio(h) - van_blaaderen_short_time_ratio(-h)) / (2 * h) == Approx(-2.5).epsilon(1e-8));
  CHECK((van_blaaderen_long_time_ratio(h) - van_blaaderen_long_time_ratio(-h)) / (2 * h) == Approx(-4.5).epsilon(1e-8));
}

TEST_CASE("theory: BMCSL mixture equation of state", "[theory][hs]") {
  // One species: Carnahan-Starling.
  for (double phi : {0.1, 0.3, 0.45}) {
    const double sigma = 1.4;
    const double n = number_density_from_diameter(phi, sigma);
    CHECK(bmcsl_compressibility_factor({sigma, sigma}, n) == Approx(cs_compressibility_factor(phi)).epsilon(1e-13));
  }
  // A binary mixture: the virial route Z = 1 + (2 pi/3) n sum_ij X_i X_j sigma_ij^3 g_ij with
  // Boublik's contact values g_ij = 1/(1 - x3) + 3 x2 z/(1 - x3)^2 + 2 x2^2 z^2/(1 - x3)^3,
  // z = d_i d_j/(d_i + d_j), sigma_ij = (d_i + d_j)/2, gives the same Z.
  const std::vector<double> d{1.0, 1.4, 1.4};  // number fractions 1/3, 2/3
  const double n = 0.31;
  double x[4] = {0, 0, 0, 0};
  for (int k = 0; k < 4; ++k)
    for (double di : d) x[k] += kPi / 6.0 * n * std::pow(di, k) / 3.0;
  const double om = 1.0 - x[3];
  double sum = 0.0;
  for (double di : d)
    for (double dj : d) {
      const double z = di * dj / (di + dj);
      const double g = 1.0 / om + 3.0 * x[2] * z / (om * om) + 2.0 * x[2] * x[2] * z * z / (om * om * om);
      sum += std::pow(0.5 * (di + dj), 3) * g / 9.0;
    }
  CHECK(bmcsl_compressibility_factor(d, n) == Approx(1.0 + 2.0 * kPi / 3.0 * n * sum).epsilon(1e-13));
  CHECK_THROWS(bmcsl_compressibility_factor({}, n));
  CHECK(cs_relative_accuracy == 0.003);  // physics.md s7: "within about 0.1-0.3 %"
}

TEST_CASE("theory: Q6 of the perfect fcc crystal", "[theory][hs]") {
  // The 12 nearest-neighbour bonds (+-1, +-1, 0) and permutations, and the addition theorem
  // Q6^2 = (1/144) sum_{b,b'} P_6(cos theta_bb').
  std::vector<std::array<double, 3>> bonds;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c)
        if (std::abs(a) + std::abs(b) + std::abs(c) == 2) bonds.push_back({double(a), double(b), double(c)});
  REQUIRE(bonds.size() == 12);
  const auto p6 = [](double x) {
    const double x2 = x * x;
    return (231.0 * x2 * x2 * x2 - 315.0 * x2 * x2 + 105.0 * x2 - 5.0) / 16.0;
  };
  double q2 = 0.0;
  for (const auto& u : bonds)
    for (const auto& v : bonds) q2 += p6((u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / 2.0) / 144.0;
  CHECK(fcc_q6() == Approx(std::sqrt(q2)).epsilon(1e-15));
  CHECK(fcc_q6() == Approx(0.574524).epsilon(1e-6));  // Steinhardt et al. 1983, table I
}
