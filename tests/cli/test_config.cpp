// Tests of the run configuration: registry, YAML round trip, overrides, validation, builders.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "cli/config.hpp"
#include "cli/config_text.hpp"
#include "core/random.hpp"
#include "support/temp_dir.hpp"

using namespace edbd::cli;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// A temporary file removed at scope exit.
struct TempFile : edbd::test_support::TempFile {
  explicit TempFile(const std::string& text, const std::string& name = "config.yaml")
      : edbd::test_support::TempFile("edbd_test_cli_", "_" + name, text) {}
};

// The message of the ConfigError thrown by f (fails the test if none is thrown).
template <class F>
std::string config_error(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    CHECK(msg.find('\n') == std::string::npos);  // one line
    return msg;
  }
  FAIL("no ConfigError thrown");
  return {};
}

Config with(std::initializer_list<const char*> overrides) {
  Config c;
  for (const char* o : overrides) apply_override(c, o);
  return c;
}

}  // namespace

TEST_CASE("cli: the registry documents every parameter and matches the defaults", "[cli]") {
  const auto& ps = parameters();
  REQUIRE(ps.size() >= 40);
  std::set<std::string> names;
  for (const ParameterInfo& p : ps) {
    INFO(p.name);
    CHECK(names.insert(p.name).second);
    CHECK(p.name == p.section + "." + p.key);
    CHECK_FALSE(p.unit.empty());
    CHECK(p.doc.size() > 10);
    CHECK_FALSE(p.range.empty());
    CHECK_FALSE(p.default_value.empty());
    CHECK(get_value(Config{}, p.name) == p.default_value);
    CHECK(find_parameter(p.name) == &p);
  }
  CHECK((sections() ==
         std::vector<std::string>{"system", "init", "dynamics", "equilibrate", "produce", "analyse", "run"}));
  // A few defaults of the thesis's standard system.
  CHECK(find_parameter("system.n_particles")->default_value == "1372");
  CHECK(find_parameter("dynamics.dt_t")->default_value == "0.01");
  CHECK(find_parameter("dynamics.dt_r")->default_value == "0.003");
  CHECK(find_parameter("dynamics.rule")->default_value == "smooth");
  CHECK(std::stod(find_parameter("dynamics.thesis_cutoff_angle")->default_value) == 0.8 * edbd::pi);
  CHECK(find_parameter("equilibrate.fs_k_sigma")->default_value == "7.0");
  CHECK(find_parameter("dynamics.friction")->unit == "dimensionless");
  CHECK(find_parameter("dynamics.dt_t")->unit == "time");
  CHECK(find_parameter("no.such") == nullptr);
  CHECK_NOTHROW(validate(Config{}));
}

TEST_CASE("cli: defaults round-trip through to_yaml and load_config", "[cli]") {
  const Config defaults;
  for (bool comments : {false, true}) {
    const std::string yaml = to_yaml(defaults, comments);
    CHECK(parse_config(yaml) == defaults);
    TempFile f(yaml);
    CHECK(load_config(f.str()) == defaults);
  }
  // Every key appears exactly once, in the registry's order.
  const std::string yaml = to_yaml(defaults);
  std::istringstream in(yaml);
  std::string line, section;
  std::vector<std::string> seen;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] != ' ') {
      section = line.substr(0, line.size() - 1);
      continue;
    }
    seen.push_back(section + "." + line.substr(2, line.find(':') - 2));
  }
  std::vector<std::string> expected;
  for (const ParameterInfo& p : parameters()) expected.push_back(p.name);
  CHECK(seen == expected);
  // The commented form gives units.
  CHECK_THAT(to_yaml(defaults, true), Contains("dt_t: 0.01  # time"));
  CHECK_THAT(to_yaml(defaults, true), Contains("radius: 1.0  # length"));
}

