// Bad input (issue 4, deliverable 6): each case gives one error line "edbd-<program>: error: ...",
// a non-zero exit, no output and no temporary in the directory, and leaves an existing output
// file byte for byte as it was.
#include <sys/resource.h>

#include <tuple>

#include "io/h5md.hpp"
#include "pipeline/stages.hpp"
#include "tool_runner.hpp"

using namespace tools_test;

namespace {

const std::vector<std::string> base_config = sets({"system.n_particles=108", "system.packing_fraction=0.3"});

std::string name_of(const std::string& program) { return fs::path(program).filename().string(); }

// A directory `run` holding a valid init state good.h5 (N = 108, phi = 0.3, FCC).
struct Fixture {
  TempDir work{"bad-input"};
  fs::path dir = work / "run";
  fs::path good = dir / "good.h5";
  Fixture() {
    fs::create_directories(dir);
    const Result r = run(init_program, cat(base_config, {"-q", "--output", good.string()}), work.path());
    INFO(describe(r));
    REQUIRE(r.status == 0);
  }
};

// `program args` under an address-space limit (RLIMIT_AS, what `ulimit -v` sets) of `bytes`
// (prlimit of util-linux); with 0 bytes `program args` as they are.
Result run_limited(uint64_t bytes, const std::string& program, const std::vector<std::string>& args,
                   const fs::path& capture_dir) {
  if (bytes == 0) return run(program, args, capture_dir);
  return run("/usr/bin/prlimit", cat({"--as=" + std::to_string(bytes), program}, args), capture_dir);
}

// Runs `program args --output out` twice: without an output file (none may appear) and over an
// existing one (it must keep its bytes); each time exactly one error line with the program's
// name, a non-zero exit (or exactly `status` if given), the message containing `needle`, and no
// other file created or removed in the output's directory. Under an address-space limit of
// `address_space_bytes` if not 0 (run_limited).
void expect_failure(const Fixture& fx, const std::string& program, const std::vector<std::string>& args,
                    const std::string& out_name, int status = 0, const std::string& needle = "",
                    uint64_t address_space_bytes = 0) {
  const fs::path out = fx.dir / out_name;
  const std::string name = name_of(program);
  std::vector<std::string> full = args;
  full.insert(full.end(), {"--output", out.string()});
  std::string joined;
  for (const auto& a : full) joined += a + " ";
  INFO(name << " " << joined);
  for (const bool existing : {false, true}) {
    INFO((existing ? "over an existing output" : "without an existing output"));
    std::error_code ec;
    fs::remove(out, ec);
    std::string old_bytes;
    if (existing) {
      old_bytes = read_text(fx.good) + "previous output";
      write_text(out, old_bytes);
    }
    const auto before = listing(fx.dir);
    const Result r = run_limited(address_space_bytes, program, full, fx.work.path());
    INFO("stderr: " << r.err);
    check_one_error_line(r, name);
    if (status != 0) CHECK(r.status == status);
    if (!needle.empty()) CHECK(r.err.find(needle) != std::string::npos);
    INFO("directory: " << join(listing(fx.dir)));
    CHECK(listing(fx.dir) == before);
    if (existing) {
      REQUIRE(fs::exists(out));
      CHECK(read_text(out) == old_bytes);
    } else {
      CHECK_FALSE(fs::exists(out));
    }
  }
  std::error_code ec;
  fs::remove(out, ec);
}

std::vector<std::string> with(const std::vector<std::string>& extra_sets, const std::vector<std::string>& more = {}) {
  return cat(cat(base_config, sets(extra_sets)), more);
}

std::vector<std::string> input(const fs::path& p) { return {"--input", p.string()}; }

}  // namespace

