#pragma once
// Hard-sphere equilibrium theory: equations of state, Enskog kinetic theory, Percus-Yevick (PY)
// structure and the Verlet-Weis (VW) correction. Header-only, no dependencies beyond the standard
// library. Every function takes its physical parameters explicitly (volume fraction phi, diameter
// sigma, mass, kT); nothing assumes m = 1, a = 1 or kT = 1.
//
// Sources: docs/physics.md sections 6, 7 and docs/references.md sections 2, 3 (cited below as
// "physics.md s7" and "references.md s3"). Literature: Carnahan & Starling, J. Chem.
// Phys. 51, 635 (1969); Wertheim, PRL 10, 321 (1963); Thiele, J. Chem. Phys. 39, 474 (1963);
// Baxter, Aust. J. Phys. 21, 563 (1968) (real-space factorisation of the Ornstein-Zernike equation);
// Verlet & Weis, Phys. Rev. A 5, 939 (1972); van Blaaderen et al., J. Chem. Phys. 96, 4591 (1992).
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace edbd::theory {

inline constexpr double kPi = 3.14159265358979323846;

namespace detail {
inline void require_phi(double phi) {
  if (!(phi > 0.0 && phi < 1.0)) throw std::invalid_argument("theory: volume fraction must be in (0, 1)");
}
inline void require_positive(double x, const char* what) {
  if (!(x > 0.0) || !std::isfinite(x)) throw std::invalid_argument(what);
}
}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Densities
// ---------------------------------------------------------------------------------------------

// Number density n = N/V of spheres of radius a at volume fraction phi: phi = n (4/3) pi a^3 (physics.md s5).
inline double number_density(double phi, double radius) {
  detail::require_positive(radius, "theory: radius must be > 0");
  if (!(phi >= 0.0)) throw std::invalid_argument("theory: phi must be >= 0");
  return phi / ((4.0 / 3.0) * kPi * radius * radius * radius);
}

// Same, from the diameter sigma = 2a: n = 6 phi / (pi sigma^3).
inline double number_density_from_diameter(double phi, double sigma) { return number_density(phi, 0.5 * sigma); }

// ---------------------------------------------------------------------------------------------
// Equations of state
// ---------------------------------------------------------------------------------------------

// Carnahan-Starling Z = PV/(NkT) = (1 + phi + phi^2 - phi^3)/(1 - phi)^3 (physics.md s7, references.md s3).
inline double cs_compressibility_factor(double phi) {
  detail::require_phi(phi);
  const double om = 1.0 - phi;
  return (1.0 + phi + phi * phi - phi * phi * phi) / (om * om * om);
}

// Relative accuracy of Carnahan-Starling against precise simulations below freezing, "within
// about 0.1-0.3 %" (physics.md s7): the allowance a comparison of a measured Z with CS adds to
// its statistical tolerance (CS is 0.26 % low at phi = 0.3 by the exact virial coefficients).
inline constexpr double cs_relative_accuracy = 0.003;

// Boublik-Mansoori-Carnahan-Starling-Leland equation of state of a hard-sphere mixture
// (T. Boublik, J. Chem. Phys. 53, 471 (1970); G. A. Mansoori, N. F. Carnahan, K. E. Starling,
// T. W. Leland, J. Chem. Phys. 54, 1523 (1971)), from the diameter of every sphere and the number
// density n = N/V:
//   Z = 1/(1 - x3) + 3 x1 x2/(x0 (1 - x3)^2) + (3 - x3) x2^3/(x0 (1 - x3)^3),
//   x_k = (pi/6) n <sigma^k>  (the mean over the spheres; x3 = phi).
// For one species it is Carnahan-Starling; accuracy like CS (references.md s3).
inline double bmcsl_compressibility_factor(const std::vector<double>& diameters, double number_density) {
  if (diameters.empty()) throw std::invalid_argument("theory: BMCSL needs at least one diameter");
  double x[4] = {0, 0, 0, 0};
  const double weight = kPi / 6.0 * number_density / static_cast<double>(diameters.size());
  for (double d : diameters)
    for (int k = 0; k < 4; ++k) x[k] += weight * std::pow(d, k);
  detail::require_phi(x[3]);
  const double om = 1.0 - x[3];
  return 1.0 / om + 3.0 * x[1] * x[2] / (x[0] * om * om) +
         (3.0 - x[3]) * x[2] * x[2] * x[2] / (x[0] * om * om * om);
}

// Carnahan-Starling contact value g(sigma+) = (1 - phi/2)/(1 - phi)^3 (physics.md s7, references.md s3).
inline double cs_contact_value(double phi) {
  detail::require_phi(phi);
  const double om = 1.0 - phi;
  return (1.0 - 0.5 * phi) / (om * om * om);
}

// Integral of cs_contact_value from phi0 to phi: with u = 1 - phi the antiderivative is
// 1/(4 u^2) + 1/(2 u) (by hand: (1 - phi/2)/u^3 = 1/(2 u^3) + 1/(2 u^2)).
inline double cs_contact_value_integral(double phi0, double phi) {
  detail::require_phi(phi0);
  detail::require_phi(phi);
  const auto antiderivative = [](double x) {
    const double u = 1.0 - x;
    return 1.0 / (4.0 * u * u) + 1.0 / (2.0 * u);
  };
  return antiderivative(phi) - antiderivative(phi0);
}

// Carnahan-Starling S(0) = kT (dn/dP)_T = (1-phi)^4/(1 + 4phi + 4phi^2 - 4phi^3 + phi^4),
// i.e. 1/(d(n Z)/dn) of the CS Z above (derivative done by hand; used by Verlet-Weis).
inline double cs_structure_factor_zero(double phi) {
  detail::require_phi(phi);
  const double om = 1.0 - phi;
  const double p2 = phi * phi;
  return om * om * om * om / (1.0 + 4.0 * phi + 4.0 * p2 - 4.0 * p2 * phi + p2 * p2);
}

// Percus-Yevick virial route Z_v = (1 + 2phi + 3phi^2)/(1 - phi)^2 (references.md s3).
inline double py_virial_compressibility_factor(double phi) {
  detail::require_phi(phi);
  const double om = 1.0 - phi;
  return (1.0 + 2.0 * phi + 3.0 * phi * phi) / (om * om);
}

// Percus-Yevick compressibility route Z_c = (1 + phi + phi^2)/(1 - phi)^3 (references.md s3).
inline double py_compressibility_route_factor(double phi) {
  detail::require_phi(phi);
  const double om = 1.0 - phi;
  return (1.0 + phi + phi * phi) / (om * om * om);
}

// PY contact value (virial route, Z_v = 1 + 4 phi g(sigma+)): g(sigma+) = (1 + phi/2)/(1 - phi)^2.
inline double py_contact_value(double phi) {
  detail::require_phi(phi);
  const double om = 1.0 - phi;
  return (1.0 + 0.5 * phi) / (om * om);
}

// PY S(0) = (1 - phi)^4/(1 + 2 phi)^2 = 1/(d(n Z_c)/dn) (Wertheim 1963; references.md s3).
inline double py_structure_factor_zero(double phi) {
  detail::require_phi(phi);
  const double om = 1.0 - phi;
  const double d = 1.0 + 2.0 * phi;
  return om * om * om * om / (d * d);
}

// Global Steinhardt bond order Q6 of the perfect fcc crystal (12 nearest neighbours; Steinhardt,
// Nelson, Ronchetti, Phys. Rev. B 28, 784 (1983)). By the addition theorem
// Q6^2 = (1/144) sum_{b,b'} P_6(cos theta_bb'); every fcc bond sees the 12 bonds at cosines
// 1, 1/2 (4), 0 (2), -1/2 (4), -1, so Q6^2 = (2 + 8 P_6(1/2) + 2 P_6(0))/12 = 169/512 and
// Q6 = 13/(16 sqrt 2) = 0.574524 (references.md s3).
inline double fcc_q6() { return 13.0 / (16.0 * std::sqrt(2.0)); }

// Freezing packing fraction of monodisperse hard spheres, phi_f = 0.494 (melting 0.545; W. G. Hoover,
// F. H. Ree, J. Chem. Phys. 49, 3609 (1968); references.md s3): the end of the fluid branch.
inline constexpr double freezing_packing_fraction = 0.494;

// ---------------------------------------------------------------------------------------------
// Enskog kinetic theory (physics.md s7)
// ---------------------------------------------------------------------------------------------

// Enskog collision frequency per particle w_E = 4 n sigma^2 g(sigma+) sqrt(pi kT/m), for an arbitrary
// contact value g_contact (physics.md s7).
inline double enskog_collision_frequency(double n, double sigma, double g_contact, double kT, double mass) {
  detail::require_positive(sigma, "theory: sigma must be > 0");
  detail::require_positive(kT, "theory: kT must be > 0");
  detail::require_positive(mass, "theory: mass must be > 0");
  return 4.0 * n * sigma * sigma * g_contact * std::sqrt(kPi * kT / mass);
}

// Same with the Carnahan-Starling contact value and n = 6 phi/(pi sigma^3) (physics.md s7).
inline double enskog_collision_frequency_cs(double phi, double sigma, double kT, double mass) {
  return enskog_collision_frequency(number_density_from_diameter(phi, sigma), sigma, cs_contact_value(phi), kT,
                                    mass);
}

// Enskog mean free time 1/w_E (physics.md s7), CS contact value.
inline double enskog_mean_free_time_cs(double phi, double sigma, double kT, double mass) {
  return 1.0 / enskog_collision_frequency_cs(phi, sigma, kT, mass);
}

// Enskog self-diffusion D_E = (3/(8 n sigma^2 g(sigma+))) sqrt(kT/(pi m)) (physics.md s7).
inline double enskog_self_diffusion(double n, double sigma, double g_contact, double kT, double mass) {
  detail::require_positive(n, "theory: n must be > 0");
  detail::require_positive(sigma, "theory: sigma must be > 0");
  detail::require_positive(kT, "theory: kT must be > 0");
  detail::require_positive(mass, "theory: mass must be > 0");
  return 3.0 / (8.0 * n * sigma * sigma * g_contact) * std::sqrt(kT / (kPi * mass));
}

// Same with the Carnahan-Starling contact value.
inline double enskog_self_diffusion_cs(double phi, double sigma, double kT, double mass) {
  return enskog_self_diffusion(number_density_from_diameter(phi, sigma), sigma, cs_contact_value(phi), kT, mass);
}

// ---------------------------------------------------------------------------------------------
// Brownian hard spheres: dilute limit and experimental (hydrodynamic) trends
// ---------------------------------------------------------------------------------------------

// Dilute Brownian limit without hydrodynamics D_L/D_0 = 1 - 2 phi (first order only; physics.md s7).
inline double dilute_brownian_long_time_ratio(double phi) { return 1.0 - 2.0 * phi; }

// van Blaaderen et al. 1992: D_s^short/D_0 = (1 - phi)/(1 + 1.5 phi) (references.md s2, with hydrodynamics).
inline double van_blaaderen_short_time_ratio(double phi) { return (1.0 - phi) / (1.0 + 1.5 * phi); }

// van Blaaderen et al. 1992: D_s^long/D_0 = (1 - phi)^3/(1 + 1.5 phi + 2 phi^2 + 3 phi^3) (references.md s2).
inline double van_blaaderen_long_time_ratio(double phi) {
  const double om = 1.0 - phi;
  return om * om * om / (1.0 + 1.5 * phi + 2.0 * phi * phi + 3.0 * phi * phi * phi);
}

// ---------------------------------------------------------------------------------------------
// Percus-Yevick structure (Wertheim-Thiele solution)
// ---------------------------------------------------------------------------------------------

// Coefficients of Wertheim's direct correlation c(r) = -(alpha + beta x + gamma x^3), x = r/sigma < 1,
// c = 0 for x > 1, with alpha = (1+2phi)^2/(1-phi)^4, beta = -6 phi (1+phi/2)^2/(1-phi)^4,
// gamma = phi alpha/2 (references.md s3, written there for sigma = 1).
struct PyDirectCorrelationCoefficients {
  double alpha, beta, gamma;
};

inline PyDirectCorrelationCoefficients py_direct_correlation_coefficients(double phi) {
  detail::require_phi(phi);
  const double om4 = std::pow(1.0 - phi, 4);
  const double alpha = (1.0 + 2.0 * phi) * (1.0 + 2.0 * phi) / om4;
  const double beta = -6.0 * phi * (1.0 + 0.5 * phi) * (1.0 + 0.5 * phi) / om4;
  return {alpha, beta, 0.5 * phi * alpha};
}

// c(r) in real space (dimensionless; r and sigma in the same length unit) (references.md s3).
inline double py_direct_correlation_r(double r, double phi, double sigma) {
  detail::require_positive(sigma, "theory: sigma must be > 0");
  const auto c = py_direct_correlation_coefficients(phi);
  const double x = r / sigma;
  if (x >= 1.0) return 0.0;
  return -(c.alpha + c.beta * x + c.gamma * x * x * x);
}

// Fourier transform c(q) = 4 pi int_0^sigma c(r) r^2 sin(qr)/(qr) dr in closed form (units length^3).
// With Q = q sigma and J_m(Q) = int_0^1 x^m sin(Qx)/(Qx) dx:  c(q) = -4 pi sigma^3 (alpha J_2 + beta J_3
// + gamma J_5). Closed forms of J_m by repeated integration by parts (derived here); for Q < 2 the
// power series J_m = sum_j (-1)^j Q^{2j}/((2j+1)! (m+2j+1)) avoids cancellation.
inline double py_direct_correlation_q(double q, double phi, double sigma) {
  detail::require_positive(sigma, "theory: sigma must be > 0");
  const auto c = py_direct_correlation_coefficients(phi);
  const double Q = std::abs(q * sigma);
  double j2, j3, j5;
  if (Q < 2.0) {
    j2 = j3 = j5 = 0.0;
    double term = 1.0;  // (-1)^j Q^{2j}/(2j+1)!
    for (int j = 0; j < 30; ++j) {
      j2 += term / (3.0 + 2 * j);
      j3 += term / (4.0 + 2 * j);
      j5 += term / (6.0 + 2 * j);
      term *= -Q * Q / ((2.0 * j + 2.0) * (2.0 * j + 3.0));
    }
  } else {
    const double s = std::sin(Q), co = std::cos(Q);
    const double Q2 = Q * Q, Q3 = Q2 * Q, Q4 = Q2 * Q2, Q5 = Q4 * Q;
    // I_n = int_0^1 x^n sin(Qx) dx;  J_{n+1} = I_n / Q.
    const double i1 = (s - Q * co) / Q2;
    const double i2 = (2.0 * Q * s - (Q2 - 2.0) * co - 2.0) / Q3;
    const double i4 = -co / Q + 4.0 * s / Q2 + 12.0 * co / Q3 - 24.0 * s / Q4 - 24.0 * co / Q5 + 24.0 / Q5;
    j2 = i1 / Q;
    j3 = i2 / Q;
    j5 = i4 / Q;
  }
  return -4.0 * kPi * sigma * sigma * sigma * (c.alpha * j2 + c.beta * j3 + c.gamma * j5);
}

// PY structure factor S(k) = 1/(1 - n c(k)), n = 6 phi/(pi sigma^3) (references.md s3).
inline double py_structure_factor(double k, double phi, double sigma) {
  const double n = number_density_from_diameter(phi, sigma);
  return 1.0 / (1.0 - n * py_direct_correlation_q(k, phi, sigma));
}

// Verlet-Weis shifted volume fraction phi_VW = phi (1 - phi/16) (references.md s3).
inline double verlet_weis_phi(double phi) { return phi * (1.0 - phi / 16.0); }

// Verlet-Weis corrected S(k) = S_PY(k_VW; phi_VW), k_VW = k (phi_VW/phi)^(1/3), same sigma (references.md s3).
// (This is the density/length shift only; the VW short-range correction to g(r) has no effect
// included here.)
inline double verlet_weis_structure_factor(double k, double phi, double sigma) {
  const double pw = verlet_weis_phi(phi);
  return py_structure_factor(k * std::cbrt(pw / phi), pw, sigma);
}

// PY radial distribution function g(r), by Baxter's real-space factorisation of the OZ equation
// (analytically equivalent to Wertheim's solution; chosen over the inverse Fourier transform of
// S(k) - 1 because that integral converges only like 1/k and cannot resolve the contact jump).
//   r h(r) = -Q'(r) + 2 pi n int_0^sigma (r - t) h(|r - t|) Q(t) dt,     h = g - 1,
//   Q(t) = (a/2)(t^2 - sigma^2) + b sigma (t - sigma) for 0 <= t <= sigma, Q = 0 beyond,
//   a = (1 + 2phi)/(1 - phi)^2, b = -3 phi/(2 (1 - phi)^2).
// For r > sigma, Q'(r) = 0 and h(s) = -1 for s < sigma, so u(r) = r h(r) obeys
//   u(r) = 2 pi n [ int_0^{min(r-sigma, sigma)} u(r - t) Q(t) dt + int_{r-sigma}^{sigma} -(r - t) Q(t) dt ],
// the second (known) piece present only for sigma < r < 2 sigma and integrated exactly (polynomial).
// The first is marched outward on a grid of step sigma/M with the trapezoidal rule (implicit in the
// t = 0 node, solved exactly); a kink of g at 2 sigma, 3 sigma ... falls on nodes, so the error is
// O(M^-2) with an even expansion, and one Richardson step (grids M and 2M, (4 g_2M - g_M)/3) gives
// O(M^-4). The contact value u(sigma+) = 2 pi n int_0^sigma -(sigma - t) Q(t) dt is exact and
// equals sigma (g_PY(sigma+) - 1) with g_PY(sigma+) = (1 + phi/2)/(1 - phi)^2.
// Evaluation between nodes: 4-point Lagrange interpolation on r > sigma. g = 0 for r < sigma,
// g(sigma) returns the contact value (right limit). Throws for r > r_max.
class PercusYevickRdf {
 public:
  PercusYevickRdf(double phi, double sigma, double r_max, int points_per_sigma = 1000, bool richardson = true)
      : phi_(phi), sigma_(sigma), m_(points_per_sigma) {
    detail::require_phi(phi);
    detail::require_positive(sigma, "theory: sigma must be > 0");
    if (!(r_max > sigma)) throw std::invalid_argument("theory: r_max must exceed sigma");
    if (points_per_sigma < 8) throw std::invalid_argument("theory: points_per_sigma must be >= 8");
    dr_ = sigma / m_;
    nodes_ = static_cast<int>(std::ceil(r_max / dr_)) + 4;
    r_max_ = (nodes_ - 4) * dr_;
    std::vector<double> u = march(m_, nodes_);
    if (richardson) {
      std::vector<double> u2 = march(2 * m_, 2 * nodes_);
      for (int i = m_; i <= nodes_; ++i) u[i] = (4.0 * u2[2 * i] - u[i]) / 3.0;
    }
    g_.assign(nodes_ + 1, 0.0);
    for (int i = m_; i <= nodes_; ++i) g_[i] = 1.0 + u[i] / (i * dr_);
  }

  double phi() const { return phi_; }
  double sigma() const { return sigma_; }
  double r_max() const { return r_max_; }
  double grid_step() const { return dr_; }
  // Grid values g(i * grid_step()) for i >= points_per_sigma (node points_per_sigma is sigma+).
  const std::vector<double>& grid_values() const { return g_; }
  int contact_index() const { return m_; }

  double contact_value() const { return g_[m_]; }

  double operator()(double r) const {
    if (r < sigma_) return 0.0;
    if (r > r_max_) throw std::out_of_range("theory: PercusYevickRdf evaluated beyond r_max");
    const double x = r / dr_;
    int i = static_cast<int>(std::floor(x));
    if (i < m_) i = m_;
    int i0 = i - 1;
    if (i0 < m_) i0 = m_;
    if (i0 + 3 > nodes_) i0 = nodes_ - 3;
    double sum = 0.0;
    for (int p = 0; p < 4; ++p) {
      double w = 1.0;
      for (int q = 0; q < 4; ++q)
        if (q != p) w *= (x - (i0 + q)) / static_cast<double>(p - q);
      sum += w * g_[i0 + p];
    }
    return sum;
  }

 private:
  // Returns u(r_i) = r_i h(r_i) for i = M .. nodes (right limit at i = M); entries below M unused.
  std::vector<double> march(int M, int nodes) const {
    const double phi = phi_, s = sigma_;
    const double n = number_density_from_diameter(phi, s);
    const double om2 = (1.0 - phi) * (1.0 - phi);
    const double a = (1.0 + 2.0 * phi) / om2;
    const double b = -1.5 * phi / om2;
    const double q2 = 0.5 * a, q1 = b * s, q0 = -0.5 * a * s * s - b * s * s;  // Q(t) = q2 t^2 + q1 t + q0
    const double h = s / M;
    std::vector<double> Q(M + 1);
    for (int j = 0; j <= M; ++j) {
      const double t = j * h;
      Q[j] = (j == M) ? 0.0 : q2 * t * t + q1 * t + q0;
    }
    auto inner = [&](double r) {  // int_{r-s}^{s} -(r - t) Q(t) dt, exact
      auto F = [&](double t) {
        return -q2 * t * t * t * t / 4.0 + (r * q2 - q1) * t * t * t / 3.0 + (r * q1 - q0) * t * t / 2.0 + r * q0 * t;
      };
      return -(F(s) - F(r - s));
    };
    const double c = 2.0 * kPi * n;
    std::vector<double> u(nodes + 1, 0.0);
    u[M] = c * inner(s);
    const double denom = 1.0 - c * h * 0.5 * Q[0];
    for (int i = M + 1; i <= nodes; ++i) {
      const int J = (i - M < M) ? (i - M) : M;
      double acc = 0.5 * u[i - J] * Q[J];
      for (int j = 1; j < J; ++j) acc += u[i - j] * Q[j];
      double rhs = c * h * acc;
      if (i < 2 * M) rhs += c * inner(i * h);
      u[i] = rhs / denom;
    }
    return u;
  }

  double phi_, sigma_;
  int m_;
  double dr_ = 0.0, r_max_ = 0.0;
  int nodes_ = 0;
  std::vector<double> g_;
};

// Verlet-Weis g(r) (Verlet & Weis 1972): for r >= sigma
//   g_VW(r) = g_PY(r; phi_w, d') + (A/r) exp(-mu (r - sigma)) cos(mu (r - sigma)),  g_VW = 0 for r < sigma,
// phi_w = phi (1 - phi/16), d' = sigma (phi_w/phi)^(1/3) (the PY fluid of diameter d' at the true
// number density has packing fraction phi_w). The two parameters are fixed by the two conditions VW
// state: (1) the contact value equals Carnahan-Starling: A = sigma [g_CS(sigma+) - g_PY(sigma; phi_w, d')];
// (2) the compressibility sum rule S(0) = 1 + n int (g_VW - 1) d^3r reproduces CS. Using
// int_sigma^inf r^2 (A/r) e^{-mu x} cos(mu x) dr = A sigma/(2 mu) (x = r - sigma, derived here), (2) gives
//   mu = 2 pi n A sigma / [S_CS(0) - S_PY(0; phi_w) + 4 pi n int_{d'}^{sigma} r^2 g_PY(r; phi_w, d') dr].
// Both conditions are imposed exactly here (the last integral numerically on the PY grid); VW's
// paper (and later parametrisations) evaluate that small integral approximately, so mu may differ
// from their printed numbers in the last digits. This is a reconstruction from the stated
// conditions, not a transcription of VW's printed expressions.
class VerletWeisRdf {
 public:
  VerletWeisRdf(double phi, double sigma, double r_max, int points_per_sigma = 1000)
      : phi_(phi),
        sigma_(sigma),
        phi_w_(verlet_weis_phi(phi)),
        d_(sigma * std::cbrt(verlet_weis_phi(phi) / phi)),
        py_(verlet_weis_phi(phi), sigma * std::cbrt(verlet_weis_phi(phi) / phi), r_max, points_per_sigma) {
    A_ = sigma_ * (cs_contact_value(phi_) - py_(sigma_));
    const double n = number_density_from_diameter(phi_, sigma_);
    // int_{d'}^{sigma} r^2 g_PY dr by composite Simpson on the interpolant (smooth there).
    const int ns = 200;
    const double hh = (sigma_ - d_) / ns;
    double integ = 0.0;
    for (int i = 0; i <= ns; ++i) {
      const double r = d_ + i * hh;
      const double w = (i == 0 || i == ns) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      integ += w * r * r * py_(r);
    }
    integ *= hh / 3.0;
    const double deficit =
        cs_structure_factor_zero(phi_) - py_structure_factor_zero(phi_w_) + 4.0 * kPi * n * integ;
    if (!(deficit > 0.0) || !(A_ > 0.0))
      throw std::domain_error("theory: Verlet-Weis parameters not positive at this phi");
    mu_ = 2.0 * kPi * n * A_ * sigma_ / deficit;
  }

  double A() const { return A_; }    // length units
  double mu() const { return mu_; }  // inverse length
  double phi_w() const { return phi_w_; }
  double d_eff() const { return d_; }
  double r_max() const { return py_.r_max(); }

  double operator()(double r) const {
    if (r < sigma_) return 0.0;
    const double x = r - sigma_;
    return py_(r) + (A_ / r) * std::exp(-mu_ * x) * std::cos(mu_ * x);
  }

 private:
  double phi_, sigma_, phi_w_, d_;
  PercusYevickRdf py_;
  double A_ = 0.0, mu_ = 0.0;
};

}  // namespace edbd::theory