TEST_CASE("cli: non-default values round-trip exactly, including infinities", "[cli]") {
  Config c =
      with({"system.n_particles=500", "system.packing_fraction=0.45", "system.radius=0.5",
            "system.mass=2.5", "system.kT=1.7", "dynamics.mode=newtonian", "dynamics.rule=walton",
            "dynamics.friction=.inf", "dynamics.max_tangential_restitution=-0.3",
            "dynamics.normal_restitution=0.9", "dynamics.dt_r=inf",
            "run.checkpoint_interval_s=.inf", "run.seed=18446744073709551615", "init.method=fcc"});
  c.system.packing_fraction = 0.1 + 0.2;  // not a short decimal
  c.dynamics.tc_time = 1e-300;
  REQUIRE_NOTHROW(validate(c));
  const Config back = parse_config(to_yaml(c));
  CHECK(back == c);
  CHECK(std::isinf(back.dynamics.friction));
  CHECK(back.run.seed == 18446744073709551615ull);
  CHECK(parse_config(to_yaml(c, true)) == c);
}

TEST_CASE("cli: load_config reads sections over the defaults", "[cli]") {
  TempFile f(
      "# a comment\n"
      "system:\n  n_particles: 256\n  packing_fraction: 0.494\n"
      "dynamics: {rule: coulomb, friction: 0.5, normal_restitution: 0.95}\n"
      "init:\n"
      "run:\n  seed: 42\n");
  const Config c = load_config(f.str());
  CHECK(c.system.n_particles == 256);
  CHECK(c.system.packing_fraction == 0.494);
  CHECK(c.system.radius == 1.0);
  CHECK(c.dynamics.rule == "coulomb");
  CHECK(c.dynamics.friction == 0.5);
  CHECK(c.dynamics.normal_restitution == 0.95);
  CHECK(c.run.seed == 42);
  CHECK(c.init == InitConfig{});
  CHECK_NOTHROW(validate(c));
  CHECK(parse_config("") == Config{});
  // Angles may be written as multiples of pi.
  CHECK(parse_config("dynamics: {thesis_cutoff_angle: 0.9 pi}").dynamics.thesis_cutoff_angle ==
        0.9 * edbd::pi);
  CHECK(parse_config("dynamics: {thesis_cutoff_angle: pi}").dynamics.thesis_cutoff_angle ==
        edbd::pi);
  CHECK(parse_config("init: {random_max_attempts: 1e6}").init.random_max_attempts == 1000000);

  const std::string missing = "/nonexistent/dir/edbd.yaml";
  CHECK(config_error([&] { load_config(missing); }) ==
        "cannot read config file '/nonexistent/dir/edbd.yaml'");
}

TEST_CASE("cli: unknown section or key is one error naming the key, the file and a suggestion",
          "[cli]") {
  {
    TempFile f("system:\n  n_particles: 256\ndynamcs:\n  friction: 0.5\n");
    const std::string msg = config_error([&] { load_config(f.str()); });
    CHECK(msg == f.str() + ":3: unknown section 'dynamcs' (did you mean 'dynamics'?)");
  }
  {
    TempFile f("dynamics:\n  rule: walton\n  frction: 0.5\n");
    const std::string msg = config_error([&] { load_config(f.str()); });
    CHECK(msg ==
          f.str() + ":3: unknown key 'dynamics.frction' (did you mean 'dynamics.friction'?)");
  }
  {  // right key in the wrong section
    TempFile f("system:\n  friction: 0.5\n");
    const std::string msg = config_error([&] { load_config(f.str()); });
    CHECK(msg == f.str() + ":2: unknown key 'system.friction' (did you mean 'dynamics.friction'?)");
  }
  {  // nothing close: no suggestion
    const std::string msg =
        config_error([] { parse_config("run:\n  zzzzzzzzzzzz: 1\n", "x.yaml"); });
    CHECK(msg == "x.yaml:2: unknown key 'run.zzzzzzzzzzzz'");
  }
  CHECK_THAT(config_error([] { parse_config("- 1\n- 2\n", "x.yaml"); }),
             StartsWith("x.yaml: a config must be a mapping"));
  CHECK_THAT(config_error([] { parse_config("system: [1, 2]\n", "x.yaml"); }),
             StartsWith("x.yaml:1: section 'system' must be a mapping"));
  CHECK_THAT(config_error([] { parse_config("system: {n_particles: [1, 2}\n", "x.yaml"); }),
             StartsWith("x.yaml:1:") && Contains("YAML syntax error"));
}