TEST_CASE("bad input: packing fractions the init cannot reach", "[tools][errors][init]") {
  Fixture fx;
  SECTION("phi above random close packing for random insertion") {
    expect_failure(fx, init_program, with({"init.method=random", "system.packing_fraction=0.7"}), "out.h5", 2,
                   "packing_fraction");
  }
  SECTION("phi above random close packing for compression") {
    expect_failure(fx, init_program, with({"init.method=compress", "system.packing_fraction=0.7"}), "out.h5", 2,
                   "packing_fraction");
  }
  SECTION("phi above close packing for fcc") {
    expect_failure(fx, init_program, with({"system.packing_fraction=0.75"}), "out.h5", 2, "packing_fraction");
  }
  SECTION("phi not reachable by random insertion (above its limit)") {
    expect_failure(fx, init_program, with({"init.method=random", "system.packing_fraction=0.45"}), "out.h5", 2,
                   "random");
  }
  SECTION("phi not reachable by compression (above its limit)") {
    expect_failure(fx, init_program, with({"init.method=compress", "system.packing_fraction=0.62"}), "out.h5", 2,
                   "compress");
  }
  SECTION("random insertion that runs out of attempts") {
    expect_failure(fx, init_program,
                   with({"init.method=random", "system.packing_fraction=0.37", "init.random_max_attempts=200"}),
                   "out.h5", 1);
  }
  SECTION("zero or negative phi") {
    expect_failure(fx, init_program, with({"system.packing_fraction=0"}), "out.h5", 2);
    expect_failure(fx, init_program, with({"system.packing_fraction=-0.3"}), "out.h5", 2);
  }
}

TEST_CASE("bad input: N incompatible with FCC", "[tools][errors][init]") {
  Fixture fx;
  expect_failure(fx, init_program, with({"system.n_particles=300"}), "out.h5", 2, "n_particles");
  expect_failure(fx, init_program, with({"system.n_particles=1"}), "out.h5", 2);
}

TEST_CASE("bad input: overlapping particles in an input file", "[tools][errors][input]") {
  Fixture fx;
  edbd::io::StateFile s = edbd::io::read_state_file(fx.good);
  SECTION("two coinciding particles") {
    s.particles.position[1] = s.particles.position[0];
  }
  SECTION("two particles closer than sigma") {
    s.particles.position[1] = s.particles.position[0] + edbd::Vec3(1.5, 0.0, 0.0);  // sigma = 2
  }
  const fs::path bad = fx.work / "overlap.h5";  // outside the checked directory
  edbd::io::write_state_file(bad, s);
  expect_failure(fx, equilibrate_program, with({}, input(bad)), "eq.h5", 0, "overlap");
  expect_failure(fx, produce_program, with({"produce.duration=1", "produce.observable_interval=0.5"}, input(bad)), "t.h5md", 0, "overlap");
}

TEST_CASE("bad input: unknown collision rule or config key", "[tools][errors][config]") {
  Fixture fx;
  SECTION("unknown collision rule on the command line") {
    for (const auto& program : {init_program, equilibrate_program, produce_program}) {
      const auto args = program == init_program ? with({"dynamics.rule=sticky"})
                                                : with({"dynamics.rule=sticky"}, input(fx.good));
      expect_failure(fx, program, args, "out.h5", 2, "sticky");
    }
  }
  SECTION("unknown collision rule in a config file") {
    const fs::path yaml = fx.work / "rule.yaml";
    write_text(yaml, "dynamics:\n  rule: sticky\n");
    expect_failure(fx, produce_program, cat(with({}, input(fx.good)), {"--config", yaml.string()}), "t.h5md", 2,
                   "sticky");
  }
  SECTION("unknown key in a config file") {
    const fs::path yaml = fx.work / "key.yaml";
    write_text(yaml, "dynamics:\n  rule: coulomb\n  frction: 0.5\n");
    for (const auto& program : {init_program, equilibrate_program, produce_program}) {
      const auto args = cat(program == init_program ? with({}) : with({}, input(fx.good)), {"--config", yaml.string()});
      expect_failure(fx, program, args, "out.h5", 2, "frction");
    }
  }
  SECTION("unknown section in a config file") {
    const fs::path yaml = fx.work / "section.yaml";
    write_text(yaml, "dynamic:\n  rule: coulomb\n");
    expect_failure(fx, init_program, cat(with({}), {"--config", yaml.string()}), "out.h5", 2, "dynamic");
  }
  SECTION("unknown key on the command line") {
    expect_failure(fx, init_program, with({"dynamics.frction=0.5"}), "out.h5", 2, "frction");
  }
  SECTION("config file that does not exist or is not YAML") {
    expect_failure(fx, init_program, cat(with({}), {"--config", (fx.work / "missing.yaml").string()}), "out.h5", 2);
    const fs::path yaml = fx.work / "broken.yaml";
    write_text(yaml, "dynamics: [rule: {\n");
    expect_failure(fx, init_program, cat(with({}), {"--config", yaml.string()}), "out.h5", 2);
  }
}

