#pragma once
// Exact results for a free particle under the EDBD (Scala-Voigtmann-De Michele) Brownian scheme:
// ballistic flight between velocity redraws every dt (all components redrawn from N(0, kT/m)), and
// angular velocity redraws every dt_r (N(0, kT/I)). physics.md sections 4 and 7. Every function takes
// kT, mass / moment of inertia and the redraw interval explicitly.
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace edbd::theory {

namespace detail_fb {
inline void require_positive(double x, const char* what) {
  if (!(x > 0.0) || !std::isfinite(x)) throw std::invalid_argument(what);
}
// n = floor(t/dt), s = t - n dt, robust against t/dt landing just below an integer.
inline void split_time(double t, double dt, double& n, double& s) {
  if (!(t >= 0.0)) throw std::invalid_argument("theory: time must be >= 0");
  n = std::floor(t / dt);
  s = t - n * dt;
  if (s < 0.0) {  // rounding: t/dt rounded up to an integer
    n -= 1.0;
    s += dt;
  }
  if (s >= dt) {
    n += 1.0;
    s -= dt;
  }
}
}  // namespace detail_fb

// Translational diffusion coefficient of the scheme D_t = kT dt/(2 m) (physics.md s4).
inline double edbd_translational_diffusion(double kT, double mass, double dt) {
  detail_fb::require_positive(kT, "theory: kT must be > 0");
  detail_fb::require_positive(mass, "theory: mass must be > 0");
  detail_fb::require_positive(dt, "theory: dt must be > 0");
  return kT * dt / (2.0 * mass);
}

// Rotational diffusion coefficient D_r = kT dt_r/(2 I) (physics.md s4).
inline double edbd_rotational_diffusion(double kT, double inertia, double dt_r) {
  detail_fb::require_positive(kT, "theory: kT must be > 0");
  detail_fb::require_positive(inertia, "theory: inertia must be > 0");
  detail_fb::require_positive(dt_r, "theory: dt_r must be > 0");
  return kT * dt_r / (2.0 * inertia);
}

// MSD with the time origin at a redraw: 3 (kT/m)(n dt^2 + s^2), n = floor(t/dt), s = t - n dt
// (physics.md s7; equals 6 D_t t - 3 (kT/m) s (dt - s)).
inline double free_msd_from_redraw(double t, double kT, double mass, double dt) {
  detail_fb::require_positive(kT, "theory: kT must be > 0");
  detail_fb::require_positive(mass, "theory: mass must be > 0");
  detail_fb::require_positive(dt, "theory: dt must be > 0");
  double n, s;
  detail_fb::split_time(t, dt, n, s);
  return 3.0 * (kT / mass) * (n * dt * dt + s * s);
}

// MSD with the time origin uniformly distributed over the redraw phase (what a sampler with origins
// not synchronised to the redraw clock measures): 3 (kT/m)(t^2 - t^3/(3 dt)) for t <= dt,
// 6 D_t (t - dt/3) for t >= dt (physics.md s7).
inline double free_msd_phase_averaged(double t, double kT, double mass, double dt) {
  detail_fb::require_positive(kT, "theory: kT must be > 0");
  detail_fb::require_positive(mass, "theory: mass must be > 0");
  detail_fb::require_positive(dt, "theory: dt must be > 0");
  if (!(t >= 0.0)) throw std::invalid_argument("theory: time must be >= 0");
  if (t <= dt) return 3.0 * (kT / mass) * (t * t - t * t * t / (3.0 * dt));
  return 6.0 * edbd_translational_diffusion(kT, mass, dt) * (t - dt / 3.0);
}

// Free Newtonian particle (no redraws, the limit dt -> infinity of both forms above): ballistic MSD
// <|v t|^2> = 3 (kT/m) t^2 (Maxwellian velocity, physics.md s6/s7).
inline double free_msd_ballistic(double t, double kT, double mass) {
  detail_fb::require_positive(kT, "theory: kT must be > 0");
  detail_fb::require_positive(mass, "theory: mass must be > 0");
  if (!(t >= 0.0)) throw std::invalid_argument("theory: time must be >= 0");
  return 3.0 * (kT / mass) * t * t;
}

// Self-intermediate scattering function of the free (Gaussian) particle F_s(k,t) = exp(-k^2 MSD/6)
// (physics.md s7); pass either MSD form.
inline double free_self_intermediate_scattering(double k, double msd) { return std::exp(-k * k * msd / 6.0); }

// <P_l(u.u')> after one rotation by a random rotation vector w with independent N(0, x) components
// (isotropic axis, angle theta = |w|):
//   g_1(x) = [1 + 2(1 - x) e^{-x/2}]/3,  g_2(x) = [1 + 2(1 - x) e^{-x/2} + 2(1 - 4x) e^{-2x}]/5.
// (From <P_l> = [1 + 2 sum_{m=1}^{l} <cos(m theta)>]/(2l+1) with the 3D Gaussian average
// <cos(m |w|)> = (1 - m^2 x) e^{-m^2 x/2}.)
inline double gaussian_rotation_factor(int l, double x) {
  if (!(x >= 0.0)) throw std::invalid_argument("theory: rotation variance must be >= 0");
  const double c1 = (1.0 - x) * std::exp(-0.5 * x);
  if (l == 1) return (1.0 + 2.0 * c1) / 3.0;
  if (l == 2) return (1.0 + 2.0 * c1 + 2.0 * (1.0 - 4.0 * x) * std::exp(-2.0 * x)) / 5.0;
  throw std::invalid_argument("theory: the rotation factor supports l = 1, 2");
}

// Free-rotor factor of one ballistic rotation interval of length s (physics.md s7): the rotation
// vector w s has N(0, kT s^2/I) components, so f_l(s) = g_l(x), x = kT s^2/I.
inline double free_rotor_factor(int l, double s, double kT, double inertia) {
  detail_fb::require_positive(kT, "theory: kT must be > 0");
  detail_fb::require_positive(inertia, "theory: inertia must be > 0");
  if (!(s >= 0.0)) throw std::invalid_argument("theory: interval must be >= 0");
  return gaussian_rotation_factor(l, kT * s * s / inertia);
}

// Time-stepping Brownian dynamics (physics.md s8): each step of length dt turns the orientation by
// a rotation vector with N(0, 2 D_r dt) components, so <P_l(n dt)> = g_l(2 D_r dt)^n exactly.
inline double stepped_rotor_orientational_correlation(int l, uint64_t steps, double D_r, double dt) {
  detail_fb::require_positive(D_r, "theory: D_r must be > 0");
  detail_fb::require_positive(dt, "theory: dt must be > 0");
  return std::pow(gaussian_rotation_factor(l, 2.0 * D_r * dt), static_cast<double>(steps));
}

// Brownian rotor, origin at a rotational redraw: <P_l(t)> = f_l(dt_r)^n f_l(s), n = floor(t/dt_r),
// s = t - n dt_r (physics.md s7).
inline double brownian_rotor_orientational_correlation(int l, double t, double kT, double inertia, double dt_r) {
  detail_fb::require_positive(dt_r, "theory: dt_r must be > 0");
  double n, s;
  detail_fb::split_time(t, dt_r, n, s);
  return std::pow(free_rotor_factor(l, dt_r, kT, inertia), n) * free_rotor_factor(l, s, kT, inertia);
}

// Exact long-time decay rate of the Brownian rotor: -ln f_l(dt_r)/dt_r.
inline double brownian_rotor_exact_rate(int l, double kT, double inertia, double dt_r) {
  return -std::log(free_rotor_factor(l, dt_r, kT, inertia)) / dt_r;
}

// Leading-order form of that rate: l(l+1) D_r (1 + x_r/12), x_r = kT dt_r^2/I (physics.md s7).
inline double brownian_rotor_long_time_rate(int l, double kT, double inertia, double dt_r) {
  const double x = kT * dt_r * dt_r / inertia;
  return l * (l + 1) * edbd_rotational_diffusion(kT, inertia, dt_r) * (1.0 + x / 12.0);
}

// Time scales of the free EDBD particle (physics.md s4): tau_t = a^2/D_t, the time to diffuse a
// radius, and tau_r = 1/D_r (standard system: 200 and 266.67).
inline double translational_time_scale(double radius, double D_t) {
  detail_fb::require_positive(radius, "theory: radius must be > 0");
  detail_fb::require_positive(D_t, "theory: D_t must be > 0");
  return radius * radius / D_t;
}
inline double rotational_time_scale(double D_r) {
  detail_fb::require_positive(D_r, "theory: D_r must be > 0");
  return 1.0 / D_r;
}

// Equipartition: mean kinetic energy per particle of three quadratic degrees of freedom,
// <E_tr> = <E_rot> = 3 kT/2 (physics.md s6).
inline double equipartition_energy(double kT) { return 1.5 * kT; }

// Free Newtonian sphere (no redraws): <P_l(t)> = f_l(t), plateaus 1/3 (l = 1) and 1/5 (l = 2) (physics.md s7).
inline double newtonian_rotor_orientational_correlation(int l, double t, double kT, double inertia) {
  return free_rotor_factor(l, t, kT, inertia);
}

// Ideal rotational diffusion <P_l(t)> = exp(-l(l+1) D_r t) (physics.md s6, references.md s3).
inline double rotational_diffusion_correlation(int l, double t, double D_r) {
  return std::exp(-l * (l + 1) * D_r * t);
}

}  // namespace edbd::theory
