// Provenance and reproducibility (issue 4, deliverable 7): every output records the program
// version, the full effective config and the seed, enough to regenerate it; the same config and
// seed give bitwise identical data through the whole chain init -> equilibrate -> produce.
#include <yaml-cpp/yaml.h>

#include "cli/config.hpp"
#include "tool_runner.hpp"

using namespace tools_test;

namespace {

// Non-default values in several sections, so a config that was not recorded in full shows.
const std::vector<std::string> chain_config = sets({
    "system.n_particles=256",
    "system.packing_fraction=0.35",
    "dynamics.rule=coulomb",
    "dynamics.friction=0.5",
    "dynamics.max_tangential_restitution=0.8",
    "equilibrate.check_interval=10",
    "equilibrate.min_msd_sigma2=1",
    "produce.duration=5",
    "produce.observable_interval=1",
    "produce.n_origins=2",
    "run.checkpoint_interval_s=.inf",
});

struct Chain {
  fs::path init, equilibrated, trajectory;
};

// init -> equilibrate -> produce in `dir` with chain_config and `seed`.
Chain run_chain(const fs::path& dir, const std::string& seed, const fs::path& capture) {
  fs::create_directories(dir);
  Chain c{dir / "init.h5", dir / "eq.h5", dir / "traj.h5md"};
  const std::vector<std::string> common = cat(chain_config, {"--seed", seed, "-q"});
  Result r = run(init_program, cat(common, {"--output", c.init.string()}), capture);
  INFO(describe(r));
  REQUIRE(r.status == 0);
  r = run(equilibrate_program, cat(common, {"--input", c.init.string(), "--output", c.equilibrated.string()}), capture);
  INFO(describe(r));
  REQUIRE(r.status == 0);
  r = run(produce_program, cat(common, {"--input", c.equilibrated.string(), "--output", c.trajectory.string()}), capture);
  INFO(describe(r));
  REQUIRE(r.status == 0);
  return c;
}

std::string version_of(const std::string& program, const fs::path& capture) {
  const Result r = run(program, {"--version"}, capture);
  INFO(describe(r));
  REQUIRE(r.status == 0);
  const std::string name = fs::path(program).filename().string();
  REQUIRE(r.out.rfind(name + " ", 0) == 0);
  std::string v = r.out.substr(name.size() + 1);
  while (!v.empty() && (v.back() == '\n' || v.back() == ' ')) v.pop_back();
  return v;
}

// Every section.key of the YAML text `reference` is a scalar in `recorded`.
void check_has_every_key(const std::string& recorded, const std::string& reference) {
  const YAML::Node rec = YAML::Load(recorded);
  const YAML::Node ref = YAML::Load(reference);
  REQUIRE(ref.IsMap());
  std::size_t keys = 0;
  for (const auto& section : ref) {
    const std::string s = section.first.as<std::string>();
    for (const auto& key : section.second) {
      const std::string k = key.first.as<std::string>();
      INFO("key " << s << "." << k);
      CHECK((rec[s] && rec[s][k] && rec[s][k].IsScalar()));
      if (rec[s] && rec[s][k] && rec[s][k].IsScalar()) CHECK(rec[s][k].as<std::string>() == key.second.as<std::string>());
      ++keys;
    }
  }
  CHECK(keys == edbd::cli::parameters().size());
}

void check_provenance(const edbd::io::Provenance& p, const std::string& program, const std::string& version,
                      uint64_t seed, const std::string& printed_config) {
  INFO("provenance of " << program << " output");
  CHECK(p.program == program);
  CHECK_FALSE(p.version.empty());
  CHECK(p.version == version);
  CHECK(p.seed == seed);
  CHECK_FALSE(p.created_utc.empty());
  CHECK(p.command_line.find(program) != std::string::npos);
  REQUIRE_FALSE(p.config_yaml.empty());
  // The recorded config is the full effective config: it parses back to what --print-config
  // shows for the same arguments, and names every key with the same value.
  edbd::cli::Config recorded, printed;
  REQUIRE_NOTHROW(recorded = edbd::cli::parse_config(p.config_yaml, "recorded"));
  REQUIRE_NOTHROW(printed = edbd::cli::parse_config(printed_config, "--print-config"));
  CHECK(recorded == printed);
  CHECK(recorded.run.seed == seed);
  check_has_every_key(p.config_yaml, printed_config);
}

}  // namespace