TEST_CASE("cli: a duplicate key or section is one error naming the file and both lines", "[cli]") {
  // YAML forbids repeated keys; yaml-cpp would keep both and the last would win silently.
  {
    TempFile f("system:\n  n_particles: 256\n  packing_fraction: 0.3\n  n_particles: 500\n");
    CHECK(config_error([&] { load_config(f.str()); }) ==
          f.str() + ":4: duplicate key 'system.n_particles' (first at line 2)");
  }
  {
    TempFile f("system:\n  n_particles: 256\ndynamics:\n  friction: 0.5\nsystem:\n  kT: 2\n");
    CHECK(config_error([&] { load_config(f.str()); }) == f.str() + ":5: duplicate section 'system' (first at line 1)");
  }
  CHECK(config_error([] { parse_config("dynamics: {friction: 0.5, friction: 0.2}\n", "x.yaml"); }) ==
        "x.yaml:1: duplicate key 'dynamics.friction' (first at line 1)");
  // The same key name in two sections is no duplicate.
  CHECK(parse_config("init: {method: fcc}\nequilibrate: {dynamics: production}\ndynamics: {mode: newtonian}\n")
            .dynamics.mode == DynamicsMode::newtonian);
}

TEST_CASE("cli: a config path that is a directory is an error, not all defaults", "[cli]") {
  edbd::test_support::TempDir dir("edbd_test_cli_dir_");
  CHECK(config_error([&] { load_config(dir.path.string()); }) ==
        "config file '" + dir.path.string() + "' is a directory, not a YAML file");
}

TEST_CASE("cli: wrong value types are rejected with the expected type", "[cli]") {
  CHECK(config_error([] { parse_config("dynamics:\n  friction: abc\n", "c.yaml"); }) ==
        "c.yaml:2: dynamics.friction: expected a real number, got 'abc'");
  CHECK(config_error([] { parse_config("system:\n  n_particles: 12.5\n", "c.yaml"); }) ==
        "c.yaml:2: system.n_particles: expected a non-negative integer, got '12.5'");
  CHECK(config_error([] { parse_config("system:\n  n_particles: -4\n", "c.yaml"); }) ==
        "c.yaml:2: system.n_particles: expected a non-negative integer, got '-4'");
  CHECK(config_error([] { parse_config("dynamics:\n  friction: [1, 2]\n", "c.yaml"); }) ==
        "c.yaml:2: dynamics.friction: expected a real value, got a list");
  CHECK(config_error([] { parse_config("dynamics:\n  friction:\n", "c.yaml"); }) ==
        "c.yaml:2: dynamics.friction: expected a real value, got nothing");
  CHECK(config_error([] { parse_config("dynamics:\n  dt_t: nan\n", "c.yaml"); }) ==
        "c.yaml:2: dynamics.dt_t: expected a real number, got 'nan'");
  CHECK(config_error([] { parse_config("init:\n  method: lattice\n", "c.yaml"); }) ==
        "c.yaml:2: init.method: unknown init method 'lattice'; allowed: fcc, random, compress");
}

