// Outputs that must not be damaged (issue 11, items 1, 3, 4): a per-output lock held for the
// whole run, no output that is an input, no empty export.
#include <unistd.h>

#include "io/output_guard.hpp"
#include "resume_fixture.hpp"

using namespace tools_test;

namespace {

const std::vector<std::string> small = sets({"system.n_particles=108", "system.packing_fraction=0.3",
                                             "produce.duration=5", "produce.observable_interval=0.5"});

std::string name_of(const std::string& program) { return fs::path(program).filename().string(); }

// A directory `run` with an init state good.h5 and a short trajectory t.h5md made from it.
struct Outputs {
  TempDir work{"outputs"};
  fs::path dir = work / "run";
  fs::path good = dir / "good.h5", traj = dir / "t.h5md";
  Outputs() {
    fs::create_directories(dir);
    REQUIRE(run(init_program, cat(small, {"-q", "--output", good.string()}), work.path()).status == 0);
    REQUIRE(run(produce_program, cat(small, {"-q", "--input", good.string(), "--output", traj.string()}),
                work.path()).status == 0);
  }
};

// Runs the program, which must fail with `status` and one error line containing every needle,
// leaving the directory listing and the bytes of `kept` as they were.
void expect_refusal(const Outputs& o, const std::string& program, const std::vector<std::string>& args, int status,
                    const std::vector<std::string>& needles, const std::vector<fs::path>& kept) {
  std::vector<std::string> bytes;
  for (const auto& k : kept) bytes.push_back(read_text(k));
  const auto before = listing(o.dir);
  const Result r = run(program, args, o.work.path());
  INFO(name_of(program) << ": " << describe(r));
  check_one_error_line(r, name_of(program));
  CHECK(r.status == status);
  for (const auto& n : needles) CHECK(r.err.find(n) != std::string::npos);
  CHECK(listing(o.dir) == before);
  for (std::size_t k = 0; k < kept.size(); ++k) CHECK(read_text(kept[k]) == bytes[k]);
}

}  // namespace

TEST_CASE("a run holding an output's lock makes every stage program on that output fail, touching nothing",
          "[tools][lock]") {
  Outputs o;
  const std::string holder = "pid " + std::to_string(::getpid());
  const std::vector<std::tuple<std::string, std::string, std::vector<std::string>>> cases{
      {init_program, "out.h5", {}},
      {equilibrate_program, "out.h5", {"--input", o.good.string()}},
      {produce_program, "out.h5md", {"--input", o.good.string()}},
      {analyse_program, "res.h5", {"--input", o.traj.string()}},
      {export_program, "out.xyz", {"--input", o.traj.string()}},
      {theory_program, "out.csv", {"--curve", "rdf"}}};
  for (const auto& [program, name, extra] : cases) {
    const fs::path out = o.dir / name;
    write_text(out, "previous output");
    const edbd::io::OutputLock lock(out, "edbd-test-holder");
    expect_refusal(o, program, cat(cat(small, extra), {"--output", out.string()}), 1,
                   {out.string() + ": in use by another run", holder, "edbd-test-holder"}, {out});
  }
}

TEST_CASE("two edbd-produce runs on one output: the second fails naming the first, which ends intact",
          "[tools][lock][produce]") {
  TempDir work("two-writers");
  const fs::path a = work / "a.h5", out = work / "t.h5md";
  REQUIRE(run(init_program, stage_args({}, a), work.path()).status == 0);
  Process first(produce_program, stage_args(a, out), work.path());
  REQUIRE(wait_for_file(first, out.string() + ".partial", 20.0));
  sleep_s(0.2);
  const Result second = run(produce_program, stage_args(a, out), work.path());
  INFO("second: " << describe(second));
  CHECK_FALSE(first.poll());  // the second one ended while the first was still running
  check_one_error_line(second, "edbd-produce");
  CHECK(second.status == 1);
  CHECK(second.err.find(out.string() + ": in use by another run (pid " + std::to_string(first.pid())) !=
        std::string::npos);
  const Result r = first.wait();
  INFO("first: " << describe(r));
  REQUIRE(r.status == 0);
  const edbd::io::H5mdReader t(out);  // complete and readable
  CHECK(t.times().back() - t.times().front() == Approx(500.0));  // the whole produce.duration of resume_fixture.hpp
  CHECK(listing(work.path()) == std::set<std::string>{"a.h5", "t.h5md"});
}

