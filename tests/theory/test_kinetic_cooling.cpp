// Tests of src/theory/kinetic_cooling.hpp: the Monte Carlo of the collision rule in the
// molecular-chaos approximation and the cooling ODE built on it. Non-unit mass, radius, inertia and
// temperature on purpose; fixed seeds; tolerances from the Monte Carlo standard errors (SE).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "theory/hard_sphere_theory.hpp"
#include "theory/homogeneous_cooling.hpp"
#include "theory/kinetic_cooling.hpp"

using namespace edbd;
using namespace edbd::theory;

namespace {

constexpr double kMass = 1.7, kRadius = 0.65, kFactor = 0.4, kT0 = 1.3, kPhi = 0.2;
constexpr std::size_t kPoints = 81, kSamples = 200000;

SphereSpecies species() { return {kMass, kRadius, kFactor * kMass * kRadius * kRadius}; }

CoolingGas gas() {
  CoolingGas g;
  g.species = species();
  g.number_density = theory::number_density(kPhi, kRadius);
  g.contact_value = theory::cs_contact_value(kPhi);
  return g;
}

const CollisionSamples& samples() {
  static const CollisionSamples s = draw_collision_samples(kSamples, 20240611);
  return s;
}

// Enskog collision frequency at T.
double rate(double T) {
  const CoolingGas g = gas();
  return theory::enskog_collision_frequency(g.number_density, 2 * kRadius, g.contact_value, T, kMass);
}

// 0, then 60 log-spaced times from 0.01 to 200 collision times (at kT0).
std::vector<double> times() {
  const double tc = 1.0 / rate(kT0);
  std::vector<double> t{0.0};
  for (int j = 0; j <= 60; ++j) t.push_back(0.01 * tc * std::pow(2e4, j / 60.0));
  return t;
}

CollisionTable shifted(CollisionTable t, double tr_shift, double rot_shift) {
  for (std::size_t k = 0; k < t.x.size(); ++k) {
    t.h_tr[k] += tr_shift * t.h_tr_se[k];
    t.h_rot[k] += rot_shift * t.h_rot_se[k];
  }
  return t;
}

}  // namespace

TEST_CASE("kinetic cooling: collision-weighted samples", "[theory][cooling]") {
  const CollisionSamples& s = samples();
  REQUIRE(s.size() == kSamples);
  // Rayleigh(1): mean sqrt(pi/2), mean square 2; standard normals: mean 0, variance 1.
  double r1 = 0, r2 = 0, z1 = 0, z2 = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    r1 += s.rayleigh[k];
    r2 += s.rayleigh[k] * s.rayleigh[k];
    for (double z : s.normals[k]) z1 += z, z2 += z * z;
  }
  const double n = static_cast<double>(s.size());
  CHECK(std::abs(r1 / n - std::sqrt(theory::kPi / 2)) < 5 * std::sqrt((2 - theory::kPi / 2) / n));
  CHECK(std::abs(r2 / n - 2.0) < 5 * std::sqrt(4.0 / n));  // var(R^2) = 4
  CHECK(std::abs(z1 / (8 * n)) < 5 / std::sqrt(8 * n));
  CHECK(std::abs(z2 / (8 * n) - 1.0) < 5 * std::sqrt(2 / (8 * n)));
  // deterministic for a seed
  const CollisionSamples again = draw_collision_samples(100, 20240611);
  for (std::size_t k = 0; k < 100; ++k) {
    CHECK(again.rayleigh[k] == s.rayleigh[k]);
    CHECK(again.normals[k] == s.normals[k]);
  }
}

