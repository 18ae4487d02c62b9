// Tests of the collision-rule table (core/collision_rule_table.hpp): every rule is built from
// exactly the parameters it lists, its defaults give a valid rule, and the descriptions agree
// with what the rules read.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/collision_rule_table.hpp"

using namespace edbd;

namespace {

// Identical solid spheres at contact with random velocities and spins; the ratio of tangential
// to normal contact velocity is log-uniform in [1e-3, 1e3], from head-on (sticking, beyond any
// cut-off angle) to grazing (sliding).
std::vector<ContactPair> sample_pairs(int n) {
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> log_ratio(std::log(1e-3), std::log(1e3));
  std::vector<ContactPair> pairs;
  for (int k = 0; k < n; ++k) {
    ContactPair p{Vec3(g(rng), g(rng), g(rng)).normalized(), Vec3::Zero(), Vec3(g(rng), g(rng), g(rng)),
                  Vec3(g(rng), g(rng), g(rng)), Vec3(g(rng), g(rng), g(rng)), 1.0, 1.0, 1.0, 1.0, 0.4, 0.4};
    Vec3 t = Vec3(g(rng), g(rng), g(rng));
    t = (t - t.dot(p.normal) * p.normal).normalized();
    const Vec3 vc = -p.normal + std::exp(log_ratio(rng)) * t;  // n.v_c = -1: approaching
    p.velocity_i = vc + p.velocity_j + (p.radius_i * p.spin_i + p.radius_j * p.spin_j).cross(p.normal);
    pairs.push_back(p);
  }
  return pairs;
}

// Two admissible values of every parameter (finite mu, angles admissible for solid spheres).
// (values_a: mu = 0.4 at gamma_0 = 0.85 pi would gain energy under thesis-coulomb, whose limit
// there is 1/((7/5) |cot gamma_0|) = 0.36; its gamma_0 is 0.75 pi, limit 0.714.)
CollisionRuleParameters values_a() { return {0.9, 0.4, 0.5, -0.3, 0.2, 0.75 * pi}; }
CollisionRuleParameters values_b() { return {0.7, 0.3, 0.2, -0.6, 0.3, 0.95 * pi}; }

bool same_impulses(const CollisionRule& a, const CollisionRule& b, const std::vector<ContactPair>& pairs) {
  for (const ContactPair& p : pairs)
    if (collision_impulse(a, p) != collision_impulse(b, p)) return false;
  return true;
}

}  // namespace

TEST_CASE("collision rule table: names, keys and defaults") {
  std::set<std::string> keys, names;
  for (const RuleParameterDescription& d : rule_parameter_table()) {
    INFO(d.key);
    CHECK(keys.insert(d.key).second);
    const double v = CollisionRuleParameters{}.*d.field;
    CHECK((d.lo_closed ? v >= d.lo : v > d.lo));  // the default is in its own range
    CHECK((d.hi_closed ? v <= d.hi : v < d.hi));
  }
  REQUIRE(collision_rule_table().front().name == std::string("smooth"));
  for (const RuleDescription& rule : collision_rule_table()) {
    INFO(rule.name);
    CHECK(names.insert(rule.name).second);
    CHECK(find_collision_rule(rule.name) == &rule);
    for (const char* k : rule.keys) CHECK(keys.count(k) == 1);
    for (const auto& [k, note] : rule.fixed) {
      CHECK(keys.count(k) == 1);
      CHECK_FALSE(rule.reads(k));  // a fixed parameter is one the rule does not read
    }
    CHECK(std::string(rule.doc).size() > 0);
    // The defaults (and a set of admissible values) build a valid rule.
    CHECK_NOTHROW(validate(rule.build(CollisionRuleParameters{})));
    CHECK_NOTHROW(validate(rule.build(values_a())));
    if (rule.check) CHECK(rule.check(values_a()).empty());
  }
  CHECK(find_collision_rule("luding") == nullptr);
  CHECK(find_collision_rule("") == nullptr);
}

