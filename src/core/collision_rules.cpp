// Collision rules of rough hard spheres (docs/physics.md sec. 3); see collision_rules.hpp for the
// physics of each rule and the equation numbers (3.1)-(3.5) used below.
#include "core/collision_rules.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace edbd {

namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

// Normal/tangential decomposition of the contact velocity (3.1).
struct ContactSplit {
  Vec3 vc;   // v_c
  double u;  // n.v_c (< 0 when approaching)
  Vec3 vct;  // v_ct
  double s;  // |v_ct|
};

inline ContactSplit split(const ContactPair& p) {
  ContactSplit c;
  c.vc = contact_velocity(p);
  c.u = p.normal.dot(c.vc);
  c.vct = c.vc - c.u * p.normal;
  // Second projection: after one, v_ct can keep a normal part of order eps |v_c|, which matters
  // when |v_ct| itself is that small (nearly central collisions) and v_ct/|v_ct| is used.
  c.vct -= p.normal.dot(c.vct) * p.normal;
  c.s = c.vct.norm();
  return c;
}

// Below this |v_ct|/|v_c| the direction of v_ct is rounding noise (each component of v_c - u n
// carries an error of a few eps |v_c|): the tangential direction is undefined.
constexpr double kDegenerateTangential = 8 * std::numeric_limits<double>::epsilon();

// Angle above which no EnergyConservingRule angle is admissible for any physical sphere pair:
// I <= (2/3) m a^2 gives m_ij/m_t >= 5/2, hence arctan(sqrt(2/5)).
const double kPhysicalImpulseAngleBound = std::atan(std::sqrt(0.4));

[[noreturn]] void fail(const std::string& rule, const std::string& parameter, const std::string& range,
                       double value) {
  std::ostringstream os;
  os.precision(17);
  os << rule << " collision rule: " << parameter << " must be in " << range << ", got " << value;
  throw std::invalid_argument(os.str());
}

}  // namespace

double coulomb_beta_angle_form(double friction, double normal_restitution, double gamma,
                               double inertia_factor) {
  const double k = inertia_factor;
  return -1.0 - ((1.0 + k) / k) * friction * (1.0 + normal_restitution) / std::tan(gamma);
}

double max_impulse_angle(const ContactPair& pair) {
  return std::atan(std::sqrt(tangential_mass(pair) / reduced_mass(pair)));
}

// (3.4) with beta = -1. n.v_c = n.(v_i - v_j) exactly, since the spin term of (3.1) is normal to
// n; taken without it, so that rounding in (a w) x n cannot make smooth trajectories depend on spins.
Vec3 collision_impulse(const SmoothRule& rule, const ContactPair& pair) {
  const double u = pair.normal.dot(pair.velocity_i - pair.velocity_j);
  return (-reduced_mass(pair) * (1.0 + rule.normal_restitution) * u) * pair.normal;
}

// (3.4): dp = -m_ij (1 + e_n) v_cn - m_t (1 + beta) v_ct, beta = min(beta_0, beta_C).
// Decided without dividing by |v_ct|: sticking (beta = beta_0) iff
//   m_t (1 + beta_0) |v_ct| <= mu (1 + e_n) m_ij |n.v_c|   (the sticking impulse obeys Coulomb),
// otherwise sliding with |dp_t| = mu |dp_n| = mu (1 + e_n) m_ij |n.v_c| against v_ct.
Vec3 collision_impulse(const WaltonRule& rule, const ContactPair& pair) {
  const ContactSplit c = split(pair);
  const double mij = reduced_mass(pair);
  const double one_plus_en = 1.0 + rule.normal_restitution;
  Vec3 dp = (-mij * one_plus_en * c.u) * pair.normal;
  const double one_plus_b0 = 1.0 + rule.max_tangential_restitution;
  if (one_plus_b0 > 0.0 && rule.friction > 0.0 && c.s > 0.0) {
    const double mt = tangential_mass(pair);
    const double sticking = mt * one_plus_b0 * c.s;  // |dp_t| for beta = beta_0
    if (std::isinf(rule.friction)) {
      dp -= (mt * one_plus_b0) * c.vct;
    } else {
      const double coulomb = rule.friction * one_plus_en * mij * std::abs(c.u);  // mu |dp_n|
      if (sticking <= coulomb) {
        dp -= (mt * one_plus_b0) * c.vct;
      } else {
        dp -= (coulomb / c.s) * c.vct;
      }
    }
  }
  return dp;
}