TEST_CASE("cli: overrides are typed and report clear errors", "[cli]") {
  Config c;
  apply_override(c, "dynamics.friction=0.5");
  CHECK(c.dynamics.friction == 0.5);
  apply_override(c, " system.n_particles = 500 ");
  CHECK(c.system.n_particles == 500);
  apply_override(c, "dynamics.rule=constant-beta");
  CHECK(c.dynamics.rule == "constant-beta");
  apply_override(c, "dynamics.thesis_cutoff_angle=0.75*pi");
  CHECK(c.dynamics.thesis_cutoff_angle == 0.75 * edbd::pi);
  apply_override(c, "dynamics.friction=0.25");  // later overrides win
  CHECK(c.dynamics.friction == 0.25);

  CHECK(config_error([&] { apply_override(c, "dynamics.friction"); }) ==
        "--set 'dynamics.friction': expected KEY=VALUE, e.g. dynamics.friction=0.5");
  CHECK(config_error([&] { apply_override(c, "dynamics.frction=0.5"); }) ==
        "--set 'dynamics.frction=0.5': unknown parameter 'dynamics.frction' (did you mean "
        "'dynamics.friction'?)");
  CHECK(config_error([&] { apply_override(c, "dynamic.friction=0.5"); }) ==
        "--set 'dynamic.friction=0.5': unknown section 'dynamic' in 'dynamic.friction' (did you "
        "mean 'dynamics'?)");
  CHECK(config_error([&] { apply_override(c, "friction=0.5"); }) ==
        "--set 'friction=0.5': unknown parameter 'friction' (parameters are named section.key; "
        "did you mean 'dynamics.friction'?)");
  CHECK(config_error([&] { apply_override(c, "dynamics.friction=half"); }) ==
        "--set 'dynamics.friction=half': dynamics.friction: expected a real number, got 'half'");
  CHECK(config_error([&] { apply_override(c, "dynamics.friction="); }) ==
        "--set 'dynamics.friction=': dynamics.friction: no value given");
  CHECK(config_error([&] { apply_override(c, "run.seed=18446744073709551616"); }) ==
        "--set 'run.seed=18446744073709551616': run.seed: integer '18446744073709551616' is too "
        "large (maximum 18446744073709551615)");
  CHECK(c.dynamics.friction == 0.25);  // failed overrides change nothing
  // set_value / get_value by name
  set_value(c, "produce.duration", "250");
  CHECK(get_value(c, "produce.duration") == "250.0");
  CHECK(config_error([&] { set_value(c, "produce.durration", "1"); }) ==
        "unknown parameter 'produce.durration' (did you mean 'produce.duration'?)");
}

