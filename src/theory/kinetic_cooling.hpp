#pragma once
// Homogeneous cooling of a Newtonian gas of identical rough hard spheres under ANY collision rule of
// core/collision_rules.hpp, in the molecular-chaos approximation (Maxwellian, uncorrelated
// velocities and spins at the temperatures T_tr = m<v^2>/3 and T_rot = I<w^2>/3) with the Enskog
// collision rate (physics.md s7). The closed-form ODE of theory/homogeneous_cooling.hpp covers only
// the constant-beta rule (mu = infinity); this is its generalisation by Monte Carlo of the rule.
//
// Method.
//   1. Per collision of a pair (n = z from j to i), the relative velocity g = v_i - v_j has the
//      collision-weighted density ~ Theta(-n.g)|n.g| N(0, 2 T_tr/m)^3. It is sampled exactly:
//        g_n = -sqrt(2 T_tr/m) sqrt(-2 ln U)  (Rayleigh),  g_x, g_y = sqrt(2 T_tr/m) z,
//      and the spins w_i, w_j have components sqrt(T_rot/I) z (z standard normals, U uniform in
//      (0, 1), all from the project's Philox stream, core/random.hpp). The pair is put at contact
//      with v_i = g/2, v_j = -g/2 (the energy changes do not depend on the centre-of-mass velocity),
//      the real rule is applied (collision_impulse + apply_impulse) and the exact changes of the
//      pair's translational and rotational kinetic energy are recorded, each as
//      (m/2) sum (v' - v).(v' + v) (no cancellation of large squares).
//   2. Every rule of physics.md s3 is homogeneous of degree one in the velocities (the impulse
//      scales with them; angles and Coulomb ratios do not change), so the per-collision means are
//        <dE_tr>_c = (T_tr + T_rot) h_tr(x),   <dE_rot>_c = (T_tr + T_rot) h_rot(x),
//      x = T_rot/(T_tr + T_rot) in [0, 1]. (This parametrisation covers every ratio T_rot/T_tr in
//      [0, infinity]; for rules linear in the contact velocity, e.g. constant beta, h is linear in
//      x, so linear interpolation in x is exact up to the Monte Carlo noise.) h_tr, h_rot are
//      tabulated on a uniform grid of x with the SAME samples (common random numbers: the table is a
//      smooth function of x, and its error is nearly one common offset).
//   3. Per particle, with N w/2 collisions per unit time and E = (3/2) T per particle:
//        dT_tr/dt = (w/3) <dE_tr>_c,   dT_rot/dt = (w/3) <dE_rot>_c,
//      w = 4 n sigma^2 g(sigma+) sqrt(pi T_tr/m) (Enskog), integrated by RK4
//      (theory::integrate_two_temperatures) with steps of at most 1/(steps_per_collision * w).
// Limits: molecular chaos ignores velocity correlations, non-Gaussian tails and clustering of real
// cooling gases (see theory/homogeneous_cooling.hpp); a rule with memory (the TC model, tc_time > 0)
// is not homogeneous and is not represented (the caller uses the rule without it).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/collision_rules.hpp"
#include "theory/homogeneous_cooling.hpp"

namespace edbd::theory {

// Identical spheres: mass m, radius a (sigma = 2a), moment of inertia I (not the factor k).
struct SphereSpecies {
  double mass = 1.0, radius = 1.0, inertia = 0.4;
};

// Standard variates of collision-weighted samples, drawn once and reused for every temperature
// (common random numbers): per sample sqrt(-2 ln U) and 8 standard normals (g_x, g_y, w_i, w_j).
struct CollisionSamples {
  std::vector<double> rayleigh;
  std::vector<std::array<double, 8>> normals;
  std::size_t size() const { return rayleigh.size(); }
};

// `count` samples from the Philox stream (seed, RandomPurpose::analysis, substream 0).
CollisionSamples draw_collision_samples(std::size_t count, std::uint64_t seed);

// Collision-weighted means of the pair's energy changes and their standard errors (plain sample
// means: the samples follow the collision-weighted distribution exactly).
struct CollisionAverages {
  double dE_tr = 0.0, dE_tr_se = 0.0, dE_rot = 0.0, dE_rot_se = 0.0;
};

// The averages at (T_tr, T_rot), both >= 0. Throws std::invalid_argument for bad species or
// temperatures, or for a rule that fails edbd::validate(rule, pair).
CollisionAverages collision_averages(const CollisionRule& rule, const SphereSpecies& species, double T_tr,
                                     double T_rot, const CollisionSamples& samples);

// h_tr(x), h_rot(x) on x_k = k/(points - 1), k = 0 .. points - 1, from collision_averages at
// T_tr = (1 - x) T_ref, T_rot = x T_ref (divided by T_ref), with their standard errors.
struct CollisionTable {
  std::vector<double> x, h_tr, h_tr_se, h_rot, h_rot_se;
  // Linear interpolation {h_tr(x), h_rot(x)}, x clamped to [0, 1].
  std::array<double, 2> operator()(double x) const;
};

CollisionTable tabulate_collision_averages(const CollisionRule& rule, const SphereSpecies& species, double T_ref,
                                           std::size_t points, const CollisionSamples& samples);

// The gas: species, number density n, contact value g(sigma+).
struct CoolingGas {
  SphereSpecies species;
  double number_density = 0.0, contact_value = 1.0;
};

// RK4 of step 3 from (T_tr0, T_rot0) at t = 0; the state at each requested time (non-decreasing,
// >= 0). Steps are at most 1/(steps_per_collision w(T_tr)), w evaluated at the start of each gap
// between requested times.
std::vector<theory::CoolingState> integrate_kinetic_cooling(const CollisionTable& table, const CoolingGas& gas,
                                                            double T_tr0, double T_rot0,
                                                            const std::vector<double>& times,
                                                            double steps_per_collision = 20.0);

}  // namespace edbd::theory