// Thesis appendix A.1.3, mapped as documented in the header. REPRODUCTION ONLY.
Vec3 collision_impulse(const ThesisCoulombRule& rule, const ContactPair& pair) {
  const ContactSplit c = split(pair);
  const double mij = reduced_mass(pair);
  Vec3 dp = (-2.0 * mij * c.u) * pair.normal;  // -2 m_ij v_cn (e_n = 1)
  // v_ct = 0 (or at rounding level, where its direction is noise; this only matters for
  // gamma_0 = pi, where |dp_t| tends to 0.4 mu |dp_n| as v_ct -> 0): no tangential term.
  if (rule.friction > 0.0 && c.s > kDegenerateTangential * c.vc.norm()) {
    // gamma = min(gamma_1, gamma_0): gamma_1 > gamma_0  <=>  cos(gamma_1) < cos(gamma_0).
    const double vc_norm = c.vc.norm();
    const bool cut = c.u < std::cos(rule.cutoff_angle) * vc_norm;
    const double cot_gamma = cut ? 1.0 / std::tan(rule.cutoff_angle) : c.u / c.s;
    // eps_t = -1 - mu * 2 * cot(gamma) * 7/5; 1 + eps_t evaluated without the cancellation.
    const double one_plus_eps = -(rule.friction * 2.0 * cot_gamma * 7.0 / 5.0);
    dp -= (mij * 2.0 / 7.0 * one_plus_eps) * c.vct;
  }
  return dp;
}

// dp = P (cos g' n + sin g' t), t = -v_ct/|v_ct|, P = -2 m_ij (e.v_c)/(cos^2 g' + (m_ij/m_t) sin^2 g').
// e.v_c is evaluated as a dot product (not as cos g' n.v_c - sin g' |v_ct|) so that the energy balance
// holds to rounding even when |v_ct| is tiny.
Vec3 collision_impulse(const EnergyConservingRule& rule, const ContactPair& pair) {
  const ContactSplit c = split(pair);
  const double mij = reduced_mass(pair);
  const Vec3 smooth_elastic = (-2.0 * mij * c.u) * pair.normal;  // g' = 0
  const double g = rule.impulse_angle;
  // Degenerate geometry: t undefined (v_ct = 0 or at rounding level).
  if (g == 0.0 || !(c.s > kDegenerateTangential * c.vc.norm())) return smooth_elastic;
  const double cg = std::cos(g);
  const double sg = std::sin(g);
  const double mt = tangential_mass(pair);
  const Vec3 e = cg * pair.normal - (sg / c.s) * c.vct;
  const double denominator = cg * cg + (mij / mt) * sg * sg;
  const double P = -2.0 * mij * e.dot(c.vc) / denominator;
  const double un_after = c.u + P * cg / mij;  // n.v_c' from (3.3)
  if (!(un_after > 0.0)) return smooth_elastic;  // never leave the pair approaching
  return P * e;
}

Vec3 collision_impulse(const CollisionRule& rule, const ContactPair& pair) {
  return std::visit([&pair](const auto& r) { return collision_impulse(r, pair); }, rule);
}

bool changes_spins(const CollisionRule& rule) {
  return std::visit(
      Overloaded{[](const SmoothRule&) { return false; },
                 [](const WaltonRule& r) {
                   return r.max_tangential_restitution != -1.0 && r.friction != 0.0;
                 },
                 [](const ThesisCoulombRule& r) { return r.friction != 0.0; },
                 [](const EnergyConservingRule& r) { return r.impulse_angle != 0.0; }},
      rule);
}

