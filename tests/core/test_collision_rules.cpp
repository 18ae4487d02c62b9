// Tests of the collision rules against the exact oracles of docs/physics.md sec. 7 (and sec. 3).
// The oracles (masses, contact velocity, energies, momenta, beta) are computed here independently of
// the library; the library's apply_impulse is what is being checked, together with each rule.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>

#include "core/collision_rules.hpp"

using namespace edbd;

namespace {

// Rounding-level relative tolerance. Every check compares an absolute error with tol times the
// natural scale of the quantity (sum of magnitudes of the terms that enter it).
constexpr double tol = 1e-12;
constexpr int n_random = 20000;

// ---- independent oracles --------------------------------------------------------------------

double oracle_mij(const ContactPair& p) { return 1.0 / (1.0 / p.mass_i + 1.0 / p.mass_j); }
double oracle_mt(const ContactPair& p) {
  return 1.0 / (1.0 / p.mass_i + 1.0 / p.mass_j + p.radius_i * p.radius_i / p.inertia_i +
                p.radius_j * p.radius_j / p.inertia_j);
}
// v_c = v_i - v_j - (a_i w_i + a_j w_j) x n, written out as the two surface-point velocities.
Vec3 oracle_vc(const Vec3& n, const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj,
               double ai, double aj) {
  const Vec3 contact_i = vi + wi.cross(-ai * n);  // contact point at r_i - a_i n
  const Vec3 contact_j = vj + wj.cross(aj * n);   // contact point at r_j + a_j n
  return contact_i - contact_j;
}

struct Checked {
  ContactPair before;
  PostCollision after;
  Vec3 r_i, r_j;  // explicit positions: r_i = r_j + (a_i + a_j) n
  // derived
  double u = 0, u_after = 0, s = 0;
  Vec3 vct, vct_after;
  double E = 0, E_after = 0;
  double vel_scale = 0;
};

Checked evaluate(const ContactPair& p, const Vec3& dp, const Vec3& r_j) {
  Checked c;
  c.before = p;
  c.after = apply_impulse(p, dp);
  c.r_j = r_j;
  c.r_i = r_j + (p.radius_i + p.radius_j) * p.normal;
  const Vec3& n = p.normal;
  const Vec3 vc = oracle_vc(n, p.velocity_i, p.velocity_j, p.spin_i, p.spin_j, p.radius_i, p.radius_j);
  const Vec3 vc2 = oracle_vc(n, c.after.velocity_i, c.after.velocity_j, c.after.spin_i,
                             c.after.spin_j, p.radius_i, p.radius_j);
  c.u = n.dot(vc);
  c.u_after = n.dot(vc2);
  c.vct = vc - c.u * n;
  c.vct_after = vc2 - c.u_after * n;
  c.s = c.vct.norm();
  auto energy = [&](const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj) {
    return 0.5 * (p.mass_i * vi.squaredNorm() + p.mass_j * vj.squaredNorm() +
                  p.inertia_i * wi.squaredNorm() + p.inertia_j * wj.squaredNorm());
  };
  c.E = energy(p.velocity_i, p.velocity_j, p.spin_i, p.spin_j);
  c.E_after = energy(c.after.velocity_i, c.after.velocity_j, c.after.spin_i, c.after.spin_j);
  c.vel_scale = p.velocity_i.norm() + p.velocity_j.norm() + p.radius_i * p.spin_i.norm() +
                p.radius_j * p.spin_j.norm() + c.after.velocity_i.norm() +
                c.after.velocity_j.norm() + p.radius_i * c.after.spin_i.norm() +
                p.radius_j * c.after.spin_j.norm();
  return c;
}

// Linear momentum and total angular momentum (spins + r x m v) of the isolated pair.
void check_conservation(const Checked& c) {
  const ContactPair& p = c.before;
  const PostCollision& a = c.after;
  const Vec3 P0 = p.mass_i * p.velocity_i + p.mass_j * p.velocity_j;
  const Vec3 P1 = p.mass_i * a.velocity_i + p.mass_j * a.velocity_j;
  const double P_scale = p.mass_i * (p.velocity_i.norm() + a.velocity_i.norm()) +
                         p.mass_j * (p.velocity_j.norm() + a.velocity_j.norm());
  REQUIRE((P1 - P0).norm() <= tol * P_scale);
  const Vec3 L0 = p.inertia_i * p.spin_i + p.inertia_j * p.spin_j +
                  c.r_i.cross(p.mass_i * p.velocity_i) + c.r_j.cross(p.mass_j * p.velocity_j);
  const Vec3 L1 = p.inertia_i * a.spin_i + p.inertia_j * a.spin_j +
                  c.r_i.cross(p.mass_i * a.velocity_i) + c.r_j.cross(p.mass_j * a.velocity_j);
  const double L_scale =
      p.inertia_i * (p.spin_i.norm() + a.spin_i.norm()) +
      p.inertia_j * (p.spin_j.norm() + a.spin_j.norm()) +
      c.r_i.norm() * p.mass_i * (p.velocity_i.norm() + a.velocity_i.norm()) +
      c.r_j.norm() * p.mass_j * (p.velocity_j.norm() + a.velocity_j.norm());
  REQUIRE((L1 - L0).norm() <= tol * L_scale);
}

// n.v_c' = -e_n n.v_c, v_ct' = -beta v_ct and the closed-form energy change (physics.md sec. 3).
void check_outcome(const Checked& c, double en, double beta) {
  REQUIRE(std::abs(c.u_after + en * c.u) <= tol * c.vel_scale);
  REQUIRE((c.vct_after + beta * c.vct).norm() <= tol * c.vel_scale);
  const double mij = oracle_mij(c.before), mt = oracle_mt(c.before);
  const double dE = -0.5 * mij * (1 - en * en) * c.u * c.u - 0.5 * mt * (1 - beta * beta) * c.s * c.s;
  REQUIRE(std::abs((c.E_after - c.E) - dE) <= tol * (c.E + c.E_after));
}

void check_spins_unchanged(const Checked& c, const Vec3& dp) {
  const ContactPair& p = c.before;
  // n x dp vanishes for dp || n only up to rounding of the cross product.
  REQUIRE((c.after.spin_i - p.spin_i).norm() <=
          tol * (p.spin_i.norm() + p.radius_i / p.inertia_i * dp.norm()));
  REQUIRE((c.after.spin_j - p.spin_j).norm() <=
          tol * (p.spin_j.norm() + p.radius_j / p.inertia_j * dp.norm()));
}

// ---- random collisions ----------------------------------------------------------------------

struct Sampler {
  std::mt19937_64 rng;
  explicit Sampler(std::uint64_t seed) : rng(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  double log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }
  Vec3 gaussian() {
    std::normal_distribution<double> g(0.0, 1.0);
    return Vec3(g(rng), g(rng), g(rng));
  }
  Vec3 unit() {
    Vec3 v;
    do v = gaussian();
    while (v.norm() < 1e-3);
    return v.normalized();
  }
  // Unequal masses, radii and inertia factors k (never 2/5 by construction of the draw), and an
  // approaching contact velocity whose ratio |v_ct|/|n.v_c| is log-uniform in [1e-3, 1e3] (from
  // nearly head-on to grazing), with occasionally v_ct = 0 exactly.
  ContactPair pair(bool identical = false, double k_fixed = 0) {
    ContactPair p;
    p.mass_i = log_uniform(0.1, 10);
    p.mass_j = identical ? p.mass_i : log_uniform(0.1, 10);
    p.radius_i = log_uniform(0.2, 5);
    p.radius_j = identical ? p.radius_i : log_uniform(0.2, 5);
    const double ki = k_fixed > 0 ? k_fixed : uniform(0.05, 0.66);
    const double kj = identical ? ki : uniform(0.05, 0.66);
    p.inertia_i = ki * p.mass_i * p.radius_i * p.radius_i;
    p.inertia_j = kj * p.mass_j * p.radius_j * p.radius_j;
    p.normal = unit();
    p.velocity_j = gaussian() / std::sqrt(p.mass_j);
    p.spin_i = gaussian() / std::sqrt(p.inertia_i);
    p.spin_j = gaussian() / std::sqrt(p.inertia_j);
    const double u = -log_uniform(0.1, 10);
    Vec3 t = unit();
    t = (t - t.dot(p.normal) * p.normal).normalized();
    const double ratio = uniform(0, 1) < 0.02 ? 0.0 : log_uniform(1e-3, 1e3);
    const Vec3 vc = u * p.normal + ratio * std::abs(u) * t;
    p.velocity_i = vc + p.velocity_j + (p.radius_i * p.spin_i + p.radius_j * p.spin_j).cross(p.normal);
    return p;
  }
  Vec3 position() { return Vec3(uniform(-10, 10), uniform(-10, 10), uniform(-10, 10)); }
};

// Literal transcription (C++ of the Python) of the thesis's appendix A.1.3 "collision_rough", for
// m = 1 and equal radii as the thesis had it. Only the "mu = 0.5" line is replaced by a parameter,
// and gamma_0 = 0.8 pi by a parameter.
PostCollision thesis_code_transcription(const ContactPair& p, double mu, double gamma0) {
  const double mi = p.mass_i, mj = p.mass_j;
  const Vec3 v_cm = (mi * p.velocity_i + mj * p.velocity_j) / (mi + mj);
  Vec3 v1 = p.velocity_i - v_cm;
  Vec3 v2 = p.velocity_j - v_cm;
  const double sigma = p.radius_i + p.radius_j;
  const Vec3 normal = p.normal;
  const Vec3 v_imp = v1 - v2 - sigma / 2 * (p.spin_i + p.spin_j).cross(normal);
  const Vec3 v_imp_normal = normal * v_imp.dot(normal);
  const Vec3 v_imp_tangential = v_imp - v_imp_normal;
  const double gamma_1 = std::acos(normal.dot(v_imp) / (normal.norm() * v_imp.norm()));
  const double gamma = std::min(gamma_1, gamma0);
  const double epsilon_t = -1 - mu * 2 * 1. / std::tan(gamma) * 7. / 5;
  const double m_ij = mi * mj / (mi + mj);
  const Vec3 delta_p = -2 * m_ij * v_imp_normal - m_ij * 2. / 7 * (1 + epsilon_t) * v_imp_tangential;
  v1 += delta_p;  // m1 = 1 !!!
  v2 -= delta_p;  // m2 = 1 !!!
  const Vec3 cross_product = normal.cross(delta_p);
  PostCollision out;
  out.spin_i = p.spin_i - sigma / (4. / 5 * p.radius_i * p.radius_i) * cross_product;
  out.spin_j = p.spin_j - sigma / (4. / 5 * p.radius_j * p.radius_j) * cross_product;
  out.velocity_i = v1 + v_cm;
  out.velocity_j = v2 + v_cm;
  return out;
}

double angle_n_vc(const ContactPair& p) {
  const Vec3 vc = oracle_vc(p.normal, p.velocity_i, p.velocity_j, p.spin_i, p.spin_j, p.radius_i,
                            p.radius_j);
  const double u = p.normal.dot(vc);
  return std::atan2((vc - u * p.normal).norm(), u);  // well conditioned also near 0 and pi
}

template <class F>
void require_throws_naming(F&& f, const std::string& word) {
  bool thrown = false;
  try {
    f();
  } catch (const std::invalid_argument& e) {
    thrown = true;
    INFO(e.what());
    REQUIRE(std::string(e.what()).find(word) != std::string::npos);
  }
  REQUIRE(thrown);
}

}  // namespace