TEST_CASE("cli: out-of-range values give specific messages", "[cli]") {
  CHECK(config_error([] { with({"dynamics.normal_restitution=1.5"}); }) ==
        "--set 'dynamics.normal_restitution=1.5': dynamics.normal_restitution: e_n must be in "
        "[0, 1], got 1.5");
  CHECK(config_error([] { with({"dynamics.normal_restitution=-0.1"}); }) ==
        "--set 'dynamics.normal_restitution=-0.1': dynamics.normal_restitution: e_n must be in "
        "[0, 1], got -0.1");
  CHECK(config_error([] { with({"dynamics.friction=-0.1"}); }) ==
        "--set 'dynamics.friction=-0.1': dynamics.friction: mu must be in [0, inf], got -0.1");
  CHECK(config_error([] { with({"dynamics.max_tangential_restitution=1.5"}); }) ==
        "--set 'dynamics.max_tangential_restitution=1.5': dynamics.max_tangential_restitution: "
        "beta_0 must be in [-1, 1], got 1.5");
  CHECK(config_error([] { with({"dynamics.max_tangential_restitution=-2"}); }) ==
        "--set 'dynamics.max_tangential_restitution=-2': dynamics.max_tangential_restitution: "
        "beta_0 must be in [-1, 1], got -2.0");
  CHECK(config_error([] { with({"dynamics.dt_t=-0.01"}); }) ==
        "--set 'dynamics.dt_t=-0.01': dynamics.dt_t: dt_t must be in (0, inf), got -0.01");
  CHECK(config_error([] { with({"dynamics.dt_t=0"}); }) ==
        "--set 'dynamics.dt_t=0': dynamics.dt_t: dt_t must be in (0, inf), got 0.0");
  CHECK(config_error([] { with({"dynamics.dt_t=inf"}); }) ==
        "--set 'dynamics.dt_t=inf': dynamics.dt_t: dt_t must be in (0, inf), got .inf");
  CHECK(config_error([] { with({"dynamics.dt_r=0"}); }) ==
        "--set 'dynamics.dt_r=0': dynamics.dt_r: dt_r must be in (0, inf], got 0.0");
  CHECK(config_error([] { with({"dynamics.tc_time=-1"}); }) ==
        "--set 'dynamics.tc_time=-1': dynamics.tc_time: t_c must be in [0, inf), got -1.0");
  CHECK(config_error([] { with({"produce.duration=0"}); }) ==
        "--set 'produce.duration=0': produce.duration: value must be in (0, inf), got 0.0");
  CHECK(
      config_error([] { with({"equilibrate.max_time=-5"}); }) ==
      "--set 'equilibrate.max_time=-5': equilibrate.max_time: value must be in (0, inf), got -5.0");
  CHECK(config_error([] { with({"system.packing_fraction=0"}); }) ==
        "--set 'system.packing_fraction=0': system.packing_fraction: phi must be in (0, 0.74), got "
        "0.0");
  CHECK(config_error([] { with({"system.packing_fraction=0.75"}); }) ==
        "--set 'system.packing_fraction=0.75': system.packing_fraction: phi must be in (0, 0.74), "
        "got 0.75");
  CHECK(config_error([] { with({"system.radius=0"}); }) ==
        "--set 'system.radius=0': system.radius: a must be in (0, inf), got 0.0");
  CHECK(config_error([] { with({"system.inertia_factor=0.8"}); }) ==
        "--set 'system.inertia_factor=0.8': system.inertia_factor: k must be in (0, "
        "0.6666666666666666], got 0.8");
  CHECK(config_error([] { with({"system.n_particles=1"}); }) ==
        "--set 'system.n_particles=1': system.n_particles: N must be in [2, 4294967295], got 1");
  CHECK(config_error([] { with({"run.progress_interval_s=0"}); }) ==
        "--set 'run.progress_interval_s=0': run.progress_interval_s: value must be in (0, inf), "
        "got 0.0");
  // The same in a file, with its line.
  CHECK(config_error([] {
          parse_config("dynamics:\n  rule: walton\n  friction: -1\n", "c.yaml");
        }) == "c.yaml:3: dynamics.friction: mu must be in [0, inf], got -1.0");
  // And in validate() for values set in code.
  Config c;
  c.dynamics.dt_r = -0.003;
  CHECK(config_error([&] { validate(c); }) ==
        "dynamics.dt_r: dt_r must be in (0, inf], got -0.003");
  c = Config{};
  c.dynamics.normal_restitution = 2;
  CHECK(config_error([&] { validate(c); }) ==
        "dynamics.normal_restitution: e_n must be in [0, 1], got 2.0");
}

TEST_CASE("cli: phi above random close packing is rejected for disordered starts", "[cli]") {
  for (const char* method : {"init.method=random", "init.method=compress"}) {
    Config c = with({method, "system.packing_fraction=0.7"});
    const std::string msg = config_error([&] { validate(c); });
    CHECK_THAT(
        msg, StartsWith("system.packing_fraction: phi = 0.7 is above random close packing (0.64)"));
  }
  // fcc holds it.
  CHECK_NOTHROW(validate(with({"init.method=fcc", "system.packing_fraction=0.7"})));
  // Below rcp but beyond what the chosen disordered route reaches.
  CHECK(config_error([] {
          validate(with({"init.method=random", "system.packing_fraction=0.45"}));
        }) ==
        "system.packing_fraction: phi = 0.45 is not reachable by random insertion "
        "(init.random_max_packing_fraction = 0.38); use init.method = compress or fcc");
  CHECK(config_error([] {
          validate(with({"init.method=compress", "system.packing_fraction=0.62"}));
        }) ==
        "system.packing_fraction: phi = 0.62 is not reachable by compression "
        "(init.compress_max_packing_fraction = 0.6)");
  CHECK_NOTHROW(validate(with({"init.method=compress", "system.packing_fraction=0.58"})));
  CHECK_NOTHROW(validate(
      with({"init.method=random", "system.packing_fraction=0.3", "system.n_particles=1000"})));
  CHECK_THAT(
      config_error([] {
        validate(with({"init.method=compress", "init.compress_initial_packing_fraction=0.5"}));
      }),
      StartsWith("init.compress_initial_packing_fraction = 0.5 is above "
                 "init.random_max_packing_fraction = 0.38"));
}

