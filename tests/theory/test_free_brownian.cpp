// Tests of src/theory/free_brownian.hpp: exact free-particle EDBD forms (physics.md s7).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>

#include "theory/free_brownian.hpp"

using namespace edbd::theory;

namespace {
// Non-unit parameters on purpose (nothing may assume m = kT = 1).
constexpr double kT = 1.7, m = 0.65, dt = 0.013;
}  // namespace

TEST_CASE("theory: free MSD, origin at a redraw", "[theory][brownian]") {
  const double Dt = edbd_translational_diffusion(kT, m, dt);
  CHECK(Dt == Approx(kT * dt / (2 * m)).epsilon(1e-15));
  CHECK(free_msd_from_redraw(0.0, kT, m, dt) == 0.0);
  // Ballistic inside the first interval: 3 (kT/m) t^2.
  CHECK(free_msd_from_redraw(0.4 * dt, kT, m, dt) == Approx(3 * kT / m * 0.16 * dt * dt).epsilon(1e-14));
  for (int j = 1; j <= 50; ++j) {
    const double t = j * dt;
    // at multiples of dt the MSD lies exactly on 6 D_t t
    CHECK(free_msd_from_redraw(t, kT, m, dt) == Approx(6 * Dt * t).epsilon(1e-12));
    // continuity: left and right limits (eps = 1e-9 dt) differ by at most slope * eps, slope <= 6 (kT/m) dt
    const double eps = 1e-9 * dt;
    const double left = free_msd_from_redraw(t - eps, kT, m, dt), right = free_msd_from_redraw(t + eps, kT, m, dt);
    CHECK(std::abs(right - left) <= 6 * (kT / m) * dt * 2 * eps * 1.01 + 1e-12 * 6 * Dt * t);
    // slope: 6 (kT/m) dt just before the redraw (cusp), 0 just after (finite differences, h = 1e-6 dt)
    const double h = 1e-6 * dt;
    const double sl = (free_msd_from_redraw(t - h, kT, m, dt) - free_msd_from_redraw(t - 2 * h, kT, m, dt)) / h;
    const double sr = (free_msd_from_redraw(t + 2 * h, kT, m, dt) - free_msd_from_redraw(t + h, kT, m, dt)) / h;
    CHECK(sl == Approx(6 * (kT / m) * dt).epsilon(1e-4));
    CHECK(std::abs(sr) < 1e-4 * 6 * (kT / m) * dt);
  }
  // the two closed forms of physics.md s7 agree: 6 D_t t - 3 (kT/m) s (dt - s)
  for (double t = 0.0; t < 20 * dt; t += 0.0377 * dt) {
    const double n = std::floor(t / dt), s = t - n * dt;
    CHECK(free_msd_from_redraw(t, kT, m, dt) ==
          Approx(6 * Dt * t - 3 * (kT / m) * s * (dt - s)).epsilon(1e-12).margin(1e-15));
  }
}

TEST_CASE("theory: free MSD phase average of the redraw form", "[theory][brownian]") {
  // Origin at phase u after a redraw: the first flight lasts min(t, dt - u), after which the motion is
  // the redraw-origin process: MSD(u, t) = 3 (kT/m) min(t, dt-u)^2 + MSD_redraw(max(0, t-(dt-u))).
  // Average over u uniform in [0, dt) by the midpoint rule with 20000 nodes: the integrand is piecewise
  // quadratic with kinks, error O((dt/20000)^2) relative ~ 1e-8; tolerance 1e-7 relative.
  const int N = 20000;
  for (double t : {0.1 * dt, 0.5 * dt, 0.999 * dt, dt, 1.3 * dt, 2.5 * dt, 7.77 * dt, 40.2 * dt}) {
    double acc = 0.0;
    for (int i = 0; i < N; ++i) {
      const double u = (i + 0.5) * dt / N;
      const double first = std::min(t, dt - u);
      acc += 3 * (kT / m) * first * first + free_msd_from_redraw(std::max(0.0, t - (dt - u)), kT, m, dt);
    }
    acc /= N;
    INFO("t/dt = " << t / dt);
    CHECK(acc == Approx(free_msd_phase_averaged(t, kT, m, dt)).epsilon(1e-7));
  }
  // continuity of value and slope at t = dt; asymptote 6 D_t (t - dt/3)
  const double Dt = edbd_translational_diffusion(kT, m, dt);
  const double h = 1e-7 * dt;
  CHECK(free_msd_phase_averaged(dt - h, kT, m, dt) == Approx(free_msd_phase_averaged(dt + h, kT, m, dt)).epsilon(1e-6));
  const double sl = (free_msd_phase_averaged(dt, kT, m, dt) - free_msd_phase_averaged(dt - h, kT, m, dt)) / h;
  CHECK(sl == Approx(6 * Dt).epsilon(1e-5));
  CHECK(free_msd_phase_averaged(100 * dt, kT, m, dt) == Approx(6 * Dt * (100 * dt - dt / 3)).epsilon(1e-14));
}

