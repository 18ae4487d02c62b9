// Free rotation of spheres in the engine (docs/physics.md sections 1 and 7):
//  - the free Newtonian sphere (Maxwell spins, no redraws): <P_l(u(0).u(t))> = f_l(t), with
//    plateaus 1/3 (l = 1) and 1/5 (l = 2) -- not the linear-rotor erfi law of the thesis;
//  - orientation(i) equals the closed-form free rotation q(t) = exp(w t/2) (x) q(0) per particle,
//    both where the engine keeps one reference rotation (smooth rule) and where it composes the
//    rotation lazily in many steps (a rough rule, orientations advanced at every event; here the
//    events are translational redraws, which bring every particle to the redraw time).
//
// The gas is so dilute that the expected number of collisions is << 1 (estimated below); the
// tests assert that none happened, so the oracle is exact. Statistics: SE = sd/sqrt(N) from the
// particle-to-particle spread (particles are independent), 3 SE tolerance, fixed seeds.
//
// Units are deliberately not 1: kT = 0.65; two species alternating by index,
// (a, m, k) = (8e-4, 1.7, 0.3) and (5e-4, 0.9, 0.5), I = k m a^2.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/collision_rules.hpp"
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

// Closed-form free rotation, written independently of the engine (Eigen's angle-axis):
// rotation by |w| t about w/|w| (space frame), applied on the left of q0.
Quat free_rotation(const Quat& q0, const Vec3& w, double t) {
  const double angle = w.norm() * t;
  if (angle == 0.0) return q0;
  return Quat(Eigen::AngleAxisd(angle, w.normalized())) * q0;
}

// <P_1>, <P_2> of u = q e_z at the given times (units of tau_0 = sqrt(I_0/kT)) vs f_l(t), and
// each particle's orientation vs the closed-form rotation of its initial spin.
void check_newtonian_rotor(const SimulationOptions& options, uint64_t seed, const char* label) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = 8000;
  Simulation sim = free_gas(n, kT, seed, options);
  const double tau0 = std::sqrt(free_gas_species[0].inertia() / kT);
  const std::vector<double> times = {0.5, 1.0, 2.0, 3.0, 60.0};
  REQUIRE(expected_free_collisions(n, kT, times.back() * tau0) < 0.05);
  std::vector<Quat> q0(n);
  std::vector<Vec3> w0(n), u0(n);
  for (uint32_t i = 0; i < n; ++i) {
    q0[i] = sim.orientation(i);
    w0[i] = sim.spin(i);
    u0[i] = q0[i] * Vec3::UnitZ();
  }
  double worst_q = 0.0, worst_w = 0.0;
  for (double c : times) {
    const double t = c * tau0;
    sim.run_until(t);
    std::vector<double> c1[2], c2[2];
    for (uint32_t i = 0; i < n; ++i) {
      const Quat q = sim.orientation(i);
      const double x = u0[i].dot(q * Vec3::UnitZ());
      c1[i % 2].push_back(x);
      c2[i % 2].push_back(p2(x));
      // q and -q are the same rotation.
      const Quat ref = free_rotation(q0[i], w0[i], t);
      worst_q = std::max(worst_q, std::min((q.coeffs() - ref.coeffs()).norm(), (q.coeffs() + ref.coeffs()).norm()));
      worst_w = std::max(worst_w, (sim.spin(i) - w0[i]).norm() / w0[i].norm());
    }
    for (int s = 0; s < 2; ++s) {
      const double inertia = free_gas_species[s].inertia();
      const double th1 = theory::newtonian_rotor_orientational_correlation(1, t, kT, inertia);
      const double th2 = theory::newtonian_rotor_orientational_correlation(2, t, kT, inertia);
      const MeanSe m1 = mean_se(c1[s]);
      const MeanSe m2 = mean_se(c2[s]);
      WARN(label << ", species " << s << ", t = " << t / std::sqrt(inertia / kT)
                 << " sqrt(I/kT): <P1> = " << m1.mean << " +- " << m1.se << " (f_1 = " << th1
                 << "), <P2> = " << m2.mean << " +- " << m2.se << " (f_2 = " << th2 << ")");
      // SE ~ sd(P_l)/sqrt(4000) < 0.01.
      CHECK(m1.se < 0.01);
      CHECK(std::abs(m1.mean - th1) < 3.0 * m1.se);
      CHECK(std::abs(m2.mean - th2) < 3.0 * m2.se);
      if (c == times.back()) {
        // Plateaus (f_l at x = kT t^2/I >= 3600 equals 1/3, 1/5 to 1e-300).
        CHECK(th1 == Approx(1.0 / 3.0).margin(1e-12));
        CHECK(th2 == Approx(0.2).margin(1e-12));
        // Resolution: rotational diffusion (or any decay to zero) is excluded by > 10 SE.
        CHECK(m1.mean > 10.0 * m1.se);
        CHECK(m2.mean > 10.0 * m2.se);
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WARN(label << ": max |q - q_exact| = " << worst_q << ", max |w - w0|/|w0| = " << worst_w << ", "
             << sim.counters().collisions << " collisions, " << sim.counters().translational_redraws
             << " translational redraws, " << seconds << " s");
  REQUIRE(sim.counters().collisions == 0);
  CHECK(worst_w == 0.0);  // nothing acts on a free spin
  // Rotation angles up to |w| t ~ 60 sqrt(3) * 1.7 rad ~ 200 rad: the quaternion's rounding
  // error grows ~ eps per step and eps * angle from the angle itself; 1e-11 leaves ample margin
  // and is still ~1e10 times below a wrong axis or angle.
  CHECK(worst_q < 1e-11);
}

}  // namespace

TEST_CASE("rotation: free Newtonian sphere follows f_l(t) with plateaus 1/3 and 1/5 (smooth rule)",
          "[rotation]") {
  SimulationOptions options;
  options.kT = kT;
  options.rule = SmoothRule{};  // spins never change: one reference rotation per particle
  check_newtonian_rotor(options, 31, "Newtonian rotor, smooth rule");
}

TEST_CASE("rotation: lazily composed free rotation matches f_l(t) and the closed form (rough rule)",
          "[rotation]") {
  SimulationOptions options;
  options.kT = kT;
  options.rule = WaltonRule{1.0, infinity, 1.0};  // rough: orientations are advanced per event
  // Translational redraws (spins untouched: no rotational bath) bring every particle to each
  // redraw time, so each orientation is composed of ~200 free-rotation steps.
  options.translational_redraw_interval = 0.3 * std::sqrt(free_gas_species[0].inertia() / kT);
  options.seed = 42;
  check_newtonian_rotor(options, 41, "Newtonian rotor, rough rule + translational redraws");
}