TEST_CASE("bad input: zero or negative times and time steps", "[tools][errors][config]") {
  Fixture fx;
  const auto eq = [&](const std::vector<std::string>& s) { return with(s, input(fx.good)); };
  for (const std::string bad : {"dynamics.dt_t=0", "dynamics.dt_t=-0.01", "dynamics.dt_r=0", "dynamics.dt_r=-1",
                                 "dynamics.tc_time=-1"}) {
    INFO(bad);
    expect_failure(fx, produce_program, eq({"dynamics.rule=coulomb", "dynamics.friction=0.5", bad}), "t.h5md", 2,
                   bad.substr(0, bad.find('=')));
  }
  for (const std::string bad : {"produce.duration=-1", "produce.duration=0", "produce.min_lag=0",
                                 "produce.observable_interval=-5"}) {
    INFO(bad);
    expect_failure(fx, produce_program, eq({bad}), "t.h5md", 2, bad.substr(0, bad.find('=')));
  }
  for (const std::string bad : {"equilibrate.max_time=0", "equilibrate.max_time=-10", "equilibrate.check_interval=0",
                                 "run.checkpoint_interval_s=0", "run.progress_interval_s=-1"}) {
    INFO(bad);
    expect_failure(fx, equilibrate_program, eq({bad}), "eq.h5", 2, bad.substr(0, bad.find('=')));
  }
}

TEST_CASE("bad input: mu and beta_0 out of range", "[tools][errors][config]") {
  Fixture fx;
  const auto prod = [&](const std::vector<std::string>& s) { return with(s, input(fx.good)); };
  expect_failure(fx, produce_program, prod({"dynamics.rule=coulomb", "dynamics.friction=-0.5"}), "t.h5md", 2,
                 "friction");
  expect_failure(fx, produce_program, prod({"dynamics.rule=walton", "dynamics.friction=-1"}), "t.h5md", 2, "friction");
  expect_failure(fx, produce_program, prod({"dynamics.rule=coulomb", "dynamics.friction=.inf"}), "t.h5md", 2);
  expect_failure(fx, produce_program,
                 prod({"dynamics.rule=coulomb", "dynamics.friction=0.5", "dynamics.max_tangential_restitution=1.5"}),
                 "t.h5md", 2, "max_tangential_restitution");
  expect_failure(fx, produce_program,
                 prod({"dynamics.rule=coulomb", "dynamics.friction=0.5", "dynamics.max_tangential_restitution=-1.01"}),
                 "t.h5md", 2, "max_tangential_restitution");
  expect_failure(fx, init_program, with({"dynamics.rule=coulomb", "dynamics.friction=-0.5"}), "out.h5", 2, "friction");
}