TEST_CASE("theory: free Newtonian (ballistic) MSD", "[theory][brownian]") {
  // 3 (kT/m) t^2: equal to the redraw form inside the first interval, and its limit dt -> infinity.
  CHECK(free_msd_ballistic(0.0, kT, m) == 0.0);
  for (double t : {0.1 * dt, 0.5 * dt, 0.999 * dt}) {
    CHECK(free_msd_ballistic(t, kT, m) == Approx(free_msd_from_redraw(t, kT, m, dt)).epsilon(1e-15));
    CHECK(free_msd_ballistic(t, kT, m) == Approx(3 * kT / m * t * t).epsilon(1e-15));
  }
  CHECK(free_msd_ballistic(37.0, kT, m) == Approx(free_msd_from_redraw(37.0, kT, m, 1e6)).epsilon(1e-15));
  CHECK(free_msd_ballistic(2.0, kT, 2 * m) == Approx(0.5 * free_msd_ballistic(2.0, kT, m)).epsilon(1e-15));
  CHECK_THROWS(free_msd_ballistic(-1.0, kT, m));
  CHECK_THROWS(free_msd_ballistic(1.0, kT, 0.0));
}

TEST_CASE("theory: free MSD Monte Carlo of velocity redraws", "[theory][brownian]") {
  // 200000 free particles, velocity components N(0, kT/m) redrawn every dt, origin at a redraw.
  // Compare the sample MSD at t = 2.37 dt with the closed form; tolerance 5 standard errors.
  std::mt19937_64 rng(20240611);
  std::normal_distribution<double> nd(0.0, std::sqrt(kT / m));
  const double t = 2.37 * dt;
  const int P = 200000;
  double s1 = 0, s2 = 0;
  for (int p = 0; p < P; ++p) {
    std::array<double, 3> x{0, 0, 0};
    double time = 0.0;
    while (time < t) {
      const double len = std::min(dt, t - time);
      for (auto& c : x) c += nd(rng) * len;
      time += dt;
    }
    const double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    s1 += r2;
    s2 += r2 * r2;
  }
  const double mean = s1 / P, se = std::sqrt((s2 / P - mean * mean) / P);
  const double exact = free_msd_from_redraw(t, kT, m, dt);
  INFO("MC " << mean << " +- " << se << " exact " << exact);
  CHECK(std::abs(mean - exact) < 5 * se);
  // F_s of the Gaussian displacement: exp(-k^2 MSD/6)
  CHECK(free_self_intermediate_scattering(3.0, 0.0) == 1.0);
  CHECK(free_self_intermediate_scattering(3.5, exact) == Approx(std::exp(-3.5 * 3.5 * exact / 6)).epsilon(1e-15));
}

TEST_CASE("theory: free rotor factors", "[theory][brownian][rotation]") {
  const double I = 0.37;  // moment of inertia, arbitrary units
  for (int l : {1, 2}) CHECK(free_rotor_factor(l, 0.0, kT, I) == 1.0);
  // plateaus: x = kT s^2/I = 1e4, exponentials underflow far below rounding
  const double slong = std::sqrt(1e4 * I / kT);
  CHECK(free_rotor_factor(1, slong, kT, I) == Approx(1.0 / 3.0).epsilon(1e-15));
  CHECK(free_rotor_factor(2, slong, kT, I) == Approx(1.0 / 5.0).epsilon(1e-15));
  CHECK(newtonian_rotor_orientational_correlation(2, slong, kT, I) == Approx(0.2).epsilon(1e-15));
  // short-interval series (derived by hand): f_1 = 1 - x + 5x^2/12, f_2 = 1 - 3x + 17x^2/4 (+O(x^3));
  // at x = 1e-4 the O(x^3) remainder is < 1e-11.
  const double x = 1e-4, s = std::sqrt(x * I / kT);
  CHECK(free_rotor_factor(1, s, kT, I) == Approx(1 - x + 5 * x * x / 12).epsilon(1e-11));
  CHECK(free_rotor_factor(2, s, kT, I) == Approx(1 - 3 * x + 17 * x * x / 4).epsilon(1e-11));
  CHECK_THROWS(free_rotor_factor(3, s, kT, I));
}