// =============================================================================================

TEST_CASE("collision rules: helpers and apply_impulse on a hand-worked collision") {
  // Two identical smooth spheres, head-on along x: elastic collision exchanges the velocities.
  ContactPair p{Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(2, 0, 0), Vec3(0, 0, 3), Vec3(1, 0, 0),
                2.0, 2.0, 0.5, 0.5, 0.1, 0.1};
  REQUIRE(reduced_mass(p) == 1.0);
  // 1/m_t = 1/2 + 1/2 + 0.25/0.1 + 0.25/0.1 = 6
  REQUIRE(tangential_mass(p) == Approx(1.0 / 6.0).epsilon(1e-15));
  // v_c = (-3,0,0) - (0.5 (0,0,3) + 0.5 (1,0,0)) x (1,0,0) = (-3,0,0) - (0,1.5,0)
  const Vec3 vc = contact_velocity(p);
  REQUIRE((vc - Vec3(-3, -1.5, 0)).norm() <= 1e-15);
  const Vec3 dp = collision_impulse(SmoothRule{1.0}, p);
  REQUIRE((dp - Vec3(6, 0, 0)).norm() <= 1e-15);
  const PostCollision a = apply_impulse(p, dp);
  REQUIRE((a.velocity_i - Vec3(2, 0, 0)).norm() <= 1e-15);
  REQUIRE((a.velocity_j - Vec3(-1, 0, 0)).norm() <= 1e-15);
  // A tangential impulse along y: w_i' = w_i - (a_i/I_i) n x dp, same sign for j.
  const PostCollision b = apply_impulse(p, Vec3(0, 1, 0));
  REQUIRE((b.spin_i - (Vec3(0, 0, 3) - 5.0 * Vec3(0, 0, 1))).norm() <= 1e-15);
  REQUIRE((b.spin_j - (Vec3(1, 0, 0) - 5.0 * Vec3(0, 0, 1))).norm() <= 1e-15);
  REQUIRE((b.velocity_i - Vec3(-1, 0.5, 0)).norm() <= 1e-15);
  REQUIRE((b.velocity_j - Vec3(2, -0.5, 0)).norm() <= 1e-15);
}