TEST_CASE("collision rule table: each rule reads exactly the parameters it lists") {
  const std::vector<ContactPair> pairs = sample_pairs(400);
  for (const RuleDescription& rule : collision_rule_table()) {
    INFO(rule.name);
    const CollisionRuleParameters a = values_a();
    const CollisionRule built = rule.build(a);
    // Every parameter it does not list changed at once: the same impulses, bit for bit.
    CollisionRuleParameters unread = a;
    for (const RuleParameterDescription& d : rule_parameter_table())
      if (!rule.reads(d.key)) unread.*d.field = values_b().*d.field;
    CHECK(same_impulses(built, rule.build(unread), pairs));
    // Each parameter it lists changes some impulse.
    for (const char* key : rule.keys) {
      INFO(key);
      CollisionRuleParameters changed = a;
      for (const RuleParameterDescription& d : rule_parameter_table())
        if (key == std::string(d.key)) changed.*d.field = values_b().*d.field;
      CHECK_FALSE(same_impulses(built, rule.build(changed), pairs));
    }
  }
}

TEST_CASE("collision rule table: descriptions agree with the rules") {
  // Each parameter's documentation names every rule that reads it.
  for (const RuleParameterDescription& d : rule_parameter_table())
    for (const RuleDescription& rule : collision_rule_table())
      if (rule.reads(d.key)) {
        INFO(d.key << " read by " << rule.name);
        CHECK(std::string(d.doc).find(rule.name) != std::string::npos);
      }
  // The mapping of the named rules onto the rule types (physics.md sec. 3).
  const CollisionRuleParameters p = values_a();
  const CollisionRule constant_beta = find_collision_rule("constant-beta")->build(p);
  const auto& w = std::get<WaltonRule>(constant_beta);
  CHECK((w.normal_restitution == 0.9 && std::isinf(w.friction) && w.max_tangential_restitution == -0.3));
  const CollisionRule rough = find_collision_rule("perfectly-rough")->build(p);
  CHECK(conserves_energy(rough));
  CHECK(changes_spins(rough));
  CHECK(rule_name(find_collision_rule("thesis-coulomb")->build(p)) == "thesis-coulomb-reproduction-only");
  // Coulomb friction needs a finite mu; walton takes mu = inf.
  CollisionRuleParameters infinite_mu = p;
  infinite_mu.friction = infinity;
  CHECK(find_collision_rule("coulomb")->check(infinite_mu) ==
        "friction: mu = .inf is not allowed with dynamics.rule = coulomb (mu must be finite; use "
        "constant-beta for mu = inf)");
  CHECK_FALSE(find_collision_rule("thesis-coulomb")->check(infinite_mu).empty());
  // thesis-coulomb gains energy once mu > 1/((7/5) |cot gamma_0|) (0.519 at 0.8 pi; the gain is
  // shown in test_collision_rules.cpp): refused above, accepted up to it (the thesis's mu <= 0.5).
  CollisionRuleParameters thesis = p;
  const auto& check_thesis = find_collision_rule("thesis-coulomb")->check;
  for (const double gamma0 : {0.8 * pi, 0.6 * pi, pi}) {
    INFO("gamma_0 = " << gamma0);
    thesis.thesis_cutoff_angle = gamma0;
    const double limit = 1.0 / (1.4 * std::abs(1.0 / std::tan(gamma0)));
    thesis.friction = limit * (1.0 - 1e-12);
    CHECK(check_thesis(thesis).empty());
    thesis.friction = limit * (1.0 + 1e-9) + 1e-12;
    CHECK_THAT(check_thesis(thesis), Catch::StartsWith("friction: mu = ") &&
                                         Catch::Contains("is above 1/((7/5) |cot gamma_0|) = ") &&
                                         Catch::Contains("would gain energy in grazing collisions"));
  }
  thesis.thesis_cutoff_angle = 0.8 * pi;
  thesis.friction = 0.5;
  CHECK(check_thesis(thesis).empty());
  thesis.friction = 0.52;
  CHECK_THAT(check_thesis(thesis), Catch::StartsWith("friction: mu = 0.52 is above 1/((7/5) |cot gamma_0|) = 0.51895"));
  CHECK(find_collision_rule("walton")->check == nullptr);
}