TEST_CASE("cli: N incompatible with fcc is rejected with the nearest valid sizes", "[cli]") {
  // N not divisible by 4 too: the neighbours bracket N (they were "4 = 4*1^3" for any such N).
  const std::vector<std::pair<std::string, std::string>> cases{
      {"1000", "864 = 4*6^3, 1372 = 4*7^3"},
      {"2", "4 = 4*1^3"},
      {"1002", "864 = 4*6^3, 1372 = 4*7^3"},
      {"4294967295", "4282396668 = 4*1023^3, 4294967296 = 4*1024^3"}};
  for (const auto& [n, nearest] : cases)
    CHECK(config_error([&] { validate(with({("system.n_particles=" + n).c_str()})); }) ==
          "system.n_particles: N = " + n + " is not of the form 4 n^3 that init.method = fcc needs (nearest: " +
              nearest + ")");
  for (uint64_t n :
       {4ull, 32ull, 108ull, 256ull, 500ull, 864ull, 1372ull, 4000ull, 4ull * 100 * 100 * 100}) {
    Config c;
    c.system.n_particles = n;
    CHECK_NOTHROW(validate(c));
  }
  CHECK_NOTHROW(validate(with({"system.n_particles=1000", "init.method=random"})));
}

TEST_CASE("cli: unknown collision rule names and rule parameters the rule ignores", "[cli]") {
  CHECK(config_error([] { with({"dynamics.rule=smoth"}); }) ==
        "--set 'dynamics.rule=smoth': dynamics.rule: unknown collision rule 'smoth' (did you mean "
        "'smooth'?); allowed: smooth, walton, coulomb, constant-beta, perfectly-rough, "
        "thesis-coulomb, energy-conserving");
  CHECK(config_error([] { parse_config("dynamics: {rule: luding}", "c.yaml"); }) ==
        "c.yaml:1: dynamics.rule: unknown collision rule 'luding'; allowed: smooth, walton, "
        "coulomb, constant-beta, perfectly-rough, thesis-coulomb, energy-conserving");
  CHECK(config_error([] { validate(with({"dynamics.friction=0.5"})); }) ==
        "dynamics.friction = 0.5 has no effect with dynamics.rule = smooth (it uses "
        "normal_restitution); remove it or choose another rule");
  CHECK(config_error([] {
          validate(with({"dynamics.rule=thesis-coulomb", "dynamics.normal_restitution=0.9"}));
        }) ==
        "dynamics.normal_restitution = 0.9 has no effect with dynamics.rule = thesis-coulomb "
        "(it uses friction, thesis_cutoff_angle; e_n is fixed at 1); remove it or choose "
        "another rule");
  CHECK_THAT(
      config_error([] {
        validate(with({"dynamics.rule=perfectly-rough", "dynamics.tangential_restitution=0"}));
      }),
      Contains("has no effect with dynamics.rule = perfectly-rough (it takes no parameters)"));
  CHECK(config_error([] {
          validate(with({"dynamics.rule=coulomb", "dynamics.friction=inf"}));
        }) ==
        "dynamics.friction: mu = .inf is not allowed with dynamics.rule = coulomb (mu must be "
        "finite; use constant-beta for mu = inf)");
}