TEST_CASE("collision rules: smooth rule over random collisions (beta = -1, spins unchanged)") {
  Sampler rng(101);
  for (int it = 0; it < n_random; ++it) {
    const ContactPair p = rng.pair();
    const double en = it % 4 == 0 ? 1.0 : rng.uniform(0, 1);
    const CollisionRule rule = SmoothRule{en};
    const Vec3 dp = collision_impulse(rule, p);
    const Checked c = evaluate(p, dp, rng.position());
    check_conservation(c);
    check_outcome(c, en, -1.0);
    check_spins_unchanged(c, dp);
    if (en == 1.0) REQUIRE(std::abs(c.E_after - c.E) <= tol * c.E);
  }
}

TEST_CASE("collision rules: walton rule over random collisions, sliding and sticking") {
  Sampler rng(202);
  int sliding = 0, sticking = 0, smooth = 0;
  for (int it = 0; it < n_random; ++it) {
    const ContactPair p = rng.pair();
    const int kind = it % 10;
    const double en = kind == 0 ? 1.0 : kind == 1 ? 0.0 : rng.uniform(0, 1);
    const double mu = kind == 2 ? infinity : kind == 3 ? 0.0 : rng.log_uniform(0.01, 3);
    const double b0 = kind == 4 ? -1.0 : kind == 5 ? 1.0 : rng.uniform(-1, 1);
    const WaltonRule w{en, mu, b0};
    REQUIRE_NOTHROW(validate(w));
    const Vec3 dp = collision_impulse(CollisionRule{w}, p);
    const Checked c = evaluate(p, dp, rng.position());
    // beta from physics.md sec. 3, computed here.
    const double mij = oracle_mij(p), mt = oracle_mt(p);
    double beta = b0;
    if (c.s > 0 && !std::isinf(mu)) {
      const double beta_c = -1 + mu * (1 + en) * (mij / mt) * std::abs(c.u) / c.s;
      if (beta_c < b0) {
        beta = beta_c;
        ++sliding;
      } else {
        ++sticking;
      }
    } else {
      ++sticking;
    }
    if (b0 == -1.0 || mu == 0.0) ++smooth;
    check_conservation(c);
    check_outcome(c, en, beta);
    if (b0 == -1.0 || mu == 0.0) check_spins_unchanged(c, dp);
    // Dissipative or elastic, never an energy gain (a tolerance for rounding).
    REQUIRE(c.E_after - c.E <= tol * c.E);
  }
  INFO("sliding " << sliding << ", sticking " << sticking);
  REQUIRE(sliding > n_random / 10);
  REQUIRE(sticking > n_random / 10);
  REQUIRE(smooth > n_random / 20);
}