TEST_CASE("bad input: truncated, corrupt and foreign HDF5 files", "[tools][errors][input]") {
  Fixture fx;
  const std::string bytes = read_text(fx.good);
  REQUIRE(bytes.size() > 1000);
  fs::path bad = fx.work / "bad.h5";
  std::string needle = "bad.h5";
  SECTION("truncated to half") {
    write_text(bad, bytes.substr(0, bytes.size() / 2));
  }
  SECTION("truncated to the superblock") {
    write_text(bad, bytes.substr(0, 512));
  }
  SECTION("random bytes") {
    std::mt19937 rng(99u);
    std::string noise(bytes.size(), '\0');
    for (char& c : noise) c = static_cast<char>(rng() & 0xff);
    write_text(bad, noise);
  }
  SECTION("empty file") {
    write_text(bad, "");
  }
  SECTION("schema version 2") {
    write_text(bad, bytes);
    edbd::io::H5File f = edbd::io::H5File::open(bad, edbd::io::H5File::Mode::read_write);
    f.write_attribute<int32_t>("/", "schema_version", 2);
    f.close();
    needle = "schema version";
  }
  SECTION("a trajectory instead of a state file") {
    // A valid H5MD output of edbd-produce given where a state file is expected.
    const fs::path t = fx.work / "traj.h5md";
    const Result r = run(produce_program, with({"produce.duration=0.5", "produce.observable_interval=0.25"}, cat(input(fx.good), {"-q", "--output", t.string()})),
                         fx.work.path());
    REQUIRE(r.status == 0);
    fs::rename(t, bad);
  }
  SECTION("a missing file") {
    bad = fx.work / "missing.h5";
    needle = "missing.h5";
  }
  expect_failure(fx, equilibrate_program, with({}, input(bad)), "eq.h5", 0, needle);
  expect_failure(fx, produce_program, with({}, input(bad)), "t.h5md", 0, needle);
}

TEST_CASE("bad input: input inconsistent with the config", "[tools][errors][input]") {
  Fixture fx;
  // good.h5 holds 108 particles.
  expect_failure(fx, equilibrate_program, cat(with({"system.n_particles=256"}), input(fx.good)), "eq.h5", 0, "108");
  expect_failure(fx, produce_program, cat(with({"system.radius=0.5"}), input(fx.good)), "t.h5md");
}

TEST_CASE("bad input: unwritable output directory", "[tools][errors][output]") {
  Fixture fx;
  // Tests run as root, so permissions do not stop writing: use a path under a regular file.
  const fs::path file = fx.dir / "plain-file";
  write_text(file, "not a directory");
  const auto before = listing(fx.dir);
  const std::vector<std::tuple<std::string, std::vector<std::string>, std::string>> cases{
      {init_program, with({}), "out.h5"},
      {equilibrate_program, with({}, input(fx.good)), "eq.h5"},
      {produce_program, with({"produce.duration=1", "produce.observable_interval=0.5"}, input(fx.good)), "t.h5md"}};
  for (const auto& [program, args, name] : cases) {
    for (const fs::path& out : {file / name, fx.dir / "no-such-dir" / name, fx.dir}) {
      INFO(name_of(program) << " --output " << out);
      const Result r = run(program, cat(args, {"--output", out.string()}), fx.work.path());
      INFO("stderr: " << r.err);
      check_one_error_line(r, name_of(program));
      CHECK(r.err.find(out.string()) != std::string::npos);
      CHECK(listing(fx.dir) == before);
      CHECK(read_text(file) == "not a directory");
    }
  }
}