TEST_CASE("an output that is an input (path, link or derived name) is refused before anything is written",
          "[tools][errors][outputs]") {
  Outputs o;
  const std::string same = "is the same file as";
  fs::create_symlink(o.traj, o.dir / "link.h5md");
  fs::create_hard_link(o.traj, o.dir / "hard.h5md");
  const fs::path dotted = o.dir / ".." / "run" / "good.h5";
  const auto in = [](const fs::path& p) { return std::vector<std::string>{"--input", p.string()}; };
  const auto out = [](const fs::path& p) { return std::vector<std::string>{"--output", p.string()}; };
  expect_refusal(o, export_program, cat(in(o.traj), out(o.traj)), 2, {same, "--input " + o.traj.string()}, {o.traj});
  expect_refusal(o, export_program, cat(in(o.traj), out(o.dir / "link.h5md")), 2, {same}, {o.traj});
  expect_refusal(o, export_program, cat(in(o.traj), out(o.dir / "hard.h5md")), 2, {same}, {o.traj});
  expect_refusal(o, produce_program, cat(cat(small, in(o.good)), out(dotted)), 2, {same}, {o.good});
  expect_refusal(o, equilibrate_program, cat(cat(small, in(o.good)), out(dotted)), 2, {same}, {o.good});
  expect_refusal(o, analyse_program, cat(cat(small, in(o.traj)), out(o.traj)), 2, {same}, {o.traj});
  // An analysis table beside the output that is an input.
  const fs::path csv_named = o.dir / "res.energies.csv";
  fs::copy_file(o.traj, csv_named);
  expect_refusal(o, analyse_program, cat(cat(small, in(csv_named)), out(o.dir / "res.h5")), 2,
                 {"analysis table " + csv_named.string() + " " + same}, {csv_named});
  // The config file as the output.
  const fs::path config = o.dir / "run.yaml";
  write_text(config, "system:\n  n_particles: 108\n  packing_fraction: 0.3\n");
  expect_refusal(o, init_program, cat({"--config", config.string()}, out(config)), 2,
                 {same, "--config " + config.string()}, {config});
}

TEST_CASE("edbd-export of a trajectory without frames is an error, the old output keeps its bytes",
          "[tools][errors][export]") {
  Outputs o;
  const fs::path empty = o.dir / "empty.h5md", xyz = o.dir / "out.xyz";
  {
    edbd::io::H5mdSetup setup;
    setup.species.assign(4, 0), setup.radius.assign(4, 1.0), setup.mass.assign(4, 1.0);
    edbd::io::H5mdWriter w(empty, setup);
    w.close();
  }
  write_text(xyz, "old export\n");
  expect_refusal(o, export_program, {"--input", empty.string(), "--output", xyz.string()}, 1,
                 {empty.string() + ": no complete frame"}, {xyz});
}

TEST_CASE("4 KiB of random bytes in the middle of a trajectory: edbd-analyse and edbd-export fail naming "
          "file and dataset, old outputs keep their bytes",
          "[tools][errors][corruption]") {
  Outputs o;
  const fs::path damaged = o.dir / "damaged.h5md", res = o.dir / "res.h5", xyz = o.dir / "out.xyz";
  fs::copy_file(o.traj, damaged);
  {
    std::mt19937 rng(11);
    std::fstream io(damaged, std::ios::binary | std::ios::in | std::ios::out);
    io.seekp(static_cast<std::streamoff>(fs::file_size(damaged) / 2));
    for (int k = 0; k < 4096; ++k) io.put(static_cast<char>(rng() & 0xFF));
    REQUIRE(io.good());
  }
  write_text(res, "old results\n");
  write_text(xyz, "old export\n");
  const std::vector<std::string> needles{damaged.string() + ": dataset /", "damaged"};
  expect_refusal(o, analyse_program, cat(small, {"-q", "--input", damaged.string(), "--output", res.string()}), 1,
                 needles, {res, damaged});
  expect_refusal(o, export_program, {"-q", "--input", damaged.string(), "--output", xyz.string()}, 1, needles,
                 {xyz, damaged});
}