TEST_CASE("collision rules: walton constant beta and perfectly rough elastic limit") {
  Sampler rng(303);
  for (int it = 0; it < n_random; ++it) {
    const ContactPair p = rng.pair();
    // Constant beta (mu = infinity).
    const double b0 = rng.uniform(-1, 1), en = rng.uniform(0, 1);
    {
      const Vec3 dp = collision_impulse(WaltonRule{en, infinity, b0}, p);
      const Checked c = evaluate(p, dp, rng.position());
      check_conservation(c);
      check_outcome(c, en, b0);
    }
    // Perfectly rough, elastic (the default WaltonRule): v_c' = -v_c, energy conserved.
    {
      const Vec3 dp = collision_impulse(CollisionRule{WaltonRule{}}, p);
      const Checked c = evaluate(p, dp, rng.position());
      check_conservation(c);
      check_outcome(c, 1.0, 1.0);
      const Vec3 vc = oracle_vc(p.normal, p.velocity_i, p.velocity_j, p.spin_i, p.spin_j,
                                p.radius_i, p.radius_j);
      const Vec3 vc2 = oracle_vc(p.normal, c.after.velocity_i, c.after.velocity_j, c.after.spin_i,
                                 c.after.spin_j, p.radius_i, p.radius_j);
      REQUIRE((vc2 + vc).norm() <= tol * c.vel_scale);
      REQUIRE(std::abs(c.E_after - c.E) <= tol * c.E);
    }
  }
  REQUIRE(conserves_energy(WaltonRule{}));
}

TEST_CASE("collision rules: coulomb rule matches the angle form -1 - (7/2) mu (1+e_n) cot(gamma)") {
  Sampler rng(404);
  int sliding = 0;
  for (int it = 0; it < n_random; ++it) {
    // Identical solid spheres of arbitrary mass and radius.
    const ContactPair p = rng.pair(true, 0.4);
    const double mu = rng.log_uniform(0.01, 2), en = rng.uniform(0, 1);
    const WaltonRule w = coulomb_rule(mu, en);
    REQUIRE(w.friction == mu);
    REQUIRE(w.normal_restitution == en);
    REQUIRE(w.max_tangential_restitution == 1.0);
    const double gamma = angle_n_vc(p);
    const double beta_angle = -1 - 3.5 * mu * (1 + en) / std::tan(gamma);
    REQUIRE(coulomb_beta_angle_form(mu, en, gamma) ==
            Approx(beta_angle).epsilon(1e-13).margin(1e-13));
    const Vec3 dp = collision_impulse(w, p);
    const Checked c = evaluate(p, dp, rng.position());
    if (c.s == 0) continue;
    const double beta = std::min(1.0, beta_angle);
    if (beta < 1.0) ++sliding;
    check_conservation(c);
    REQUIRE((c.vct_after + beta * c.vct).norm() <= tol * c.vel_scale);
    REQUIRE(c.E_after - c.E <= tol * c.E);  // the correct Coulomb rule never gains energy
  }
  REQUIRE(sliding > n_random / 10);
}