TEST_CASE("bad input: equilibration that fails within max_time", "[tools][errors][equilibrate]") {
  Fixture fx;
  // MSD 5 sigma^2 cannot be reached by t = 2; checkpoints are written on the way.
  const auto args = with({"equilibrate.max_time=2", "equilibrate.check_interval=1", "run.checkpoint_interval_s=0.0001"},
                         input(fx.good));
  expect_failure(fx, equilibrate_program, cat(args, {"-q"}), "eq.h5", 1, "max_time");
  // Without --quiet the log lines go to stdout and stderr still holds exactly the error line.
  const fs::path out = fx.dir / "eq.h5";
  const Result r = run(equilibrate_program, cat(args, {"--output", out.string()}), fx.work.path());
  check_one_error_line(r, "edbd-equilibrate");
  CHECK(r.status == 1);
  CHECK(r.err.find("not equilibrated") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
  CHECK(listing(fx.dir) == std::set<std::string>{"good.h5"});
}

TEST_CASE("bad input: input state at another packing fraction than the config", "[tools][errors][input]") {
  // good.h5 is at phi = 0.3; a config saying 0.31 must not run (the output's recorded config
  // would claim a packing fraction the data does not have).
  Fixture fx;
  // Criteria that hold at the first check, so a run that wrongly starts ends quickly.
  expect_failure(fx, equilibrate_program,
                 cat(with({"system.packing_fraction=0.31", "equilibrate.check_interval=1", "equilibrate.min_msd_sigma2=0",
                           "equilibrate.fs_threshold=1", "equilibrate.q6_max=1"}),
                     input(fx.good)),
                 "eq.h5", 0,
                 "packing_fraction");
  expect_failure(fx, produce_program,
                 cat(with({"system.packing_fraction=0.31", "produce.duration=1", "produce.observable_interval=0.5"}),
                     input(fx.good)),
                 "t.h5md", 0, "packing_fraction");
}

TEST_CASE("bad input: more particles than the machine's memory holds says how much is needed and available",
          "[tools][errors][memory]") {
  Fixture fx;
  for (const std::string n : {"4000000000", "4294967295"}) {
    INFO("N = " << n);
    for (const auto& [program, extra] :
         std::vector<std::pair<std::string, std::vector<std::string>>>{{init_program, {}},
                                                                       {equilibrate_program, input(fx.good)},
                                                                       {produce_program, input(fx.good)}}) {
      const auto args = with({"system.n_particles=" + n, "init.method=random"}, extra);
      expect_failure(fx, program, args, "out.h5", 1, "system.n_particles = " + n + " needs about ");
      const Result r = run(program, cat(args, {"--output", (fx.dir / "o").string()}), fx.work.path());
      CHECK(r.err.find("bytes per particle, as measured for " + name_of(program)) != std::string::npos);
      CHECK(r.err.find("this machine has ") != std::string::npos);
    }
  }
}

TEST_CASE("bad input: more particles than the address-space limit (ulimit -v) allows says so", "[tools][errors][memory]") {
  // 4 million particles need at least 800 MB in every stage; 512 MiB of address space start each.
  Fixture fx;
  const uint64_t limit = uint64_t{512} << 20;
  for (const auto& [program, extra] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{{init_program, {}},
                                                                     {equilibrate_program, input(fx.good)},
                                                                     {produce_program, input(fx.good)}}) {
    const auto args = with({"system.n_particles=4000000", "init.method=random"}, extra);
    expect_failure(fx, program, args, "out.h5", 1, "system.n_particles = 4000000 needs about ", limit);
    const Result r = run_limited(limit, program, cat(args, {"--output", (fx.dir / "o").string()}), fx.work.path());
    CHECK(r.err.find("this machine has 512.0 MiB (the address-space limit, ulimit -v") != std::string::npos);
  }
}

TEST_CASE("bad input: an analysis needing more memory than the machine allows says how much, before reading frames",
          "[tools][errors][memory][analyse]") {
  Fixture fx;
  const fs::path trajectory = fx.work / "t.h5md";
  const auto config = with({"produce.duration=1", "produce.observable_interval=0.5"});
  REQUIRE(run(produce_program, cat(config, {"-q", "--input", fx.good.string(), "--output", trajectory.string()}),
              fx.work.path())
              .status == 0);
  const std::size_t frames = edbd::io::H5mdReader(trajectory).frames();
  const auto analyse_args = [&](const std::string& grid) {
    return cat(config, {"--set", "analyse.fft_grid=" + grid, "--input", trajectory.string()});
  };
  const auto expect_refusal = [&](const std::string& grid, uint64_t limit) {
    INFO("analyse.fft_grid = " << grid << ", address-space limit " << limit << " bytes");
    expect_failure(fx, analyse_program, analyse_args(grid), "res.h5", 1,
                   trajectory.string() + " (108 particles, " + std::to_string(frames) + " frames, 4 time origins) needs about ",
                   limit);
    const Result r = run_limited(limit, analyse_program, cat(analyse_args(grid), {"--output", (fx.dir / "o.h5").string()}),
                                 fx.work.path());
    CHECK(r.err.find("as measured for edbd-analyse") != std::string::npos);
    CHECK(r.err.find("for the S(k) grids of analyse.fft_grid = " + grid) != std::string::npos);
    CHECK(r.err.find("(the address-space limit, ulimit -v") != std::string::npos);
  };
  // The S(k) grids of M = 512 alone take 4 GiB.
  expect_refusal("512", uint64_t{1} << 30);
  // The trajectory at the default grid, just below its need (72 MiB; the program starts in 60).
  const double need = edbd::pipeline::analyse_memory_needed_bytes(108, frames, 4, 64);
  expect_refusal("64", static_cast<uint64_t>(need) - (uint64_t{4} << 20));
  // Above it the same analysis runs.
  const Result ok = run_limited(static_cast<uint64_t>(2.0 * need), analyse_program,
                                cat(analyse_args("64"), {"-q", "--output", (fx.dir / "res.h5").string()}), fx.work.path());
  INFO(describe(ok));
  CHECK(ok.status == 0);
}

TEST_CASE("the memory estimate of edbd-analyse is not below what it uses", "[tools][memory][analyse]") {
  // 64 time origins: their frames, kept to the end, make the analysis larger than the production.
  TempDir work("analyse-memory");
  const fs::path in = work / "in.h5", trajectory = work / "t.h5md", out = work / "res.h5";
  const auto config = sets({"system.n_particles=4000", "system.packing_fraction=0.3", "init.method=random",
                            "produce.duration=1", "produce.min_lag=0.3", "produce.n_origins=64",
                            "produce.observable_interval=0.5", "analyse.structure_frames=3"});
  REQUIRE(run(init_program, cat(config, {"-q", "--output", in.string()}), work.path()).status == 0);
  REQUIRE(run(produce_program, cat(config, {"-q", "--input", in.string(), "--output", trajectory.string()}),
              work.path())
              .status == 0);
  const auto max_rss = [] {
    struct rusage usage {};
    REQUIRE(::getrusage(RUSAGE_CHILDREN, &usage) == 0);
    return static_cast<double>(usage.ru_maxrss) * 1024.0;
  };
  const double before = max_rss();
  REQUIRE(run(analyse_program, cat(config, {"-q", "--input", trajectory.string(), "--output", out.string()}),
              work.path())
              .status == 0);
  const double used = max_rss();
  INFO("max RSS of the analysis " << used / 1048576.0 << " MiB, of the runs before it " << before / 1048576.0 << " MiB");
  REQUIRE(used > before);  // the analysis is the largest child, so `used` is its own
  const double estimate = edbd::pipeline::analyse_memory_needed_bytes(4000, edbd::io::H5mdReader(trajectory).frames(), 64, 64);
  INFO("estimate " << estimate / 1048576.0 << " MiB");
  CHECK(estimate >= used);
  CHECK(estimate < 4.0 * used);  // and not a wild overestimate
}

TEST_CASE("the memory estimate of edbd-produce is not below what it uses", "[tools][memory]") {
  TempDir work("memory");
  const fs::path in = work / "in.h5", out = work / "t.h5md";
  const auto config = sets({"system.n_particles=32000", "system.packing_fraction=0.3", "init.method=random",
                            "produce.duration=0.2", "produce.observable_interval=0.1"});
  REQUIRE(run(init_program, cat(config, {"-q", "--output", in.string()}), work.path()).status == 0);
  // The largest resident set of the children so far is the produce run's (init needs less).
  REQUIRE(run(produce_program, cat(config, {"-q", "--input", in.string(), "--output", out.string()}), work.path())
              .status == 0);
  struct rusage usage {};
  REQUIRE(::getrusage(RUSAGE_CHILDREN, &usage) == 0);
  const double used = static_cast<double>(usage.ru_maxrss) * 1024.0;
  const double estimate = edbd::pipeline::memory_needed_bytes("edbd-produce", 32000);
  INFO("max RSS " << used / 1048576.0 << " MiB, estimate " << estimate / 1048576.0 << " MiB");
  CHECK(estimate >= used);
  CHECK(estimate < 4.0 * used);  // and not a wild overestimate
}