bool conserves_energy(const CollisionRule& rule) {
  return std::visit(
      Overloaded{[](const SmoothRule& r) { return r.normal_restitution == 1.0; },
                 [](const WaltonRule& r) {
                   if (r.normal_restitution != 1.0) return false;
                   if (r.max_tangential_restitution == -1.0 || r.friction == 0.0) return true;
                   return r.max_tangential_restitution == 1.0 && std::isinf(r.friction);
                 },
                 [](const ThesisCoulombRule& r) { return r.friction == 0.0; },
                 [](const EnergyConservingRule&) { return true; }},
      rule);
}

void validate(const CollisionRule& rule) {
  const std::string name = rule_name(rule);
  const auto check_en = [&name](double en) {
    if (!(en >= 0.0 && en <= 1.0)) fail(name, "normal_restitution (e_n)", "[0, 1]", en);
  };
  std::visit(
      Overloaded{
          [&](const SmoothRule& r) { check_en(r.normal_restitution); },
          [&](const WaltonRule& r) {
            check_en(r.normal_restitution);
            if (!(r.friction >= 0.0)) fail(name, "friction (mu)", "[0, infinity]", r.friction);
            const double b0 = r.max_tangential_restitution;
            if (!(b0 >= -1.0 && b0 <= 1.0))
              fail(name, "max_tangential_restitution (beta_0)", "[-1, 1]", b0);
          },
          [&](const ThesisCoulombRule& r) {
            if (!(r.friction >= 0.0 && std::isfinite(r.friction)))
              fail(name, "friction (mu)", "[0, infinity) (finite)", r.friction);
            if (!(r.cutoff_angle > pi / 2 && r.cutoff_angle <= pi))
              fail(name, "cutoff_angle (gamma_0)", "(pi/2, pi]", r.cutoff_angle);
          },
          [&](const EnergyConservingRule& r) {
            if (!(r.impulse_angle >= 0.0 && r.impulse_angle < kPhysicalImpulseAngleBound))
              fail(name, "impulse_angle (g')",
                   "[0, arctan(sqrt(2/5)) = 0.5639) (no larger angle keeps any sphere pair "
                   "separating; the bound for a given pair is arctan(sqrt(m_t/m_ij)))",
                   r.impulse_angle);
          }},
      rule);
}

void validate(const CollisionRule& rule, const ContactPair& pair) {
  validate(rule);
  const std::string name = rule_name(rule);
  const auto positive = [&name](const char* parameter, double x) {
    if (!(x > 0.0 && std::isfinite(x))) fail(name, parameter, "(0, infinity)", x);
  };
  positive("pair mass_i", pair.mass_i);
  positive("pair mass_j", pair.mass_j);
  positive("pair radius_i", pair.radius_i);
  positive("pair radius_j", pair.radius_j);
  positive("pair inertia_i", pair.inertia_i);
  positive("pair inertia_j", pair.inertia_j);
  if (const auto* r = std::get_if<EnergyConservingRule>(&rule)) {
    const double bound = max_impulse_angle(pair);
    if (!(r->impulse_angle < bound)) {
      std::ostringstream range;
      range.precision(17);
      range << "[0, arctan(sqrt(m_t/m_ij)) = " << bound << ") for this pair";
      fail(name, "impulse_angle (g')", range.str(), r->impulse_angle);
    }
  }
}

std::string rule_name(const CollisionRule& rule) {
  return std::visit(Overloaded{[](const SmoothRule&) { return std::string("smooth"); },
                               [](const WaltonRule&) { return std::string("walton"); },
                               [](const ThesisCoulombRule&) {
                                 return std::string("thesis-coulomb-reproduction-only");
                               },
                               [](const EnergyConservingRule&) {
                                 return std::string("energy-conserving");
                               }},
                    rule);
}

}  // namespace edbd