TEST_CASE("collision rules: thesis rule equals a transcription of the thesis code (unit spheres)") {
  Sampler rng(505);
  int nan_in_thesis_code = 0;
  for (int it = 0; it < n_random; ++it) {
    ContactPair p = rng.pair();
    // The thesis's standard particle: m = 1, a = 1, solid sphere.
    p.mass_i = p.mass_j = 1.0;
    p.radius_i = p.radius_j = 1.0;
    p.inertia_i = p.inertia_j = 0.4;
    const double mu = it % 5 == 0 ? 0.0 : rng.uniform(0, 0.5);
    const double gamma0 = it % 2 == 0 ? 0.8 * pi : 0.9 * pi;
    const ThesisCoulombRule rule{mu, gamma0};
    REQUIRE_NOTHROW(validate(rule));
    const Vec3 dp = collision_impulse(CollisionRule{rule}, p);
    const Checked c = evaluate(p, dp, rng.position());
    const PostCollision ref = thesis_code_transcription(p, mu, gamma0);
    if (!ref.velocity_i.allFinite()) {
      // The thesis code takes arccos of a cosine that rounding can push below -1 (exactly central
      // collisions): NaN there. Our rule must stay finite.
      ++nan_in_thesis_code;
      REQUIRE(c.after.velocity_i.allFinite());
      REQUIRE(c.after.spin_i.allFinite());
      continue;
    }
    REQUIRE((c.after.velocity_i - ref.velocity_i).norm() <= tol * c.vel_scale);
    REQUIRE((c.after.velocity_j - ref.velocity_j).norm() <= tol * c.vel_scale);
    REQUIRE(p.radius_i * (c.after.spin_i - ref.spin_i).norm() <= tol * c.vel_scale);
    REQUIRE(p.radius_j * (c.after.spin_j - ref.spin_j).norm() <= tol * c.vel_scale);
    // The thesis formula beta = -1 - (7/5) mu (1 + e_n) cot(min(gamma, gamma_0)), e_n = 1.
    if (c.s > 0) {
      const double beta = -1 - 1.4 * mu * 2 * (1 / std::tan(std::min(angle_n_vc(p), gamma0)));
      check_outcome(c, 1.0, beta);
    }
    check_conservation(c);
  }
  INFO("thesis code NaN (central collisions): " << nan_in_thesis_code);
  REQUIRE(nan_in_thesis_code < n_random / 20);
}

TEST_CASE("collision rules: thesis rule with unequal pairs conserves momenta, closed-form dE") {
  Sampler rng(606);
  for (int it = 0; it < n_random; ++it) {
    const ContactPair p = rng.pair();
    const double mu = rng.uniform(0, 1);
    const double gamma0 = rng.uniform(0.51 * pi, pi);
    const Vec3 dp = collision_impulse(ThesisCoulombRule{mu, gamma0}, p);
    const Checked c = evaluate(p, dp, rng.position());
    check_conservation(c);
    // Documented mapping: beta_eff = -1 + (2/7)(m_ij/m_t)(1 + eps_t), eps_t the thesis's formula.
    double beta = -1.0;
    if (c.s > 0) {
      const double gamma = std::min(angle_n_vc(p), gamma0);
      const double cot = gamma == gamma0 ? 1 / std::tan(gamma0) : c.u / c.s;
      const double one_plus_eps = -1.4 * mu * 2 * cot;
      beta = -1 + (2.0 / 7.0) * (oracle_mij(p) / oracle_mt(p)) * one_plus_eps;
    }
    // gamma_0 near pi makes |cot| and beta large: the scale of the tangential terms is |beta| s.
    REQUIRE(std::abs(c.u_after + c.u) <= tol * c.vel_scale);
    REQUIRE((c.vct_after + beta * c.vct).norm() <= tol * (c.vel_scale + std::abs(beta) * c.s));
    const double dE = -0.5 * oracle_mt(p) * (1 - beta * beta) * c.s * c.s;  // e_n = 1
    REQUIRE(std::abs((c.E_after - c.E) - dE) <= tol * (c.E + c.E_after));
  }
}

TEST_CASE("collision rules: with 7/2 the 0.8 pi cut-off lets beta exceed +1 for mu > 0.208") {
  // Correct Coulomb factor for identical solid spheres: m_ij/m_t = (1 + k)/k = 7/2.
  const double gamma0 = 0.8 * pi;
  const auto beta_72 = [&](double mu, double gamma) {
    return -1 - 3.5 * mu * 2 * (1 / std::tan(std::min(gamma, gamma0)));  // e_n = 1
  };
  const double mu_star = 2 / (7 * std::abs(1 / std::tan(gamma0)));  // beta(gamma_0) = +1
  REQUIRE(mu_star > 0.2075);
  REQUIRE(mu_star < 0.2080);
  // beta is maximal at the cut-off, for every gamma >= gamma_0 (near-central collisions).
  REQUIRE(beta_72(0.205, gamma0) < 1.0);
  REQUIRE(beta_72(0.209, gamma0) > 1.0);
  REQUIRE(beta_72(0.25, 0.95 * pi) > 1.0);
  REQUIRE(coulomb_beta_angle_form(0.209, 1.0, gamma0) == Approx(beta_72(0.209, gamma0)));
  // beta > 1 is an energy gain: apply (3.4) with that beta to near-central collisions.
  Sampler rng(707);
  int gains = 0;
  for (int it = 0; it < 2000; ++it) {
    const ContactPair p = rng.pair(true, 0.4);
    const double gamma = angle_n_vc(p);
    if (gamma <= gamma0) continue;
    const double beta = beta_72(0.25, gamma);
    REQUIRE(beta > 1.0);
    const Vec3 vc = contact_velocity(p);
    const Vec3 vcn = p.normal.dot(vc) * p.normal;
    const Vec3 dp = -2 * oracle_mij(p) * vcn - oracle_mt(p) * (1 + beta) * (vc - vcn);
    const Checked c = evaluate(p, dp, rng.position());
    if (c.s > 1e-3 * std::abs(c.u)) {  // a gain well above the rounding of E
      REQUIRE(c.E_after > c.E);
      ++gains;
    }
  }
  REQUIRE(gains > 100);
  // The thesis's own 7/5 stays <= 1 up to mu = 0.519 at 0.8 pi (its runs used mu <= 0.5), beyond
  // which ThesisCoulombRule itself gains energy in near-central collisions.
  const double mu_star_thesis = 1 / (1.4 * std::abs(1 / std::tan(gamma0)));
  REQUIRE(mu_star_thesis > 0.5);
  REQUIRE(mu_star_thesis < 0.52);
  int thesis_gains = 0;
  for (int it = 0; it < 2000; ++it) {
    ContactPair p = rng.pair();
    p.mass_i = p.mass_j = 1.0;
    p.radius_i = p.radius_j = 1.0;
    p.inertia_i = p.inertia_j = 0.4;
    if (angle_n_vc(p) <= gamma0) continue;
    const double mu = 0.6;
    const Checked c = evaluate(p, collision_impulse(ThesisCoulombRule{mu}, p), rng.position());
    if (c.s > 1e-3 * std::abs(c.u)) {
      REQUIRE(c.E_after > c.E);
      ++thesis_gains;
    }
  }
  REQUIRE(thesis_gains > 100);
}

