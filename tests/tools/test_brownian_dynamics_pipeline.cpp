// dynamics.method = brownian-dynamics through the stage programs (issue 13, item 2): the
// time-stepping engine equilibrates and produces the same H5MD trajectories and checkpoints as the
// event-driven engine; a segment (--stop-after, --resume) and a kill -9 with --resume give the
// uninterrupted trajectory bit for bit, and edbd-analyse reads it unchanged, with the pressure
// from the force virial. Soft spheres (inverse power law n = 12, epsilon = kT), N = 108: ~3 s CPU.
#include <cmath>

#include "io/hdf5.hpp"
#include "resume_fixture.hpp"

using namespace tools_test;

namespace {

// D_0 = kT dt_t / (2 m) = 0.01, sigma = 2: tau = sigma^2 / D_0 = 400, dt = 2e-4 tau; production
// 30000 steps, time origins every 7500 steps.
std::vector<std::string> bd_args(const fs::path& in, const fs::path& out) {
  std::vector<std::string> a = sets({
      "system.n_particles=108", "system.packing_fraction=0.3", "dynamics.dt_t=0.02", "dynamics.dt_r=0.006",
      "dynamics.method=brownian-dynamics", "dynamics.bd_potential=inverse-power-law",
      "dynamics.bd_time_step=0.08", "dynamics.bd_cutoff=2", "equilibrate.dynamics=production", "equilibrate.max_time=80",
      "equilibrate.check_interval=8", "equilibrate.min_msd_sigma2=0.01", "equilibrate.fs_threshold=0.99",
      "equilibrate.q6_max=0.3", "produce.duration=2400", "produce.observable_interval=100",
      "run.checkpoint_interval_s=0.02", "run.progress_interval_s=100"});
  a.insert(a.end(), {"--seed", "31", "-q"});
  if (!in.empty()) a.insert(a.end(), {"--input", in.string()});
  a.insert(a.end(), {"--output", out.string()});
  return a;
}

double scalar(const fs::path& results, const std::string& name, const char* what = "value") {
  return edbd::io::H5File::open(results).read_attribute<double>("/scalars/" + name, what);
}

}  // namespace

TEST_CASE("brownian-dynamics mode: equilibrate, produce, resume bitwise and analyse", "[tools][bd]") {
  TempDir work("bd-pipeline");
  const fs::path a = work / "a.h5", b = work / "b.h5", ref = work / "ref.h5md";
  REQUIRE(run(init_program, bd_args({}, a), work.path()).status == 0);
  const Result eq = run(equilibrate_program, bd_args(a, b), work.path());
  INFO(describe(eq));
  REQUIRE(eq.status == 0);
  const Result r = run(produce_program, bd_args(b, ref), work.path());
  INFO(describe(r));
  REQUIRE(r.status == 0);
  {
    const edbd::io::H5mdReader t(ref);
    REQUIRE(t.frames() > 20);
    // Frames on the time-step grid, strictly increasing; no velocities in overdamped dynamics.
    for (std::size_t f = 1; f < t.frames(); ++f) CHECK(t.times()[f] > t.times()[f - 1]);
    CHECK(std::isnan(t.observable("translational_kinetic_energy").back()));
    CHECK(t.velocities(1).front().norm() == 0.0);
  }

  // A segment: stop after production time 1000, continue with --resume.
  const fs::path seg = work / "seg.h5md";
  std::vector<std::string> first = bd_args(b, seg);
  first.insert(first.end(), {"--stop-after", "1000"});
  REQUIRE(run(produce_program, first, work.path()).status == 0);
  REQUIRE(fs::exists(checkpoint_of(seg)));
  CHECK_FALSE(fs::exists(seg));
  std::vector<std::string> rest = bd_args(b, seg);
  rest.push_back("--resume");
  REQUIRE(run(produce_program, rest, work.path()).status == 0);
  check_same_trajectory(ref, seg);

  // kill -9 once a checkpoint exists (a Brownian dynamics checkpoint: particles plus step), resume.
  const fs::path killed = work / "killed.h5md";
  {
    Process proc(produce_program, bd_args(b, killed), work.path());
    REQUIRE(wait_for_file(proc, checkpoint_of(killed), 20.0));
    sleep_s(std::min(0.3, 0.2 * r.seconds));
    const bool ended_early = proc.poll();
    proc.kill(SIGKILL);
    proc.wait();
    if (!ended_early) {
      const edbd::io::StateFile c = edbd::io::read_state_file(checkpoint_of(killed));
      CHECK_FALSE(c.engine.has_value());
      CHECK(c.observables.count("bd_step") == 1);
      CHECK_FALSE(fs::exists(killed));
    }
  }
  std::vector<std::string> again = bd_args(b, killed);
  again.push_back("--resume");
  const Result resumed = run(produce_program, again, work.path());
  INFO(describe(resumed));
  REQUIRE(resumed.status == 0);
  check_same_trajectory(ref, killed);

  // edbd-analyse, unchanged: D_t,long / D_0 of a moderately dense soft fluid below 1, the force
  // virial's Z above the ideal gas with a resolved error.
  const fs::path results = work / "results.h5";
  const std::vector<std::string> an = bd_args(ref, results);
  const Result ar = run(analyse_program, an, work.path());
  INFO(describe(ar));
  REQUIRE(ar.status == 0);
  const double d = scalar(results, "D_t_long_over_D0"), z = scalar(results, "compressibility_factor"),
               z_err = scalar(results, "compressibility_factor", "error");
  INFO("D_t,long/D_0 = " << d << ", Z = " << z << " +- " << z_err);
  CHECK(d > 0.3);
  CHECK(d < 1.0);
  CHECK(z > 1.5);
  CHECK(z_err < 0.05 * z);
  // No collisions in a continuous potential: the collision rate and mean free time are NaN with
  // their reason.
  const auto file = edbd::io::H5File::open(results);
  for (const char* name : {"collision_rate", "mean_free_time"}) {
    INFO(name);
    CHECK(std::isnan(scalar(results, name)));
    CHECK(file.read_string_attribute(std::string("/scalars/") + name, "reason").find("no collisions") != std::string::npos);
  }
}

TEST_CASE("brownian-dynamics mode: settings that would be ignored are one clear error", "[tools][bd]") {
  TempDir work("bd-config");
  const fs::path a = work / "t.h5md";
  const auto args = [&](std::vector<std::string> extra) {
    std::vector<std::string> v = sets(extra);
    v.insert(v.end(), {"-q", "--input", (work / "none.h5").string(), "--output", a.string()});
    return v;
  };
  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"dynamics.bd_time_step=0.01"},  // event-driven: the bd_* keys have no effect
           {"dynamics.method=brownian-dynamics", "dynamics.mode=newtonian"},
           {"dynamics.method=brownian-dynamics", "dynamics.bd_exponent=6"},  // pseudo hard sphere
           {"dynamics.method=brownian-dynamics", "dynamics.bd_time_step=0.3"}}) {  // origins off the grid
    const Result r = run(produce_program, args(bad), work.path());
    check_one_error_line(r, "edbd-produce");
    CHECK(r.status == 2);
    CHECK(r.err.find("dynamics.") != std::string::npos);
    CHECK_FALSE(fs::exists(a));
  }
}
