#include "core/collision_rule_table.hpp"

#include <cmath>

#include "base/number_text.hpp"

namespace edbd {

namespace {

using P = CollisionRuleParameters;

// coulomb and thesis-coulomb: the Coulomb law needs a finite mu.
std::string finite_friction(const P& p, const char* rule) {
  if (std::isfinite(p.friction)) return "";
  return std::string("friction: mu = .inf is not allowed with dynamics.rule = ") + rule +
         " (mu must be finite; use constant-beta for mu = inf)";
}

// thesis-coulomb: its eps_t = -1 - (7/5) mu (1 + e_n) cot(gamma) with gamma <= gamma_0 exceeds +1
// (an energy gain) in grazing collisions once mu > 1/((7/5) |cot gamma_0|) (0.519 at 0.8 pi;
// collision_rules.hpp ThesisCoulombRule): refused like the other rules' impossible values.
std::string thesis_energy_gain(const P& p) {
  const std::string finite = finite_friction(p, "thesis-coulomb");
  if (!finite.empty()) return finite;
  const double limit = 1.0 / (1.4 * std::abs(std::cos(p.thesis_cutoff_angle) / std::sin(p.thesis_cutoff_angle)));
  if (!(p.friction > limit)) return "";
  return "friction: mu = " + format_real(p.friction) + " is above 1/((7/5) |cot gamma_0|) = " + format_real(limit) +
         " for gamma_0 = " + format_real(p.thesis_cutoff_angle) +
         ": the thesis-coulomb rule would gain energy in grazing collisions (eps_t > 1); use a smaller mu "
         "or dynamics.rule = coulomb";
}

}  // namespace

bool RuleDescription::reads(std::string_view key) const {
  for (const char* k : keys)
    if (key == k) return true;
  return false;
}

const std::vector<RuleParameterDescription>& rule_parameter_table() {
  static const std::vector<RuleParameterDescription> table = {
      {"normal_restitution", "e_n", "dimensionless", &P::normal_restitution, 0.0, 1.0, true, true, "",
       "Normal restitution coefficient (smooth, walton, coulomb, constant-beta)."},
      {"friction", "mu", "dimensionless", &P::friction, 0.0, infinity, true, true, "",
       "Coulomb friction coefficient (walton: .inf allowed; coulomb and thesis-coulomb: finite)."},
      {"max_tangential_restitution", "beta_0", "dimensionless", &P::max_tangential_restitution, -1.0, 1.0, true,
       true, "", "Maximal (sticking) tangential restitution (walton, coulomb)."},
      {"tangential_restitution", "beta", "dimensionless", &P::tangential_restitution, -1.0, 1.0, true, true, "",
       "Constant tangential restitution of constant-beta (-1 smooth, +1 perfectly rough)."},
      // No angle at or above arctan(sqrt(2/5)) is admissible for any physical sphere pair (see
      // EnergyConservingRule); the pair's own bound is checked when the rule is built.
      {"impulse_angle", "g'", "radians", &P::impulse_angle, 0.0, std::atan(std::sqrt(0.4)), true, false,
       "[0, arctan(sqrt(2/5)) = 0.5639); for the configured spheres below arctan(sqrt(m_t/m_ij))",
       "energy-conserving: angle of the impulse with the normal; below arctan(sqrt(m_t/m_ij)) "
       "(0.4909 for solid spheres); 0 = smooth elastic."},
      {"thesis_cutoff_angle", "gamma_0", "radians", &P::thesis_cutoff_angle, pi / 2, pi, false, true,
       "(pi/2, pi]",
       "thesis-coulomb: cut-off of the contact angle, default 0.8 pi (values may be written as "
       "'0.8 pi')."},
  };
  return table;
}

const std::vector<RuleDescription>& collision_rule_table() {
  static const std::vector<RuleDescription> table = {
      {"smooth", {"normal_restitution"},
       [](const P& p) -> CollisionRule { return SmoothRule{p.normal_restitution}; }, "e_n"},
      {"walton", {"normal_restitution", "friction", "max_tangential_restitution"},
       [](const P& p) -> CollisionRule {
         return WaltonRule{p.normal_restitution, p.friction, p.max_tangential_restitution};
       },
       "e_n, mu, beta_0"},
      {"coulomb", {"normal_restitution", "friction", "max_tangential_restitution"},
       [](const P& p) -> CollisionRule {
         return coulomb_rule(p.friction, p.normal_restitution, p.max_tangential_restitution);
       },
       "e_n, finite mu, beta_0", {}, [](const P& p) { return finite_friction(p, "coulomb"); }},
      {"constant-beta", {"normal_restitution", "tangential_restitution"},
       [](const P& p) -> CollisionRule {
         return WaltonRule{p.normal_restitution, infinity, p.tangential_restitution};
       },
       "e_n, beta; mu = inf"},
      {"perfectly-rough", {},
       [](const P&) -> CollisionRule { return WaltonRule{1.0, infinity, 1.0}; },
       "e_n = 1, beta = +1"},
      {"thesis-coulomb", {"friction", "thesis_cutoff_angle"},
       [](const P& p) -> CollisionRule {
         return ThesisCoulombRule{p.friction, p.thesis_cutoff_angle};
       },
       "mu, gamma_0; REPRODUCTION ONLY: the thesis's wrong rule, e_n = 1",
       {{"normal_restitution", "e_n is fixed at 1"}},
       thesis_energy_gain},
      {"energy-conserving", {"impulse_angle"},
       [](const P& p) -> CollisionRule { return EnergyConservingRule{p.impulse_angle}; }, "g'"},
  };
  return table;
}

const RuleDescription* find_collision_rule(std::string_view name) {
  for (const RuleDescription& r : collision_rule_table())
    if (name == r.name) return &r;
  return nullptr;
}

}  // namespace edbd