TEST_CASE("collision rules: energy-conserving rule conserves energy for admissible angles") {
  Sampler rng(808);
  int with_tangential = 0;
  for (int it = 0; it < n_random; ++it) {
    const ContactPair p = rng.pair();
    const double mij = oracle_mij(p), mt = oracle_mt(p);
    const double bound = std::atan(std::sqrt(mt / mij));
    REQUIRE(max_impulse_angle(p) == Approx(bound).epsilon(1e-14));
    const double g = it % 8 == 0 ? 0.0 : rng.uniform(0, 1) * bound;
    const EnergyConservingRule rule{g};
    REQUIRE_NOTHROW(validate(rule, p));
    const Vec3 dp = collision_impulse(CollisionRule{rule}, p);
    const Checked c = evaluate(p, dp, rng.position());
    check_conservation(c);
    REQUIRE(std::abs(c.E_after - c.E) <= tol * c.E);
    REQUIRE(c.u_after > 0);
    // Independent impulse: e = cos g n + sin g t, t = -v_ct/|v_ct|, and P from energy conservation.
    // (For |v_ct| at the rounding level of |v_c| t is undefined; conservation was checked above.)
    const Vec3 vc = oracle_vc(p.normal, p.velocity_i, p.velocity_j, p.spin_i, p.spin_j,
                              p.radius_i, p.radius_j);
    if (c.s > 1e-12 * vc.norm()) {
      const Vec3 e = std::cos(g) * p.normal - std::sin(g) * c.vct / c.s;
      const double P = -2 * e.dot(vc) /
                       (std::cos(g) * std::cos(g) / mij + std::sin(g) * std::sin(g) / mt);
      // t = -v_ct/|v_ct| is known only to eps vel_scale/|v_ct| (v_ct is a difference of velocities
      // of size vel_scale): that is the condition number of the impulse direction.
      REQUIRE((dp - P * e).norm() <= tol * std::abs(P) * (1 + c.vel_scale / c.s));
      // v_ct' stays parallel to v_ct: (3.5) holds with the effective e_n and beta and gives 0.
      const double beta = -c.vct_after.dot(c.vct) / (c.s * c.s);
      const double en = -c.u_after / c.u;
      REQUIRE((c.vct_after + beta * c.vct).norm() <= tol * c.vel_scale);
      const double dE = -0.5 * mij * (1 - en * en) * c.u * c.u - 0.5 * mt * (1 - beta * beta) * c.s * c.s;
      REQUIRE(std::abs(dE) <= 1e-11 * c.E);
      if (g > 0) ++with_tangential;
    }
  }
  REQUIRE(with_tangential > n_random / 2);
}

TEST_CASE("collision rules: energy-conserving rule never leaves a pair approaching") {
  // Angles beyond the pair's bound (and up to pi/2): the guard must fall back to g' = 0.
  Sampler rng(909);
  for (int it = 0; it < n_random; ++it) {
    const ContactPair p = rng.pair();
    const double g = rng.uniform(0, 0.5 * pi);
    const Vec3 dp = collision_impulse(EnergyConservingRule{g}, p);
    const Checked c = evaluate(p, dp, rng.position());
    check_conservation(c);
    REQUIRE(c.u_after > 0);
    REQUIRE(std::abs(c.E_after - c.E) <= tol * c.E);
  }
  // The bound is tight: just above it a nearly central collision would leave the pair approaching
  // (computed here from the unguarded formula), and the rule returns the smooth elastic impulse;
  // just below it the angled impulse is used and separates the pair.
  for (int it = 0; it < 200; ++it) {
    ContactPair p = rng.pair();
    const Vec3 vc = contact_velocity(p);
    const double u = p.normal.dot(vc);
    Vec3 t = (vc - u * p.normal);
    if (t.norm() == 0) continue;
    t.normalize();
    p.velocity_i += (1e-9 * std::abs(u) * t) - (vc - u * p.normal);  // |v_ct| = 1e-9 |u|
    const double mij = oracle_mij(p), mt = oracle_mt(p);
    const double bound = std::atan(std::sqrt(mt / mij));
    const Vec3 smooth = collision_impulse(SmoothRule{1.0}, p);
    {
      const double g = bound * (1 + 1e-5);
      const Vec3 vc2 = contact_velocity(p);
      const double s = (vc2 - vc2.dot(p.normal) * p.normal).norm();
      const double D = std::cos(g) * std::cos(g) + mij / mt * std::sin(g) * std::sin(g);
      const double un_unguarded =
          (u * (mij / mt * std::sin(g) * std::sin(g) - std::cos(g) * std::cos(g)) +
           2 * s * std::sin(g) * std::cos(g)) / D;
      REQUIRE(un_unguarded < 0);
      const Vec3 dp = collision_impulse(EnergyConservingRule{g}, p);
      REQUIRE((dp - smooth).norm() <= tol * smooth.norm());
      require_throws_naming([&] { validate(EnergyConservingRule{g}, p); }, "impulse_angle");
    }
    {
      const double g = bound * (1 - 1e-5);
      const Vec3 dp = collision_impulse(EnergyConservingRule{g}, p);
      const Checked c = evaluate(p, dp, rng.position());
      REQUIRE(c.u_after > 0);
      REQUIRE((dp - smooth).norm() > 0.1 * smooth.norm());  // angled, not the fallback
      REQUIRE_NOTHROW(validate(EnergyConservingRule{g}, p));
    }
  }
}

