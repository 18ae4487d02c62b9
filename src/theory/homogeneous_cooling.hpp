#pragma once
// Homogeneous cooling of a Newtonian gas of identical rough hard spheres with constant tangential
// restitution beta (mu = infinity) and normal restitution e_n, physics.md section 7:
//   dT_tr/dt  = -G (A T_tr^{3/2} - B T_tr^{1/2} T_rot),
//   dT_rot/dt =  G (B T_tr^{3/2} - C T_tr^{1/2} T_rot),
//   G = 32 phi g(sigma+)/(sqrt(pi) sigma sqrt(m)),  eta_0 = k (1 + beta)/(2 (1 + k)),  k = I/(m a^2),
//   A = (1 - e_n^2)/4 + eta_0 (1 - eta_0),  B = eta_0^2/k,  C = (eta_0/k)(1 - eta_0/k),
// with T_tr = m<v^2>/3, T_rot = I<w^2>/3 (energy units, "kT").
//
// Check of these equations (done for this header; physics.md marks them "not yet checked against a
// simulation"). Independent derivation, assuming molecular chaos, Maxwellian velocities at T_tr and
// spins at T_rot, and the Enskog collision rate:
//   * rule dp = -(m/2)(1 + e_n) v_cn - m eta_0 v_ct (identical spheres: m_ij = m/2, m_t = m k/(2(1+k)),
//     m_t (1 + beta) = m eta_0).
//   * per collision dE_tr = dp.g + |dp|^2/m, dE_rot = -a (w_i + w_j).(n x dp) + (a^2/I)|n x dp|^2.
//     Averaging over spins (W = a(w_i + w_j), <|W_t|^2> = 4 T_rot/(k m)) and over the collision-weighted
//     relative velocity (kernel Theta(-n.g)|n.g|: <g_n^2>_c = <|g_t|^2>_c = 4 T_tr/m) gives
//       <dE_tr>_c = -4 (A T_tr - B T_rot),   <dE_rot>_c = 4 (B T_tr - C T_rot).
//   * N w_E/2 collisions per unit time, E_tr = (3/2) N T_tr: dT_tr/dt = (w_E/3) <dE_tr>_c, and
//     (4/3) w_E = G sqrt(T_tr) with w_E = 4 n sigma^2 g sqrt(pi T_tr/m), n = 6 phi/(pi sigma^3).
//   This reproduces physics.md's equations exactly (no factor-2 in the rotational equation: that
//   factor in Luding et al. 1998 belongs to the 2D version with one rotational degree of freedom).
//   For e_n = 1, beta = +1: A = B = C = k/(1+k)^2, so d(T_tr + T_rot)/dt = 0 identically.
//   tests/theory/test_homogeneous_cooling.cpp verifies <dE_tr>_c, <dE_rot>_c and w_E by a Monte Carlo of
//   the vector collision rule (3e6 collision-weighted samples per case, three cases incl. unequal T_tr,
//   T_rot, k = 0.25, beta < 0): all agree within 1.8 standard errors (SE ~ 0.1 %). Caveat: the ODE (and
//   the MC) assume Maxwellian, uncorrelated v and w; real cooling gases develop non-Gaussian tails and
//   v-w correlations, so a simulation may deviate at the per-cent level for strong dissipation.
//   Long-time ratio: r = T_rot/T_tr obeys dr/dt ∝ B - (C - A) r - B r^2, so r -> h + sqrt(1 + h^2),
//   h = (A - C)/(2B).
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace edbd::theory {

struct CoolingCoefficients {
  double G;  // units 1/(length sqrt(mass)); multiplies T^{3/2} (energy^{3/2}) to give energy/time
  double A, B, C;
  double eta0;
};

// Coefficients from phi, diameter sigma, mass m, inertia factor k = I/(m a^2) (a = sigma/2), normal
// restitution e_n, constant tangential restitution beta and contact value g(sigma+) (physics.md s7).
inline CoolingCoefficients cooling_coefficients(double phi, double sigma, double mass, double inertia_factor,
                                                double e_n, double beta, double g_contact) {
  if (!(phi > 0.0 && phi < 1.0)) throw std::invalid_argument("theory: phi must be in (0, 1)");
  if (!(sigma > 0.0) || !(mass > 0.0) || !(inertia_factor > 0.0) || !(g_contact > 0.0))
    throw std::invalid_argument("theory: sigma, mass, inertia factor, g_contact must be > 0");
  if (!(e_n >= 0.0 && e_n <= 1.0)) throw std::invalid_argument("theory: e_n must be in [0, 1]");
  if (!(beta >= -1.0 && beta <= 1.0)) throw std::invalid_argument("theory: beta must be in [-1, 1]");
  const double k = inertia_factor;
  const double eta0 = k * (1.0 + beta) / (2.0 * (1.0 + k));
  CoolingCoefficients c{};
  c.G = 32.0 * phi * g_contact / (std::sqrt(3.14159265358979323846) * sigma * std::sqrt(mass));
  c.A = 0.25 * (1.0 - e_n * e_n) + eta0 * (1.0 - eta0);
  c.B = eta0 * eta0 / k;
  c.C = (eta0 / k) * (1.0 - eta0 / k);
  c.eta0 = eta0;
  return c;
}

// Same with the Carnahan-Starling contact value (1 - phi/2)/(1 - phi)^3 (physics.md s7).
inline CoolingCoefficients cooling_coefficients_cs(double phi, double sigma, double mass, double inertia_factor,
                                                   double e_n, double beta) {
  const double om = 1.0 - phi;
  return cooling_coefficients(phi, sigma, mass, inertia_factor, e_n, beta, (1.0 - 0.5 * phi) / (om * om * om));
}

// Right-hand side {dT_tr/dt, dT_rot/dt} (physics.md s7).
inline std::array<double, 2> cooling_rhs(const CoolingCoefficients& c, double T_tr, double T_rot) {
  if (!(T_tr >= 0.0)) throw std::domain_error("theory: T_tr must be >= 0");
  const double s = std::sqrt(T_tr);
  return {-c.G * s * (c.A * T_tr - c.B * T_rot), c.G * s * (c.B * T_tr - c.C * T_rot)};
}

// Asymptotic ratio T_rot/T_tr = h + sqrt(1 + h^2), h = (A - C)/(2B) (physics.md s7). Throws for B = 0
// (beta = -1: spins decouple, the ratio keeps its initial value).
inline double cooling_asymptotic_ratio(const CoolingCoefficients& c) {
  if (!(c.B > 0.0)) throw std::domain_error("theory: B = 0 (smooth spheres): no coupled asymptotic ratio");
  const double h = (c.A - c.C) / (2.0 * c.B);
  return h + std::sqrt(1.0 + h * h);
}

// Haff's law for the single-temperature reduction dT/dt = -G a_eff T^{3/2} (exact when beta = -1 with
// a_eff = A, or when T_rot/T_tr starts at the asymptotic ratio r*, with a_eff = A - B r*):
// T(t) = T0/(1 + G a_eff sqrt(T0) t/2)^2.
inline double haff_temperature(double T0, double G_times_a_eff, double t) {
  const double d = 1.0 + 0.5 * G_times_a_eff * std::sqrt(T0) * t;
  return T0 / (d * d);
}

struct CoolingState {
  double t, T_tr, T_rot;
};

// Classical RK4 of a two-temperature ODE {dT_tr/dt, dT_rot/dt} = rhs(T_tr, T_rot) (any right-hand
// side: the closed-form cooling ODE below, or a tabulated one such as theory/kinetic_cooling.hpp).
// Returns the state at each requested time (non-decreasing, >= 0; the integration starts at t = 0
// from (T_tr0, T_rot0)). Each gap between requested times is cut into ceil(gap/h_max) equal steps,
// h_max = max_step(T_tr, T_rot) evaluated once at the start of the gap (> 0; infinity = no step, for
// a right-hand side that vanishes there), so every step is <= that h_max.
template <class Rhs, class MaxStep>
std::vector<CoolingState> integrate_two_temperatures(Rhs&& rhs, double T_tr0, double T_rot0,
                                                     const std::vector<double>& times, MaxStep&& max_step) {
  if (!(T_tr0 >= 0.0) || !(T_rot0 >= 0.0)) throw std::invalid_argument("theory: temperatures must be >= 0");
  std::vector<CoolingState> out;
  out.reserve(times.size());
  double t = 0.0, x = T_tr0, y = T_rot0;
  for (double target : times) {
    if (!(target >= t)) throw std::invalid_argument("theory: times must be non-decreasing and >= 0");
    const double gap = target - t;
    const double h_max = gap > 0.0 ? max_step(x, y) : 1.0;
    if (!(h_max > 0.0)) throw std::invalid_argument("theory: max_step must be > 0");
    const long steps = gap > 0.0 && std::isfinite(h_max) ? static_cast<long>(std::ceil(gap / h_max)) : 0;
    const double h = steps > 0 ? gap / steps : 0.0;
    for (long i = 0; i < steps; ++i) {
      const auto k1 = rhs(x, y);
      const auto k2 = rhs(x + 0.5 * h * k1[0], y + 0.5 * h * k1[1]);
      const auto k3 = rhs(x + 0.5 * h * k2[0], y + 0.5 * h * k2[1]);
      const auto k4 = rhs(x + h * k3[0], y + h * k3[1]);
      x += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
      y += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
    }
    t = target;
    out.push_back({t, x, y});
  }
  return out;
}

// Fixed-step classical RK4 of the closed-form ODE above (integrate_two_temperatures with the constant
// step bound max_step): the state at each requested time, every step <= max_step.
inline std::vector<CoolingState> integrate_cooling(const CoolingCoefficients& c, double T_tr0, double T_rot0,
                                                   const std::vector<double>& times, double max_step) {
  if (!(max_step > 0.0)) throw std::invalid_argument("theory: max_step must be > 0");
  return integrate_two_temperatures([&](double a, double b) { return cooling_rhs(c, a < 0.0 ? 0.0 : a, b); },
                                    T_tr0, T_rot0, times, [max_step](double, double) { return max_step; });
}

}  // namespace edbd::theory