TEST_CASE("cli: collision rules are built from the config", "[cli]") {
  using namespace edbd;
  {
    const auto r = collision_rule(with({"dynamics.normal_restitution=0.8"}));
    REQUIRE(std::holds_alternative<SmoothRule>(r));
    CHECK(std::get<SmoothRule>(r).normal_restitution == 0.8);
  }
  {
    const auto r = collision_rule(with(
        {"dynamics.rule=coulomb", "dynamics.friction=0.5", "dynamics.normal_restitution=0.9"}));
    REQUIRE(std::holds_alternative<WaltonRule>(r));
    const auto& w = std::get<WaltonRule>(r);
    CHECK(w.friction == 0.5);
    CHECK(w.normal_restitution == 0.9);
    CHECK(w.max_tangential_restitution == 1.0);
  }
  {
    const auto r = collision_rule(with({"dynamics.rule=walton", "dynamics.friction=inf",
                                        "dynamics.max_tangential_restitution=0.2"}));
    const auto& w = std::get<WaltonRule>(r);
    CHECK(std::isinf(w.friction));
    CHECK(w.max_tangential_restitution == 0.2);
  }
  {
    const auto r = collision_rule(
        with({"dynamics.rule=constant-beta", "dynamics.tangential_restitution=-0.4"}));
    const auto& w = std::get<WaltonRule>(r);
    CHECK(std::isinf(w.friction));
    CHECK(w.max_tangential_restitution == -0.4);
  }
  {
    const auto r = collision_rule(with({"dynamics.rule=perfectly-rough"}));
    const auto& w = std::get<WaltonRule>(r);
    CHECK(w.normal_restitution == 1.0);
    CHECK(std::isinf(w.friction));
    CHECK(w.max_tangential_restitution == 1.0);
    CHECK(conserves_energy(r));
  }
  {
    const auto r = collision_rule(with({"dynamics.rule=thesis-coulomb", "dynamics.friction=0.3"}));
    const auto& t = std::get<ThesisCoulombRule>(r);
    CHECK(t.friction == 0.3);
    CHECK(t.cutoff_angle == 0.8 * pi);
    CHECK(rule_name(r) == "thesis-coulomb-reproduction-only");
  }
  {
    const auto r =
        collision_rule(with({"dynamics.rule=energy-conserving", "dynamics.impulse_angle=0.3"}));
    CHECK(std::get<EnergyConservingRule>(r).impulse_angle == 0.3);
  }
  // The admissible impulse angle depends on the configured inertia: 0.52 is beyond
  // arctan(sqrt(2/7)) = 0.4909 of solid spheres but fine for thin shells (k = 2/3).
  CHECK_THAT(
      config_error([] {
        collision_rule(with({"dynamics.rule=energy-conserving", "dynamics.impulse_angle=0.52"}));
      }),
      StartsWith("dynamics: energy-conserving collision rule: impulse_angle (g') must be in"));
  CHECK_NOTHROW(
      collision_rule(with({"dynamics.rule=energy-conserving", "dynamics.impulse_angle=0.52",
                           "system.inertia_factor=0.6666666666666666"})));
}