TEST_CASE("collision rules: energy-conserving rule reduces to the identical-sphere P formula") {
  Sampler rng(1001);
  for (int it = 0; it < n_random; ++it) {
    const double k = rng.uniform(0.05, 0.66);
    const ContactPair p = rng.pair(true, k);
    const double mij = 0.5 * p.mass_i;
    const double bound = std::atan(std::sqrt(k / (1 + k)));
    REQUIRE(max_impulse_angle(p) == Approx(bound).epsilon(1e-13));
    const double g = rng.uniform(0, 1) * bound;
    const Vec3 dp = collision_impulse(EnergyConservingRule{g}, p);
    const Vec3 vc = oracle_vc(p.normal, p.velocity_i, p.velocity_j, p.spin_i, p.spin_j, p.radius_i,
                              p.radius_j);
    const Vec3 vct = vc - p.normal.dot(vc) * p.normal;
    if (vct.norm() <= 1e-12 * vc.norm()) continue;  // t undefined
    const Vec3 e = std::cos(g) * p.normal - std::sin(g) * vct.normalized();
    const double P = -2 * mij * e.dot(vc) / (1 + std::sin(g) * std::sin(g) / k);
    // Condition number of the direction t = -v_ct/|v_ct|, as in the previous test case.
    const double cond = 1 + (p.velocity_i.norm() + p.velocity_j.norm() +
                             p.radius_i * (p.spin_i.norm() + p.spin_j.norm())) / vct.norm();
    REQUIRE(std::abs(dp.dot(e) - P) <= tol * std::abs(P) * cond);
    REQUIRE((dp - dp.dot(e) * e).norm() <= tol * std::abs(P) * cond);
  }
  // Exactly central collision (v_ct = 0): t is undefined, the rule falls back to g' = 0.
  {
    ContactPair central{Vec3(0, 0, 1), Vec3(0.3, -0.2, -1.5), Vec3(0.3, -0.2, 0.5), Vec3(0, 0, 2),
                        Vec3(0, 0, -1), 1.3, 0.7, 0.9, 1.4, 0.3, 0.5};
    const Vec3 dp = collision_impulse(EnergyConservingRule{0.3}, central);
    const double mij = 1.3 * 0.7 / 2.0;
    REQUIRE((dp - Vec3(0, 0, 4 * mij)).norm() <= tol * 4 * mij);
  }
  // g' = 0 is the smooth elastic collision.
  for (int it = 0; it < 1000; ++it) {
    const ContactPair p = rng.pair();
    const Vec3 a = collision_impulse(EnergyConservingRule{0.0}, p);
    const Vec3 b = collision_impulse(SmoothRule{1.0}, p);
    REQUIRE((a - b).norm() <= tol * b.norm());
  }
  // Admissible ranges: identical solid spheres arctan(sqrt(2/7)); any physical pair < arctan(sqrt(2/5)).
  ContactPair solid = rng.pair(true, 0.4);
  REQUIRE(max_impulse_angle(solid) == Approx(std::atan(std::sqrt(2.0 / 7.0))).epsilon(1e-14));
  ContactPair shells = rng.pair(true, 2.0 / 3.0);
  REQUIRE(max_impulse_angle(shells) == Approx(std::atan(std::sqrt(0.4))).epsilon(1e-14));
  REQUIRE_NOTHROW(validate(EnergyConservingRule{0.49}, solid));
  require_throws_naming([&] { validate(EnergyConservingRule{0.50}, solid); }, "impulse_angle");
}

