// edbd-analyse on real trajectories: ensemble mode, outputs, free values of D_t and D_r, errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "io/hdf5.hpp"
#include "theory/hard_sphere_theory.hpp"
#include "tool_runner.hpp"

using namespace tools_test;

namespace {

// Smooth Brownian spheres at low density: D_r is exactly the free value kT dt_r / (2 I) (nothing
// couples rotation to smooth collisions), and Z is close to Carnahan-Starling.
std::vector<std::string> config_args() {
  return sets({"system.n_particles=256", "system.packing_fraction=0.1", "system.radius=0.8",
               "system.mass=1.7", "system.kT=0.65", "dynamics.dt_t=0.02", "dynamics.dt_r=0.006",
               "equilibrate.max_time=200", "equilibrate.check_interval=20", "produce.duration=60",
               "produce.observable_interval=1", "run.progress_interval_s=100"});
}

double scalar(const fs::path& results, const std::string& name) {
  const auto file = edbd::io::H5File::open(results);
  return file.read_attribute<double>("/scalars/" + name, "value");
}

}  // namespace

TEST_CASE("edbd-analyse combines independent trajectories and recovers the free D_r", "[tools][analyse]") {
  TempDir work("analyse");
  const fs::path dir = work.path();
  std::vector<std::string> trajectories;
  for (const std::string seed : {"11", "12"}) {
    const fs::path a = dir / ("init" + seed + ".h5"), b = dir / ("eq" + seed + ".h5"),
                   t = dir / ("traj" + seed + ".h5md");
    const auto args = cat(config_args(), {"--seed", seed});
    REQUIRE(run(init_program, cat(args, {"--output", a.string()}), dir).status == 0);
    REQUIRE(run(equilibrate_program, cat(args, {"--input", a.string(), "--output", b.string()}), dir).status == 0);
    REQUIRE(run(produce_program, cat(args, {"--input", b.string(), "--output", t.string()}), dir).status == 0);
    trajectories.push_back(t.string());
  }
  const fs::path results = dir / "results.h5";
  const Result r = run(analyse_program,
                       cat(config_args(), {"--input", trajectories[0], trajectories[1], "--output", results.string()}), dir);
  INFO(describe(r));
  REQUIRE(r.status == 0);
  for (const char* table : {"energies", "dynamics", "rdf", "structure_factor"})
    CHECK(fs::exists(dir / (std::string("results.") + table + ".csv")));
  std::ifstream csv(dir / "results.dynamics.csv");
  std::string header;
  std::getline(csv, header);
  CHECK(header.rfind("lag,msd,msd_se,msd_err,", 0) == 0);  // ensemble mean, its SE, fit-level error
  // D_r of smooth spheres is the free EDBD value; the fit divides out the 1 + x_r/12 rate factor.
  const double inertia = 0.4 * 1.7 * 0.8 * 0.8;
  const double dr0 = 0.65 * 0.006 / (2.0 * inertia);
  const double dr = scalar(results, "D_r"), dr_err = edbd::io::H5File::open(results).read_attribute<double>("/scalars/D_r", "error");
  INFO("D_r = " << dr << " +- " << dr_err << ", free value " << dr0);
  CHECK(std::abs(dr - dr0) < 3.0 * dr_err + 0.02 * dr0);
  CHECK(scalar(results, "D_r_over_Dr0") == Approx(dr / dr0));
  // Short-time translational diffusion of Brownian hard spheres without hydrodynamics is the
  // free value D_0 = kT dt_t / (2 m); the run (60 time units < sigma^2 / D_0) does not reach
  // the long-time regime, whose D cannot exceed it.
  const auto file = edbd::io::H5File::open(results);
  const double d0 = 0.65 * 0.02 / (2.0 * 1.7);
  const double ds = scalar(results, "D_t_short"), ds_err = file.read_attribute<double>("/scalars/D_t_short", "error");
  const double dl = scalar(results, "D_t_long"), dl_err = file.read_attribute<double>("/scalars/D_t_long", "error");
  INFO("D_s = " << ds << " +- " << ds_err << ", D_long = " << dl << " +- " << dl_err << ", D_0 = " << d0);
  CHECK(std::abs(ds - d0) < 3.0 * ds_err + 0.02 * d0);
  CHECK(dl < d0 + 3.0 * dl_err);
  CHECK(scalar(results, "D_t_long_over_D0") == Approx(dl / d0));
  // The free values and time scales (physics.md sec. 4) are written as exact scalars.
  CHECK(scalar(results, "D0") == Approx(d0).epsilon(1e-15));
  CHECK(scalar(results, "Dr0") == Approx(dr0).epsilon(1e-15));
  CHECK(scalar(results, "tau_t") == Approx(0.8 * 0.8 / d0).epsilon(1e-15));
  CHECK(scalar(results, "tau_r") == Approx(1.0 / dr0).epsilon(1e-15));
  for (const char* exact : {"D0", "Dr0", "tau_t", "tau_r"})
    CHECK(file.read_attribute<double>(std::string("/scalars/") + exact, "error") == 0.0);
}