TEST_CASE("kinetic cooling: constant beta agrees with the closed-form ODE", "[theory][cooling]") {
  for (double beta : {0.5, -0.5}) {
    INFO("beta = " << beta);
    const double e_n = 0.9;
    const CollisionRule rule = WaltonRule{e_n, infinity, beta};
    const CollisionTable table = tabulate_collision_averages(rule, species(), kT0, kPoints, samples());
    const auto c = theory::cooling_coefficients_cs(kPhi, 2 * kRadius, kMass, kFactor, e_n, beta);
    // (1) the table against <dE_tr>_c/(T_tr + T_rot) = -4 (A (1-x) - B x), <dE_rot>_c/(...) = 4 (B (1-x) - C x).
    double max_z = 0.0;
    for (std::size_t k = 0; k < table.x.size(); ++k) {
      const double x = table.x[k];
      const double tr = -4 * (c.A * (1 - x) - c.B * x), rot = 4 * (c.B * (1 - x) - c.C * x);
      max_z = std::max({max_z, std::abs(table.h_tr[k] - tr) / table.h_tr_se[k],
                        std::abs(table.h_rot[k] - rot) / table.h_rot_se[k]});
    }
    // (2) the trajectories. sigma_T(t): the response of the MC ODE to shifting the h_tr table by its
    // SE plus the response to shifting h_rot by its SE (added in magnitude: the table errors are
    // nearly common offsets under common random numbers, correlation of the two unknown).
    // The RK4 error of the MC ODE (20 steps per collision time) is measured against 160 steps.
    const auto t = times();
    const auto mc = integrate_kinetic_cooling(table, gas(), kT0, kT0, t);
    const auto fine = integrate_kinetic_cooling(table, gas(), kT0, kT0, t, 160.0);
    const auto up_tr = integrate_kinetic_cooling(shifted(table, 1, 0), gas(), kT0, kT0, t);
    const auto up_rot = integrate_kinetic_cooling(shifted(table, 0, 1), gas(), kT0, kT0, t);
    const auto cf = theory::integrate_cooling(c, kT0, kT0, t, 1e-3 / rate(kT0));
    double max_dev = 0.0, max_rk4 = 0.0;
    for (std::size_t i = 1; i < t.size(); ++i) {
      const double s_tr = std::abs(up_tr[i].T_tr - mc[i].T_tr) + std::abs(up_rot[i].T_tr - mc[i].T_tr);
      const double s_rot = std::abs(up_tr[i].T_rot - mc[i].T_rot) + std::abs(up_rot[i].T_rot - mc[i].T_rot);
      const double rk_tr = std::abs(fine[i].T_tr - mc[i].T_tr), rk_rot = std::abs(fine[i].T_rot - mc[i].T_rot);
      max_rk4 = std::max({max_rk4, rk_tr / cf[i].T_tr, rk_rot / cf[i].T_rot});
      max_dev = std::max({max_dev, (std::abs(mc[i].T_tr - cf[i].T_tr) - rk_tr) / s_tr,
                          (std::abs(mc[i].T_rot - cf[i].T_rot) - rk_rot) / s_rot});
    }
    std::printf("[kinetic cooling] beta=%+.1f e_n=%.1f: table max |MC - closed form| = %.2f SE; "
                "trajectory max deviation %.2f sigma_T; T(end)/T0 MC %.6f %.6f closed %.6f %.6f; "
                "RK4 rel. error %.1e\n",
                beta, e_n, max_z, max_dev, mc.back().T_tr / kT0, mc.back().T_rot / kT0, cf.back().T_tr / kT0,
                cf.back().T_rot / kT0, max_rk4);
    CHECK(max_z < 5.0);
    CHECK(max_dev < 5.0);
    CHECK(max_rk4 < 1e-6);
    CHECK(cf.back().T_tr < 0.1 * kT0);  // it really cooled (Haff's law) over the compared range
  }
}

TEST_CASE("kinetic cooling: smooth elastic spheres change no energy", "[theory][cooling]") {
  // The impulse is along n = z exactly, so spins are untouched (dE_rot = 0 exactly) and only v_z
  // flips. For the translational part every sample is exactly 0 where m_ij = m/2 and dp/m are exact
  // (m a power of two); otherwise it is rounding of the reduced mass (|h_tr| ~ 1e-16).
  for (double mass : {2.0, kMass}) {
    const SphereSpecies s{mass, kRadius, kFactor * mass * kRadius * kRadius};
    const CollisionTable table = tabulate_collision_averages(SmoothRule{1.0}, s, kT0, kPoints, samples());
    for (std::size_t k = 0; k < table.x.size(); ++k) {
      CHECK(table.h_rot[k] == 0.0);
      CHECK(table.h_rot_se[k] == 0.0);
      if (mass == 2.0) {
        CHECK(table.h_tr[k] == 0.0);
        CHECK(table.h_tr_se[k] == 0.0);
      } else {
        CHECK(std::abs(table.h_tr[k]) < 1e-14);
      }
    }
    if (mass == 2.0) {
      CoolingGas g = gas();
      g.species = s;
      const auto traj = integrate_kinetic_cooling(table, g, kT0, 0.3 * kT0, times());
      for (const auto& st : traj) {
        CHECK(st.T_tr == kT0);
        CHECK(st.T_rot == 0.3 * kT0);
      }
    }
  }
}

TEST_CASE("kinetic cooling: perfectly rough elastic spheres conserve energy and equipartition", "[theory][cooling]") {
  const CollisionRule rule = WaltonRule{1.0, infinity, 1.0};
  const CollisionTable table = tabulate_collision_averages(rule, species(), kT0, kPoints, samples());
  // every collision conserves the pair's energy: h_tr + h_rot is rounding
  double max_sum = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < table.x.size(); ++k) {
    max_sum = std::max(max_sum, std::abs(table.h_tr[k] + table.h_rot[k]));
    scale = std::max(scale, std::abs(table.h_tr[k]));
  }
  CHECK(max_sum < 1e-13 * scale);
  // from T_rot = 0.1 T_tr: T_tr + T_rot stays, the ratio relaxes to the root x* of h_rot (closed form
  // 1/2, equipartition); MC error of x*: SE(h_rot)/|dh_rot/dx| at x = 1/2.
  const auto traj = integrate_kinetic_cooling(table, gas(), kT0, 0.1 * kT0, times());
  double max_drift = 0.0;
  for (const auto& st : traj) max_drift = std::max(max_drift, std::abs((st.T_tr + st.T_rot) / (1.1 * kT0) - 1.0));
  const std::size_t mid = kPoints / 2;
  REQUIRE(table.x[mid] == 0.5);
  const double slope = (table.h_rot[mid + 1] - table.h_rot[mid - 1]) / (table.x[mid + 1] - table.x[mid - 1]);
  const double x_se = table.h_rot_se[mid] / std::abs(slope);
  const double x_end = traj.back().T_rot / (traj.back().T_tr + traj.back().T_rot);
  std::printf("[kinetic cooling] perfectly rough: energy drift %.1e, final x = %.6f (1/2 +- %.6f SE), "
              "|x - 1/2| = %.2f SE\n",
              max_drift, x_end, x_se, std::abs(x_end - 0.5) / x_se);
  CHECK(max_drift < 1e-12);
  CHECK(std::abs(x_end - 0.5) < 5 * x_se);
  // the relaxation is over: the last two states agree
  CHECK(traj.back().T_rot == Approx(traj[traj.size() - 2].T_rot).epsilon(1e-9));
}