TEST_CASE("collision rules: validate rejects out-of-range parameters with a clear message") {
  require_throws_naming([] { validate(SmoothRule{-0.1}); }, "normal_restitution");
  require_throws_naming([] { validate(SmoothRule{1.1}); }, "[0, 1]");
  require_throws_naming([] { validate(SmoothRule{std::nan("")}); }, "normal_restitution");
  require_throws_naming([] { validate(WaltonRule{1.5, 0.3, 0.0}); }, "normal_restitution");
  require_throws_naming([] { validate(WaltonRule{-1e-9, 0.3, 0.0}); }, "normal_restitution");
  require_throws_naming([] { validate(WaltonRule{0.9, -0.1, 0.0}); }, "friction");
  require_throws_naming([] { validate(WaltonRule{0.9, std::nan(""), 0.0}); }, "friction");
  require_throws_naming([] { validate(WaltonRule{0.9, 0.3, -1.01}); }, "max_tangential_restitution");
  require_throws_naming([] { validate(WaltonRule{0.9, 0.3, 1.01}); }, "[-1, 1]");
  require_throws_naming([] { validate(coulomb_rule(-0.2, 1.0)); }, "friction");
  require_throws_naming([] { validate(ThesisCoulombRule{-0.1}); }, "friction");
  require_throws_naming([] { validate(ThesisCoulombRule{infinity}); }, "friction");
  require_throws_naming([] { validate(ThesisCoulombRule{0.3, 0.5 * pi}); }, "cutoff_angle");
  require_throws_naming([] { validate(ThesisCoulombRule{0.3, 3.2}); }, "(pi/2, pi]");
  require_throws_naming([] { validate(EnergyConservingRule{-0.01}); }, "impulse_angle");
  require_throws_naming([] { validate(EnergyConservingRule{0.57}); }, "impulse_angle");
  require_throws_naming([] { validate(EnergyConservingRule{0.5 * pi}); }, "impulse_angle");
  require_throws_naming([] { validate(EnergyConservingRule{std::nan("")}); }, "impulse_angle");
  REQUIRE_NOTHROW(validate(SmoothRule{0.0}));
  REQUIRE_NOTHROW(validate(SmoothRule{1.0}));
  REQUIRE_NOTHROW(validate(WaltonRule{0.0, 0.0, -1.0}));
  REQUIRE_NOTHROW(validate(WaltonRule{1.0, infinity, 1.0}));
  REQUIRE_NOTHROW(validate(ThesisCoulombRule{0.5}));
  REQUIRE_NOTHROW(validate(ThesisCoulombRule{0.5, pi}));
  REQUIRE_NOTHROW(validate(EnergyConservingRule{0.0}));
  REQUIRE_NOTHROW(validate(EnergyConservingRule{0.56}));
  ContactPair bad{Vec3(1, 0, 0), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                  1.0, -1.0, 1.0, 1.0, 0.4, 0.4};
  require_throws_naming([&] { validate(SmoothRule{1.0}, bad); }, "mass_j");
}

TEST_CASE("collision rules: names, spin and energy flags, elastic limit") {
  REQUIRE(rule_name(SmoothRule{}) == "smooth");
  REQUIRE(rule_name(WaltonRule{}) == "walton");
  REQUIRE(rule_name(ThesisCoulombRule{0.3}) == "thesis-coulomb-reproduction-only");
  REQUIRE(rule_name(EnergyConservingRule{0.1}) == "energy-conserving");

  REQUIRE_FALSE(changes_spins(SmoothRule{0.5}));
  REQUIRE(changes_spins(WaltonRule{}));
  REQUIRE_FALSE(changes_spins(WaltonRule{0.9, 0.5, -1.0}));
  REQUIRE_FALSE(changes_spins(WaltonRule{0.9, 0.0, 0.5}));
  REQUIRE(changes_spins(ThesisCoulombRule{0.3}));
  REQUIRE_FALSE(changes_spins(ThesisCoulombRule{0.0}));
  REQUIRE(changes_spins(EnergyConservingRule{0.2}));
  REQUIRE_FALSE(changes_spins(EnergyConservingRule{0.0}));

  REQUIRE(conserves_energy(SmoothRule{1.0}));
  REQUIRE_FALSE(conserves_energy(SmoothRule{0.9}));
  REQUIRE(conserves_energy(WaltonRule{1.0, infinity, 1.0}));
  REQUIRE(conserves_energy(WaltonRule{1.0, infinity, -1.0}));
  REQUIRE(conserves_energy(WaltonRule{1.0, 0.0, 0.3}));
  REQUIRE_FALSE(conserves_energy(WaltonRule{1.0, infinity, 0.3}));
  REQUIRE_FALSE(conserves_energy(WaltonRule{1.0, 0.5, 1.0}));  // sliding dissipates
  REQUIRE_FALSE(conserves_energy(WaltonRule{0.9, infinity, 1.0}));
  REQUIRE_FALSE(conserves_energy(ThesisCoulombRule{0.3}));
  REQUIRE(conserves_energy(ThesisCoulombRule{0.0}));
  REQUIRE(conserves_energy(EnergyConservingRule{0.3}));

  const CollisionRule tc = elastic_limit();
  REQUIRE(std::holds_alternative<SmoothRule>(tc));
  REQUIRE(std::get<SmoothRule>(tc).normal_restitution == 1.0);
  REQUIRE_FALSE(changes_spins(tc));
  REQUIRE(conserves_energy(tc));
}