TEST_CASE("edbd-analyse rejects a corrupt trajectory with one clear error and no output", "[tools][analyse][errors]") {
  TempDir work("analyse-bad");
  const fs::path bad = work.path() / "bad.h5md", out = work.path() / "results.h5";
  write_text(bad, "not an HDF5 file at all");
  const Result r = run(analyse_program, cat(config_args(), {"--input", bad.string(), "--output", out.string()}), work.path());
  check_one_error_line(r, "edbd-analyse");
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("edbd-analyse refuses trajectories that are not one ensemble of the analysis config",
          "[tools][analyse][errors][ensemble]") {
  TempDir work("analyse-ensemble");
  const fs::path dir = work.path();
  const std::vector<std::string> base{"system.n_particles=108", "system.packing_fraction=0.3", "produce.duration=5",
                                      "produce.observable_interval=0.5", "dynamics.dt_t=0.01"};
  // A trajectory of the base config changed by `changes`, with `seed`.
  const auto trajectory = [&](const std::string& name, const std::string& seed, std::vector<std::string> changes) {
    std::vector<std::string> settings = base;
    settings.insert(settings.end(), changes.begin(), changes.end());
    const auto args = cat(sets(settings), {"-q", "--seed", seed});
    const fs::path init = dir / (name + ".h5"), traj = dir / (name + ".h5md");
    REQUIRE(run(init_program, cat(args, {"--output", init.string()}), dir).status == 0);
    REQUIRE(run(produce_program, cat(args, {"--input", init.string(), "--output", traj.string()}), dir).status == 0);
    return traj.string();
  };
  const std::string a = trajectory("a", "1", {}), b = trajectory("b", "2", {});
  const std::string dt = trajectory("dt", "3", {"dynamics.dt_t=0.02"});
  const std::string newtonian = trajectory("newtonian", "4", {"dynamics.mode=newtonian"});
  const std::string dense = trajectory("dense", "5", {"system.packing_fraction=0.35"});
  const fs::path twin = dir / "twin.h5md";
  fs::copy_file(a, twin);
  const fs::path config = dir / "analysis.yaml";
  write_text(config, "system:\n  n_particles: 108\n  packing_fraction: 0.3\nproduce:\n  duration: 5\n"
                     "  observable_interval: 0.5\ndynamics:\n  dt_t: 0.01\n");
  const fs::path out = dir / "res.h5";
  const auto analyse = [&](const std::vector<std::string>& inputs) {
    std::vector<std::string> args{"-q", "--config", config.string(), "--output", out.string(), "--input"};
    args.insert(args.end(), inputs.begin(), inputs.end());
    return run(analyse_program, args, dir);
  };
  const auto refused = [&](const std::vector<std::string>& inputs, const std::vector<std::string>& needles) {
    const auto before = listing(dir);
    const Result r = analyse(inputs);
    INFO(describe(r));
    check_one_error_line(r, "edbd-analyse");
    CHECK(r.status == 2);
    for (const auto& n : needles) CHECK(r.err.find(n) != std::string::npos);
    CHECK(listing(dir) == before);
  };
  refused({a, a}, {a + " is the same file as --input " + a});
  refused({a, twin.string()}, {a + " and " + twin.string() + " have the same seed (run.seed = 1)"});
  refused({a, dt}, {a + " and " + dt + " differ in dynamics.dt_t (0.01 and 0.02)"});
  refused({a, newtonian}, {a + " and " + newtonian + " differ in dynamics.mode (brownian and newtonian)"});
  refused({dense}, {dense + " and the analysis config " + config.string() +
                    " differ in system.packing_fraction (0.35 and 0.3)"});
  // One ensemble of the config: analysed.
  const Result ok = analyse({a, b});
  INFO(describe(ok));
  CHECK(ok.status == 0);
  CHECK(fs::exists(out));
}

TEST_CASE("edbd-analyse writes scalars without meaning as NaN with the reason, printed once",
          "[tools][analyse][meaning]") {
  TempDir work("analyse-meaning");
  const fs::path dir = work.path(), init = dir / "a.h5", traj = dir / "t.h5md", out = dir / "res.h5";
  // Newtonian smooth spheres (spins never change), a dilute gas (phi = 0.001: hardly a bond or a
  // pair near contact), one time origin.
  const auto config = sets({"system.n_particles=108", "system.packing_fraction=0.001", "init.method=random",
                            "dynamics.mode=newtonian", "dynamics.rule=smooth", "produce.duration=5",
                            "produce.observable_interval=0.5", "produce.n_origins=1"});
  REQUIRE(run(init_program, cat(config, {"-q", "--output", init.string()}), dir).status == 0);
  REQUIRE(run(produce_program, cat(config, {"-q", "--input", init.string(), "--output", traj.string()}), dir).status == 0);
  const Result r = run(analyse_program, cat(config, {"--input", traj.string(), "--output", out.string()}), dir);
  INFO(describe(r));
  REQUIRE(r.status == 0);
  const auto file = edbd::io::H5File::open(out);
  const std::vector<std::pair<std::string, std::string>> expected{
      {"D_r", "no rotational diffusion: no rotational bath and the smooth rule never changes spins"},
      {"D_t_long", "one system with produce.n_origins = 1"},
      {"q6", "no bond order: "},
      {"contact_value", ""}};  // too few pairs, or not resolved
  for (const auto& [name, reason] : expected) {
    INFO(name);
    const std::string g = "/scalars/" + name;
    CHECK(std::isnan(file.read_attribute<double>(g, "value")));
    CHECK(std::isnan(file.read_attribute<double>(g, "error")));
    REQUIRE(file.has_attribute(g, "reason"));
    const std::string stored = file.read_string_attribute(g, "reason");
    CHECK(stored.find(reason) != std::string::npos);
    // printed once, with the reason
    const std::string line = "  " + name + " = nan +- nan (" + stored + ")\n";
    const auto at = r.out.find(line);
    CHECK(at != std::string::npos);
    CHECK(r.out.find(line, at + 1) == std::string::npos);
  }
  // A scalar with meaning has no reason.
  CHECK(std::isfinite(file.read_attribute<double>("/scalars/compressibility_factor", "value")));
  CHECK_FALSE(file.has_attribute("/scalars/compressibility_factor", "reason"));
}

TEST_CASE("edbd-analyse: collision rate and mean free time of a dilute gas match Enskog",
          "[tools][analyse][collisions]") {
  // Newtonian smooth spheres at phi = 0.05 from random insertion, about 85000 collisions: the
  // mean free time 1 / Gamma against Enskog with the Carnahan-Starling contact value (exact to
  // about 1 % at this density; the 3 % tolerance is at least 5 of the reported standard errors).
  TempDir work("analyse-collisions");
  const fs::path dir = work.path(), init = dir / "a.h5", traj = dir / "t.h5md", out = dir / "res.h5";
  const double phi = 0.05, radius = 0.7, mass = 2.3, kT = 0.6;
  const auto config = sets({"system.n_particles=500", "system.packing_fraction=0.05", "system.radius=0.7",
                            "system.mass=2.3", "system.kT=0.6", "init.method=random", "dynamics.mode=newtonian",
                            "dynamics.rule=smooth", "produce.duration=600", "produce.observable_interval=3"});
  REQUIRE(run(init_program, cat(config, {"-q", "--output", init.string()}), dir).status == 0);
  REQUIRE(run(produce_program, cat(config, {"-q", "--input", init.string(), "--output", traj.string()}), dir).status == 0);
  const Result r = run(analyse_program, cat(config, {"-q", "--input", traj.string(), "--output", out.string()}), dir);
  INFO(describe(r));
  REQUIRE(r.status == 0);
  const auto file = edbd::io::H5File::open(out);
  const auto value = [&](const std::string& name, const char* what) {
    return file.read_attribute<double>("/scalars/" + name, what);
  };
  const double rate = value("collision_rate", "value"), rate_error = value("collision_rate", "error");
  const double tau = value("mean_free_time", "value"), tau_error = value("mean_free_time", "error");
  const double enskog = edbd::theory::enskog_mean_free_time_cs(phi, 2.0 * radius, kT, mass);
  INFO("collision rate " << rate << " +- " << rate_error << ", mean free time " << tau << " +- " << tau_error
                         << ", Enskog " << enskog);
  CHECK(tau * rate == Approx(1.0).epsilon(1e-12));
  CHECK(tau_error / tau == Approx(rate_error / rate).epsilon(1e-12));
  REQUIRE(tau_error / tau < 0.006);
  CHECK(std::abs(tau / enskog - 1.0) < 0.03);
  CHECK_FALSE(file.has_attribute("/scalars/mean_free_time", "reason"));
}