TEST_CASE("theory: free rotor Monte Carlo and Brownian rotor product", "[theory][brownian][rotation]") {
  // Rotate a body-fixed unit vector by Maxwellian angular velocities (std N(0, kT/I) per component)
  // through three consecutive intervals dt_r, dt_r, s (origin at a redraw, t = 2 dt_r + s) and average
  // P_l(u0.u). Expected f_l(dt_r)^2 f_l(s). 400000 samples, tolerance 5 standard errors.
  const double I = 0.37, dtr = 0.6, s = 0.35;  // x_r = kT dt_r^2/I ~ 1.65: far from the diffusive limit
  std::mt19937_64 rng(777);
  std::normal_distribution<double> nd(0.0, std::sqrt(kT / I));
  const int P = 400000;
  double a1 = 0, a1s = 0, a2 = 0, a2s = 0;
  for (int p = 0; p < P; ++p) {
    std::array<double, 3> u0{0, 0, 1};
    auto u = u0;
    for (double len : {dtr, dtr, s}) {
      std::array<double, 3> w{nd(rng), nd(rng), nd(rng)};
      const double wn = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
      const std::array<double, 3> e{w[0] / wn, w[1] / wn, w[2] / wn};
      const double th = wn * len, c = std::cos(th), sn = std::sin(th);
      const double ed = e[0] * u[0] + e[1] * u[1] + e[2] * u[2];
      const std::array<double, 3> ex{e[1] * u[2] - e[2] * u[1], e[2] * u[0] - e[0] * u[2], e[0] * u[1] - e[1] * u[0]};
      for (int i = 0; i < 3; ++i) u[i] = u[i] * c + ex[i] * sn + e[i] * ed * (1 - c);  // Rodrigues
    }
    const double ct = u[2];
    const double p1 = ct, p2 = 0.5 * (3 * ct * ct - 1);
    a1 += p1;
    a1s += p1 * p1;
    a2 += p2;
    a2s += p2 * p2;
  }
  const double m1 = a1 / P, m2 = a2 / P;
  const double se1 = std::sqrt((a1s / P - m1 * m1) / P), se2 = std::sqrt((a2s / P - m2 * m2) / P);
  const double t = 2 * dtr + s;
  const double e1 = brownian_rotor_orientational_correlation(1, t, kT, I, dtr);
  const double e2 = brownian_rotor_orientational_correlation(2, t, kT, I, dtr);
  CHECK(e1 == Approx(std::pow(free_rotor_factor(1, dtr, kT, I), 2) * free_rotor_factor(1, s, kT, I)).epsilon(1e-14));
  INFO("P1 MC " << m1 << " +- " << se1 << " exact " << e1 << "; P2 MC " << m2 << " +- " << se2 << " exact " << e2);
  CHECK(std::abs(m1 - e1) < 5 * se1);
  CHECK(std::abs(m2 - e2) < 5 * se2);
}

TEST_CASE("theory: Brownian rotor long-time rate", "[theory][brownian][rotation]") {
  const double I = 0.37;
  for (double xr : {1e-2, 5e-3}) {
    const double dtr = std::sqrt(xr * I / kT);
    const double Dr = edbd_rotational_diffusion(kT, I, dtr);
    CHECK(Dr == Approx(kT * dtr / (2 * I)).epsilon(1e-15));
    for (int l : {1, 2}) {
      const double exact = brownian_rotor_exact_rate(l, kT, I, dtr);
      const double approx = brownian_rotor_long_time_rate(l, kT, I, dtr);
      // -ln f_l(dt_r)/dt_r = l(l+1) D_r (1 + x_r/12 + O(x_r^2)): relative remainder bounded by x_r^2
      // here, and the 1/12 correction itself (x_r/12 ~ 8e-4) is resolved.
      INFO("l " << l << " x_r " << xr);
      CHECK(std::abs(exact / approx - 1) < xr * xr);
      CHECK(std::abs(exact / (l * (l + 1) * Dr) - 1) > 0.5 * xr / 12);
      // the product formula decays at exactly this rate over whole intervals
      const double t = 37 * dtr;
      CHECK(std::log(brownian_rotor_orientational_correlation(l, t, kT, I, dtr)) == Approx(-exact * t).epsilon(1e-12));
    }
  }
}

TEST_CASE("theory: time scales and equipartition", "[theory][brownian]") {
  // physics.md s4: the thesis's standard system (a = 1, m = 1, kT = 1, I = 0.4, dt_t = 0.01,
  // dt_r = 0.003) has tau_t = a^2/D_t = 200 and tau_r = 1/D_r = 266.67, tau_t/tau_r = 3/4.
  const double d_t = edbd_translational_diffusion(1.0, 1.0, 0.01);
  const double d_r = edbd_rotational_diffusion(1.0, 0.4, 0.003);
  CHECK(translational_time_scale(1.0, d_t) == Approx(200.0).epsilon(1e-14));
  CHECK(rotational_time_scale(d_r) == Approx(800.0 / 3.0).epsilon(1e-14));
  CHECK(translational_time_scale(1.0, d_t) / rotational_time_scale(d_r) == Approx(0.75).epsilon(1e-14));
  // Non-unit parameters: tau_t = 2 m a^2/(kT dt).
  CHECK(translational_time_scale(0.7, edbd_translational_diffusion(kT, m, dt)) ==
        Approx(2.0 * m * 0.49 / (kT * dt)).epsilon(1e-14));
  CHECK_THROWS(translational_time_scale(0.0, 1.0));
  CHECK_THROWS(rotational_time_scale(0.0));
  CHECK(equipartition_energy(kT) == 1.5 * kT);  // physics.md s6: 3 kT/2
}