TEST_CASE("cli: simulation options and particles come from the config", "[cli]") {
  using namespace edbd;
  Config c = with({"system.kT=2.5", "dynamics.dt_t=0.02", "dynamics.dt_r=0.006",
                   "dynamics.tc_time=1e-4", "dynamics.neighbour_skin=0.3", "run.seed=11",
                   "dynamics.rule=coulomb", "dynamics.friction=0.1"});
  const SimulationOptions o = simulation_options(c);
  CHECK(o.kT == 2.5);
  CHECK(o.translational_redraw_interval == 0.02);
  CHECK(o.rotational_redraw_interval == 0.006);
  CHECK(o.tc_time == 1e-4);
  CHECK(o.neighbour_skin == 0.3);
  CHECK(std::get<WaltonRule>(o.rule).friction == 0.1);
  CHECK(o.seed == edbd::stage_seed(11, edbd::RunStage::produce));

  const SimulationOptions e = equilibration_options(c);
  CHECK(std::holds_alternative<SmoothRule>(e.rule));
  CHECK(std::get<SmoothRule>(e.rule).normal_restitution == 1.0);
  CHECK(std::isinf(e.translational_redraw_interval));
  CHECK(std::isinf(e.rotational_redraw_interval));
  CHECK(e.kT == 2.5);
  CHECK(e.seed == edbd::stage_seed(11, edbd::RunStage::equilibrate));
  CHECK(e.seed != o.seed);
  apply_override(c, "equilibrate.dynamics=production");
  CHECK(equilibration_options(c).translational_redraw_interval == 0.02);

  apply_override(c, "dynamics.mode=newtonian");
  const SimulationOptions n = simulation_options(c);
  CHECK(std::isinf(n.translational_redraw_interval));
  CHECK(std::isinf(n.rotational_redraw_interval));


  Config p = with(
      {"system.n_particles=32", "system.radius=0.5", "system.mass=3", "system.inertia_factor=0.5"});
  const ParticleState s = make_particles(p);
  REQUIRE(s.size() == 32);
  CHECK(s.radius[7] == 0.5);
  CHECK(s.mass[7] == 3.0);
  CHECK(s.inertia[7] == Approx(0.5 * 3 * 0.25));
  const GrowthCompressionOptions co =
      compression_options(with({"init.method=compress", "init.compress_growth_rate=0.05",
                                "init.compress_collisions_per_rescale=3",
                                "init.compress_max_collisions_per_particle=77", "system.radius=0.5",
                                "system.mass=4", "system.kT=0.25", "system.packing_fraction=0.55"}));
  CHECK(co.growth_rate == Approx(0.05 * std::sqrt(0.25 / 4.0) / (2.0 * 0.5)).epsilon(1e-15));
  CHECK(co.kT == 0.25);
  CHECK(co.rescale_collisions_per_particle == 3.0);
  CHECK(co.max_collisions_per_particle == 77.0);
  CHECK(config_error([] { with({"init.compress_growth_rate=0"}); }) ==
        "--set 'init.compress_growth_rate=0': init.compress_growth_rate: value must be in (0, "
        "inf), got 0.0");
  // Builders validate what they read (and only that: N = 33 clashes with init.method fcc, which
  // neither the dynamics nor the particles read).
  Config bad = with({"system.n_particles=33"});
  CHECK_THROWS_AS(compression_options(bad), ConfigError);
  CHECK_NOTHROW(simulation_options(bad));
  CHECK_NOTHROW(make_particles(bad));
  Config bad_rule = with({"dynamics.rule=smooth"});
  bad_rule.dynamics.friction = 0.5;  // a parameter the smooth rule ignores
  CHECK_THROWS_AS(simulation_options(bad_rule), ConfigError);
  CHECK_NOTHROW(make_particles(bad_rule));
  Config bad_radius;
  bad_radius.system.radius = -1.0;
  CHECK_THROWS_AS(make_particles(bad_radius), ConfigError);
}

TEST_CASE("cli: cross-checks of run times", "[cli]") {
  CHECK(config_error([] {
          validate(with({"produce.duration=1", "produce.min_lag=2"}));
        }) == "produce.min_lag = 2.0 must be shorter than produce.duration = 1.0");
  CHECK(config_error([] { validate(with({"equilibrate.max_time=50"})); }) ==
        "equilibrate.check_interval = 100.0 is longer than equilibrate.max_time = 50.0");
  CHECK(config_error([] {
          validate(with({"produce.duration=0.5", "produce.min_lag=0.001"}));
        }) == "produce.observable_interval = 10.0 is longer than produce.duration = 0.5");
}

TEST_CASE("cli: did_you_mean", "[cli]") {
  CHECK(did_you_mean("frction", {"friction", "mass"}) == "friction");
  CHECK(did_you_mean("xyz", {"friction", "mass"}).empty());
}