TEST_CASE("kinetic cooling: per-collision averages are homogeneous of degree two in the velocities", "[theory][cooling]") {
  const std::vector<CollisionRule> rules{WaltonRule{0.8, 0.5, 1.0}, WaltonRule{0.9, infinity, -0.3},
                                         ThesisCoulombRule{0.3, 0.8 * pi}, EnergyConservingRule{0.3},
                                         SmoothRule{0.7}};
  CollisionSamples few = samples();
  few.rayleigh.resize(20000);
  few.normals.resize(20000);
  for (const CollisionRule& rule : rules) {
    INFO(rule_name(rule));
    for (double T_rot : {0.0, 0.4, 2.5}) {
      const CollisionAverages a = collision_averages(rule, species(), kT0, T_rot, few);
      // lambda = 2: every velocity is scaled by an exact power of two, so the result is exactly 4 times
      const CollisionAverages b = collision_averages(rule, species(), 4 * kT0, 4 * T_rot, few);
      CHECK(b.dE_tr == 4 * a.dE_tr);
      CHECK(b.dE_rot == 4 * a.dE_rot);
      CHECK(b.dE_tr_se == 4 * a.dE_tr_se);
      CHECK(b.dE_rot_se == 4 * a.dE_rot_se);
      // lambda^2 = 1.69: rounding only
      const CollisionAverages c = collision_averages(rule, species(), 1.69 * kT0, 1.69 * T_rot, few);
      const double e = std::abs(a.dE_tr) + std::abs(a.dE_rot);
      CHECK(std::abs(c.dE_tr - 1.69 * a.dE_tr) <= 1e-13 * e);
      CHECK(std::abs(c.dE_rot - 1.69 * a.dE_rot) <= 1e-13 * e);
    }
  }
}

TEST_CASE("kinetic cooling: Coulomb friction mu = 0 is the smooth rule", "[theory][cooling]") {
  for (double e_n : {0.8, 1.0}) {
    const CollisionTable smooth = tabulate_collision_averages(SmoothRule{e_n}, species(), kT0, 21, samples());
    const CollisionTable coulomb = tabulate_collision_averages(coulomb_rule(0.0, e_n), species(), kT0, 21, samples());
    CHECK(coulomb.h_tr == smooth.h_tr);
    CHECK(coulomb.h_rot == smooth.h_rot);
    CHECK(coulomb.h_tr_se == smooth.h_tr_se);
    for (double h : smooth.h_rot) CHECK(h == 0.0);
  }
  // smooth inelastic: <dE_tr>_c = -4 A T_tr with A = (1 - e_n^2)/4 (closed form, beta = -1), T_rot inert
  const CollisionTable t = tabulate_collision_averages(SmoothRule{0.8}, species(), kT0, 21, samples());
  for (std::size_t k = 0; k < t.x.size(); ++k)
    CHECK(std::abs(t.h_tr[k] + (1 - 0.64) * (1 - t.x[k])) < 5 * t.h_tr_se[k] + 1e-15);
}

TEST_CASE("kinetic cooling: bad arguments", "[theory][cooling]") {
  CHECK_THROWS_AS(collision_averages(SmoothRule{1.0}, species(), -1.0, 0.0, samples()), std::invalid_argument);
  CHECK_THROWS_AS(collision_averages(SmoothRule{1.5}, species(), 1.0, 0.0, samples()), std::invalid_argument);
  CHECK_THROWS_AS(collision_averages(SmoothRule{1.0}, SphereSpecies{0.0, 1.0, 1.0}, 1.0, 0.0, samples()),
                  std::invalid_argument);
  CHECK_THROWS_AS(tabulate_collision_averages(SmoothRule{1.0}, species(), 1.0, 1, samples()), std::invalid_argument);
  const CollisionTable t = tabulate_collision_averages(SmoothRule{0.9}, species(), kT0, 5, samples());
  CHECK_THROWS_AS(integrate_kinetic_cooling(t, gas(), kT0, kT0, {1.0, 0.5}), std::invalid_argument);
  CoolingGas g = gas();
  g.number_density = 0.0;
  CHECK_THROWS_AS(integrate_kinetic_cooling(t, g, kT0, kT0, {1.0}), std::invalid_argument);
}
