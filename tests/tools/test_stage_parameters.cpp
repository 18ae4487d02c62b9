// The table of the parameters each stage reads (src/cli/stage_parameters.cpp) is complete: every
// section a stage does not read is changed at once, and the stage's output keeps its bytes (the
// workflow passes each job only what its stage reads). And what the table adds matters: the
// analysis's Q6 uses equilibrate.q6_cutoff_sigma.
#include <catch2/catch.hpp>

#include "base/number_text.hpp"
#include "cli/stage_parameters.hpp"
#include "io/hdf5.hpp"
#include "tool_runner.hpp"

using namespace tools_test;

namespace {

// A small, fast run: 108 smooth Brownian spheres at phi = 0.3.
const std::vector<std::string> base = {
    "system.n_particles=108",       "system.packing_fraction=0.3",  "init.method=random",
    "dynamics.dt_t=0.01",           "dynamics.dt_r=0.003",          "equilibrate.min_msd_sigma2=0.5",
    "equilibrate.check_interval=2", "equilibrate.max_time=60",      "produce.duration=4",
    "produce.observable_interval=0.5", "analyse.fft_grid=16",       "analyse.structure_frames=4",
    "run.progress_interval_s=1000"};

// Valid values, all different from base and the defaults, for every key a stage might ignore.
const std::map<std::string, std::vector<std::string>> changed = {
    {"init", {"init.method=compress", "init.fcc_displacement=0.5", "init.random_max_packing_fraction=0.35",
              "init.compress_initial_packing_fraction=0.15", "init.compress_max_collisions_per_particle=1000"}},
    {"dynamics", {"dynamics.mode=newtonian", "dynamics.rule=coulomb", "dynamics.friction=0.3",
                  "dynamics.dt_t=0.02", "dynamics.dt_r=0.005"}},
    {"equilibrate", {"equilibrate.dynamics=production", "equilibrate.max_time=77", "equilibrate.check_interval=7",
                     "equilibrate.min_msd_sigma2=2", "equilibrate.fs_threshold=0.2", "equilibrate.q6_max=0.1",
                     "equilibrate.q6_cutoff_sigma=1.3"}},
    {"produce", {"produce.duration=3", "produce.n_origins=2", "produce.min_lag=0.01",
                 "produce.frames_per_decade=4", "produce.observable_interval=0.25"}},
    {"analyse", {"analyse.fs_k_sigma=6", "analyse.rdf_bin_sigma=0.05", "analyse.fft_grid=8",
                 "analyse.structure_frames=2"}},
};

// base with every changed key the stage does not read.
std::vector<std::string> unread_changed(const std::string& stage) {
  std::vector<std::string> a = base;
  edbd::cli::Config config;
  for (const std::string& s : base) edbd::cli::apply_override(config, s);
  const auto reads = edbd::cli::stage_parameters(stage, config);
  std::size_t n = 0;
  for (const auto& [section, assignments] : changed)
    for (const std::string& s : assignments)
      if (!edbd::cli::covers(reads, s.substr(0, s.find('=')))) {
        a.push_back(s);
        ++n;
      }
  INFO("stage " << stage);
  CHECK(n >= 10);  // several whole sections changed
  return a;
}

Result run_ok(const std::string& program, const std::vector<std::string>& args, const fs::path& dir) {
  Result r = run(program, cat(args, {"--seed", "3"}), dir);
  INFO(program << ": " << describe(r));
  REQUIRE(r.status == 0);
  return r;
}

std::string scalars_text(const fs::path& results) {
  const auto file = edbd::io::H5File::open(results);
  std::string text;
  for (const std::string& name : file.members("/scalars"))
    text += name + " " + edbd::format_real(file.read_attribute<double>("/scalars/" + name, "value")) + " " +
            edbd::format_real(file.read_attribute<double>("/scalars/" + name, "error")) + "\n";
  return text;
}

}  // namespace

TEST_CASE("every stage's output keeps its bytes when all it does not read changes", "[tools][stages]") {
  TempDir work("stages");
  const fs::path d = work.path();
  const auto path = [&](const std::string& name) { return (d / name).string(); };
  // The reference chain with the base config.
  run_ok(init_program, cat(sets(base), {"--output", path("init.h5")}), d);
  run_ok(equilibrate_program, cat(sets(base), {"--input", path("init.h5"), "--output", path("eq.h5")}), d);
  run_ok(produce_program, cat(sets(base), {"--input", path("eq.h5"), "--output", path("traj.h5md")}), d);
  run_ok(analyse_program, cat(sets(base), {"--input", path("traj.h5md"), "--output", path("res.h5")}), d);

  SECTION("init") {
    run_ok(init_program, cat(sets(unread_changed("init")), {"--output", path("init2.h5")}), d);
    check_same_state(path("init.h5"), path("init2.h5"), false);
  }
  SECTION("equilibrate") {
    run_ok(equilibrate_program,
           cat(sets(unread_changed("equilibrate")), {"--input", path("init.h5"), "--output", path("eq2.h5")}), d);
    check_same_state(path("eq.h5"), path("eq2.h5"), false);
  }
  SECTION("produce") {
    run_ok(produce_program,
           cat(sets(unread_changed("produce")), {"--input", path("eq.h5"), "--output", path("traj2.h5md")}), d);
    check_same_trajectory(path("traj.h5md"), path("traj2.h5md"), false);
  }
  SECTION("analyse") {
    run_ok(analyse_program,
           cat(sets(unread_changed("analyse")), {"--input", path("traj.h5md"), "--output", path("res2.h5")}), d);
    CHECK(scalars_text(path("res.h5")) == scalars_text(path("res2.h5")));
    for (const std::string table : {"dynamics", "energies", "rdf", "structure_factor"})
      CHECK(read_text(d / ("res." + table + ".csv")) == read_text(d / ("res2." + table + ".csv")));
    // ... while the equilibration's Q6 cutoff, which the analysis reads, changes its Q6.
    run_ok(analyse_program,
           cat(sets(base), {"--set", "equilibrate.q6_cutoff_sigma=1.2", "--input", path("traj.h5md"), "--output",
                            path("res3.h5")}),
           d);
    const auto q6 = [&](const std::string& f) {
      return edbd::io::H5File::open(d / f).read_attribute<double>("/scalars/q6", "value");
    };
    CHECK(q6("res.h5") != q6("res3.h5"));
  }
  SECTION("theory") {
    // The cooling curve needs Newtonian dynamics (the dynamics are read, the same in both runs).
    const std::vector<std::string> newtonian = sets({"dynamics.mode=newtonian"});
    for (const std::string curve : {"free-particle", "rdf", "cooling"}) {
      const auto extra = curve == "cooling" ? newtonian : std::vector<std::string>{};
      run_ok(theory_program, cat(cat(sets(base), extra), {"--curve", curve, "--output", path(curve + ".csv")}), d);
      run_ok(theory_program,
             cat(cat(sets(unread_changed("theory")), extra), {"--curve", curve, "--output", path(curve + "2.csv")}), d);
      INFO("curve " << curve);
      CHECK(read_text(d / (curve + ".csv")) == read_text(d / (curve + "2.csv")));
    }
  }
}