TEST_CASE("every output records version, full config and seed, and regenerates from them",
          "[tools][provenance]") {
  TempDir work("provenance");
  const uint64_t seed = 777;
  const Chain c = run_chain(work / "run", std::to_string(seed), work.path());

  const std::string version = version_of(init_program, work.path());
  CHECK_FALSE(version.empty());
  CHECK(version_of(equilibrate_program, work.path()) == version);
  CHECK(version_of(produce_program, work.path()) == version);

  const Result printed = run(init_program, cat(chain_config, {"--seed", std::to_string(seed), "--print-config"}), work.path());
  REQUIRE(printed.status == 0);
  REQUIRE_FALSE(printed.out.empty());
  // The other programs print the same configuration.
  for (const auto& program : {equilibrate_program, produce_program}) {
    const Result other = run(program, cat(chain_config, {"--seed", std::to_string(seed), "--print-config"}), work.path());
    REQUIRE(other.status == 0);
    CHECK(edbd::cli::parse_config(other.out) == edbd::cli::parse_config(printed.out));
  }

  const auto init = edbd::io::read_state_file(c.init);
  const auto eq = edbd::io::read_state_file(c.equilibrated);
  const edbd::io::H5mdReader traj(c.trajectory);
  check_provenance(init.provenance, "edbd-init", version, seed, printed.out);
  check_provenance(eq.provenance, "edbd-equilibrate", version, seed, printed.out);
  check_provenance(traj.provenance(), "edbd-produce", version, seed, printed.out);
  {
    const auto f = edbd::io::H5File::open(c.trajectory);
    CHECK(f.read_string_attribute("/h5md/creator", "version") == version);
    CHECK(f.read_string_attribute("/h5md/creator", "name") == "edbd-produce");
  }

  // Regenerate each output from its own recorded config and seed (and the previous stage's file).
  const fs::path regen = work / "regen";
  fs::create_directories(regen);
  const auto config_file = [&](const std::string& name, const edbd::io::Provenance& p) {
    const fs::path y = regen / name;
    write_text(y, p.config_yaml);
    return y.string();
  };
  const fs::path init2 = regen / "init.h5", eq2 = regen / "eq.h5", traj2 = regen / "traj.h5md";
  SECTION("with --config and --seed") {
    Result r = run(init_program, {"-q", "--config", config_file("init.yaml", init.provenance), "--seed",
                                  std::to_string(init.provenance.seed), "--output", init2.string()},
                   work.path());
    REQUIRE(r.status == 0);
    check_same_state(c.init, init2);
    r = run(equilibrate_program, {"-q", "--config", config_file("eq.yaml", eq.provenance), "--seed",
                                  std::to_string(eq.provenance.seed), "--input", c.init.string(), "--output", eq2.string()},
            work.path());
    REQUIRE(r.status == 0);
    check_same_state(c.equilibrated, eq2);
    r = run(produce_program, {"-q", "--config", config_file("traj.yaml", traj.provenance()), "--seed",
                              std::to_string(traj.provenance().seed), "--input", c.equilibrated.string(), "--output",
                              traj2.string()},
            work.path());
    REQUIRE(r.status == 0);
    check_same_trajectory(c.trajectory, traj2);
  }
  SECTION("with --config alone (the seed is part of the recorded config)") {
    const Result r = run(init_program, {"-q", "--config", config_file("init.yaml", init.provenance), "--output", init2.string()},
                         work.path());
    REQUIRE(r.status == 0);
    check_same_state(c.init, init2);
  }
}

TEST_CASE("the chain is reproducible: same config and seed give bitwise identical data",
          "[tools][reproducibility]") {
  TempDir work("reproducibility");
  const Chain a = run_chain(work / "a", "31337", work.path());
  const Chain b = run_chain(work / "b", "31337", work.path());
  check_same_state(a.init, b.init);
  check_same_state(a.equilibrated, b.equilibrated);
  check_same_trajectory(a.trajectory, b.trajectory);

  // The comparison can tell: another seed gives other data at every stage.
  const Chain c = run_chain(work / "c", "31338", work.path());
  const auto ia = edbd::io::read_state_file(a.init), ic = edbd::io::read_state_file(c.init);
  CHECK_FALSE(same_bits(ia.particles.position, ic.particles.position));
  CHECK_FALSE(same_bits(ia.particles.velocity, ic.particles.velocity));
  const edbd::io::H5mdReader ta(a.trajectory), tc(c.trajectory);
  REQUIRE(ta.frames() == tc.frames());
  CHECK_FALSE(same_bits(ta.velocities(ta.frames() - 1), tc.velocities(tc.frames() - 1)));
  // A different produce seed alone (same equilibrated input) changes the trajectory.
  const fs::path t2 = work / "a" / "traj-seed2.h5md";
  const Result r = run(produce_program,
                       cat(chain_config, {"--seed", "31338", "-q", "--input", a.equilibrated.string(), "--output", t2.string()}),
                       work.path());
  REQUIRE(r.status == 0);
  const edbd::io::H5mdReader t2r(t2);
  REQUIRE(t2r.frames() == ta.frames());
  CHECK_FALSE(same_bits(ta.positions(ta.frames() - 1), t2r.positions(t2r.frames() - 1)));
}
