// edbd-theory: every curve on a small config (header rows, exact values, the config's units), and
// its errors (one line, exit status, no file).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>

#include "io/state_file.hpp"
#include "theory/free_brownian.hpp"
#include "theory/hard_sphere_theory.hpp"
#include "tool_runner.hpp"

using namespace tools_test;

namespace {

// Non-unit units on purpose: a = 0.8 (sigma = 1.6), m = 1.7, kT = 0.65, I = 0.4 m a^2.
const std::vector<std::string> base_settings{
    "system.packing_fraction=0.25", "system.radius=0.8",    "system.mass=1.7",     "system.kT=0.65",
    "dynamics.dt_t=0.02",           "dynamics.dt_r=0.006",  "produce.duration=10", "produce.min_lag=0.001",
    "analyse.fs_k_sigma=7"};

struct Csv {
  std::string header;
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> columns;
  std::size_t rows = 0;
  const std::vector<double>& operator[](const std::string& c) const { return columns.at(c); }
};

// Strict reader: header row, then rows of exactly as many fields, each a complete number.
Csv read_csv(const fs::path& path) {
  Csv csv;
  std::istringstream in(read_text(path));
  REQUIRE(std::getline(in, csv.header));
  std::istringstream h(csv.header);
  for (std::string name; std::getline(h, name, ',');) csv.names.push_back(name);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::size_t c = 0;
    for (std::string field; std::getline(row, field, ','); ++c) {
      REQUIRE(c < csv.names.size());
      char* end = nullptr;
      const double v = std::strtod(field.c_str(), &end);
      REQUIRE(end == field.c_str() + field.size());
      csv.columns[csv.names[c]].push_back(v);
    }
    REQUIRE(c == csv.names.size());
    ++csv.rows;
  }
  return csv;
}

// Runs edbd-theory --curve `curve` with the base settings and `extra` into dir/<curve>.csv.
Csv run_curve(const TempDir& work, const std::string& curve, const std::vector<std::string>& extra = {},
              std::string* out = nullptr) {
  std::vector<std::string> settings = base_settings;
  settings.insert(settings.end(), extra.begin(), extra.end());
  static int serial = 0;
  const fs::path csv = work / (curve + "-" + std::to_string(serial++) + ".csv");
  const Result r = run(theory_program, cat(sets(settings), {"--curve", curve, "--output", csv.string()}), work.path());
  INFO(describe(r));
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  if (out) *out = r.out;
  return read_csv(csv);
}

std::size_t row_of(const std::vector<double>& x, double value) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] == value) return i;
  FAIL("no row at " << value);
  return 0;
}

// The header row and the abscissa's size and end points.
void check_grid(const Csv& c, const std::string& header, std::size_t rows, double first, double last) {
  CHECK(c.header == header);
  REQUIRE(c.rows == rows);
  CHECK(c[c.names.front()].front() == first);
  CHECK(c[c.names.front()].back() == last);
}

const std::vector<std::string> newtonian_cooling{"dynamics.mode=newtonian", "dynamics.rule=coulomb",
                                                 "dynamics.friction=0.5", "dynamics.normal_restitution=0.9"};

}  // namespace

TEST_CASE("edbd-theory: equilibrium curves", "[tools][theory]") {
  TempDir work("theory-eq");
  {
    const Csv c = run_curve(work, "equation-of-state");
    check_grid(c,
               "packing_fraction,Z_carnahan_starling,Z_percus_yevick_virial,Z_percus_yevick_compressibility,"
               "contact_value_carnahan_starling",
               220, 0.0025, 0.55);
    const std::size_t i = row_of(c["packing_fraction"], 0.3);
    const double p = 0.3;
    CHECK(c["Z_carnahan_starling"][i] == edbd::theory::cs_compressibility_factor(p));  // round trip exact
    CHECK(c["Z_carnahan_starling"][i] == Approx((1 + p + p * p - p * p * p) / std::pow(1 - p, 3)).epsilon(1e-15));
    CHECK(c["Z_percus_yevick_virial"][i] == Approx((1 + 2 * p + 3 * p * p) / std::pow(1 - p, 2)).epsilon(1e-15));
    CHECK(c["Z_percus_yevick_compressibility"][i] == Approx((1 + p + p * p) / std::pow(1 - p, 3)).epsilon(1e-15));
    CHECK(c["contact_value_carnahan_starling"][i] == Approx((1 - p / 2) / std::pow(1 - p, 3)).epsilon(1e-15));
  }
  {
    const Csv c = run_curve(work, "rdf");
    check_grid(c, "r_over_sigma,g_percus_yevick,g_verlet_weis", 801, 1.0, 5.0);
    const double p = 0.25;
    // contact values: PY (1 + phi/2)/(1 - phi)^2 (exact in the Baxter solution), VW = Carnahan-Starling
    CHECK(c["g_percus_yevick"].front() == Approx(edbd::theory::py_contact_value(p)).epsilon(1e-9));
    CHECK(c["g_verlet_weis"].front() == Approx(edbd::theory::cs_contact_value(p)).epsilon(1e-9));
    CHECK(c["g_percus_yevick"].back() == Approx(1.0).margin(1e-3));
    CHECK(c["g_verlet_weis"].back() == Approx(1.0).margin(1e-3));
  }
  {
    const Csv c = run_curve(work, "structure-factor");
    check_grid(c, "k_sigma,S_percus_yevick,S_verlet_weis", 599, 0.1, 30.0);
    const std::size_t i = row_of(c["k_sigma"], 7.0);
    CHECK(c["S_percus_yevick"][i] == edbd::theory::py_structure_factor(7.0 / 1.6, 0.25, 1.6));
    CHECK(c["S_verlet_weis"][i] == edbd::theory::verlet_weis_structure_factor(7.0 / 1.6, 0.25, 1.6));
    // S depends on k sigma only: another radius gives the same curve to rounding
    const Csv d = run_curve(work, "structure-factor", {"system.radius=1.3"});
    for (std::size_t j = 0; j < c.rows; ++j) CHECK(d["S_percus_yevick"][j] == Approx(c["S_percus_yevick"][j]).epsilon(1e-12));
  }
  {
    const Csv c = run_curve(work, "diffusion");
    check_grid(c, "packing_fraction,dilute_limit,van_blaaderen_short,van_blaaderen_long", 111, 0.0, 0.55);
    const std::size_t i = row_of(c["packing_fraction"], 0.2);
    CHECK(c["dilute_limit"][i] == Approx(0.6).epsilon(1e-15));
    CHECK(c["van_blaaderen_short"][i] == Approx(0.8 / 1.3).epsilon(1e-15));
    CHECK(c["van_blaaderen_long"][i] == Approx(0.512 / 1.404).epsilon(1e-15));
  }
}

TEST_CASE("edbd-theory: reference numbers at the state point", "[tools][theory]") {
  TempDir work("theory-state");
  const Csv c = run_curve(work, "state-point");
  check_grid(c,
             "packing_fraction,Z_carnahan_starling,Z_carnahan_starling_relative_accuracy,"
             "contact_value_carnahan_starling,D_t_long_over_D0_dilute_limit,energy_equipartition,q6_perfect_fcc,"
             "freezing_packing_fraction",
             1, 0.25, 0.25);
  const double p = 0.25;
  CHECK(c["Z_carnahan_starling"][0] == Approx((1 + p + p * p - p * p * p) / std::pow(1 - p, 3)).epsilon(1e-15));
  CHECK(c["Z_carnahan_starling_relative_accuracy"][0] == 0.003);  // physics.md sec. 7
  CHECK(c["contact_value_carnahan_starling"][0] == Approx((1 - p / 2) / std::pow(1 - p, 3)).epsilon(1e-15));
  CHECK(c["D_t_long_over_D0_dilute_limit"][0] == Approx(1 - 2 * p).epsilon(1e-15));
  CHECK(c["energy_equipartition"][0] == Approx(1.5 * 0.65).epsilon(1e-15));  // 3 kT / 2
  CHECK(c["q6_perfect_fcc"][0] == Approx(13.0 / (16.0 * std::sqrt(2.0))).epsilon(1e-15));
  CHECK(c["freezing_packing_fraction"][0] == 0.494);  // Hoover and Ree 1968, references.md sec. 3
  const Csv d = run_curve(work, "state-point", {"system.packing_fraction=0.4", "system.kT=2"});
  CHECK(d["D_t_long_over_D0_dilute_limit"][0] == Approx(0.2).epsilon(1e-14));
  CHECK(d["energy_equipartition"][0] == 3.0);
}

TEST_CASE("edbd-theory: free particle in the config's units", "[tools][theory]") {
  TempDir work("theory-free");
  const Csv c = run_curve(work, "free-particle");
  CHECK(c.header ==
        "time,msd_from_redraw,msd_phase_averaged,msd_diffusive,fs_from_redraw,p1_brownian_rotor,"
        "p2_brownian_rotor,p2_rotational_diffusion,p1_newtonian_rotor,p2_newtonian_rotor");
  const auto& t = c["time"];
  for (std::size_t i = 1; i < t.size(); ++i) REQUIRE(t[i] > t[i - 1]);  // sorted, unique
  CHECK(t.front() == Approx(0.001).epsilon(1e-15));
  CHECK(t.back() == 10.0);
  // 40 log-spaced per decade over 4 decades (161 points) and the linear grid dt_t j/20 in full
  CHECK(c.rows >= 161 + 400 - 5);  // a few points of the two grids may coincide
  for (int j = 1; j <= 400; ++j) row_of(t, 0.02 * (j / 20.0));
  const double kT = 0.65, m = 1.7, dt = 0.02, I = 0.4 * m * 0.8 * 0.8, Dt = kT * dt / (2 * m);
  const std::size_t i = row_of(t, dt);
  CHECK(c["msd_from_redraw"][i] == Approx(6 * Dt * dt).epsilon(1e-15));
  CHECK(c["msd_diffusive"][i] == Approx(6 * Dt * dt).epsilon(1e-15));
  CHECK(c["msd_phase_averaged"][i] == Approx(3 * kT / m * (dt * dt - dt * dt / 3)).epsilon(1e-14));
  const double k = 7.0 / 1.6;
  for (std::size_t j = 0; j < c.rows; ++j) {
    CHECK(c["fs_from_redraw"][j] == Approx(std::exp(-k * k * c["msd_from_redraw"][j] / 6)).epsilon(1e-14));
    CHECK(c["p2_newtonian_rotor"][j] == edbd::theory::free_rotor_factor(2, t[j], kT, I));
    CHECK(c["p2_brownian_rotor"][j] == edbd::theory::brownian_rotor_orientational_correlation(2, t[j], kT, I, 0.006));
    CHECK(c["p2_rotational_diffusion"][j] == Approx(std::exp(-6 * kT * 0.006 / (2 * I) * t[j])).epsilon(1e-14));
  }
  // --set system.mass=2: MSDs scale with 1/m, the rotor with I = k m a^2
  const Csv d = run_curve(work, "free-particle", {"system.mass=2"});
  REQUIRE(d.rows == c.rows);
  const double I2 = 0.4 * 2 * 0.8 * 0.8;
  for (std::size_t j = 0; j < c.rows; ++j) {
    CHECK(d["msd_from_redraw"][j] == Approx(c["msd_from_redraw"][j] * 1.7 / 2).epsilon(1e-14));
    CHECK(d["msd_diffusive"][j] == Approx(c["msd_diffusive"][j] * 1.7 / 2).epsilon(1e-14));
    CHECK(d["p1_newtonian_rotor"][j] == edbd::theory::free_rotor_factor(1, t[j], kT, I2));
  }
  CHECK(d["msd_from_redraw"][row_of(t, dt)] == Approx(6 * (kT * dt / 4) * dt).epsilon(1e-15));
  // dt_r = .inf: no rotational bath
  const Csv e = run_curve(work, "free-particle", {"dynamics.dt_r=.inf"});
  for (std::size_t j = 0; j < e.rows; ++j) {
    CHECK(e["p1_brownian_rotor"][j] == e["p1_newtonian_rotor"][j]);
    CHECK(e["p2_brownian_rotor"][j] == e["p2_newtonian_rotor"][j]);
    CHECK(e["p2_rotational_diffusion"][j] == 1.0);
  }
  // Newtonian mode: ballistic MSD in all three columns, no redraws of the spins either
  const Csv f = run_curve(work, "free-particle", {"dynamics.mode=newtonian"});
  for (std::size_t j = 0; j < f.rows; ++j) {
    const double ballistic = 3 * kT / m * f["time"][j] * f["time"][j];
    CHECK(f["msd_from_redraw"][j] == Approx(ballistic).epsilon(1e-15));
    CHECK(f["msd_phase_averaged"][j] == f["msd_from_redraw"][j]);
    CHECK(f["msd_diffusive"][j] == f["msd_from_redraw"][j]);
    CHECK(f["p2_brownian_rotor"][j] == f["p2_newtonian_rotor"][j]);
    CHECK(f["p2_rotational_diffusion"][j] == 1.0);
  }
}

TEST_CASE("edbd-theory: homogeneous cooling", "[tools][theory][cooling][slow]") {
  TempDir work("theory-cool");
  std::string out;
  const Csv c = run_curve(work, "cooling", newtonian_cooling, &out);
  check_grid(c, "time,T_translational,T_rotational,E_translational,E_rotational", 400, 0.0, 10.0);
  CHECK(c["T_translational"].front() == 0.65);
  CHECK(c["T_rotational"].front() == 0.65);
  for (std::size_t j = 1; j < c.rows; ++j) {
    REQUIRE(c["time"][j] > c["time"][j - 1]);
    CHECK(c["T_translational"][j] < c["T_translational"][j - 1]);  // inelastic: monotonic cooling
    CHECK(c["E_translational"][j] == 1.5 * c["T_translational"][j]);
    CHECK(c["E_rotational"][j] == 1.5 * c["T_rotational"][j]);
  }
  CHECK(c["T_translational"].back() < 0.5 * 0.65);
  CHECK(out.find("note") == std::string::npos);
  // the Monte Carlo is deterministic, its seed comes from run.seed (another seed: other samples,
  // the same curve within the Monte Carlo error, well below 1 %)
  const Csv again = run_curve(work, "cooling", newtonian_cooling);
  CHECK(again["T_rotational"] == c["T_rotational"]);
  const Csv seed2 = run_curve(work, "cooling", cat(newtonian_cooling, {"run.seed=2"}));
  CHECK(seed2["T_rotational"] != c["T_rotational"]);
  CHECK(seed2["T_rotational"].back() == Approx(c["T_rotational"].back()).epsilon(1e-2));
  // the TC model is not homogeneous: tc_time is ignored with a note
  const Csv tc = run_curve(work, "cooling", cat(newtonian_cooling, {"dynamics.tc_time=0.1"}), &out);
  CHECK(out.find("note: dynamics.tc_time") != std::string::npos);
  CHECK(tc["T_translational"] == c["T_translational"]);
  // elastic smooth spheres: nothing changes
  const Csv el = run_curve(work, "cooling", {"dynamics.mode=newtonian"});
  for (std::size_t j = 0; j < el.rows; ++j) CHECK(el["T_translational"][j] == Approx(0.65).epsilon(1e-14));
}

TEST_CASE("edbd-theory: cooling starts from the start states' mean T_tr and T_rot", "[tools][theory][cooling]") {
  TempDir work("theory-cool-states");
  const std::vector<std::string> settings = cat(base_settings, cat(newtonian_cooling, {"system.n_particles=108"}));
  // Two states of edbd-init; the second heated (x1.2 in v) and its spins cooled (x0.8 in w), so that
  // the two have other temperatures and T_rot != T_tr.
  std::vector<std::string> states;
  double T_tr = 0.0, T_rot = 0.0;  // expected: mean over the states of 2 E / (3 N)
  for (const int seed : {1, 2}) {
    const fs::path state = work / ("init-" + std::to_string(seed) + ".h5");
    const Result r = run(init_program, cat(sets(settings), {"--seed", std::to_string(seed), "--output", state.string()}),
                         work.path());
    INFO(describe(r));
    REQUIRE(r.status == 0);
    edbd::io::StateFile s = edbd::io::read_state_file(state);
    if (seed == 2) {
      for (auto& v : s.particles.velocity) v *= 1.2;
      for (auto& w : s.particles.spin) w *= 0.8;
      edbd::io::write_state_file(state, s);
    }
    double e_tr = 0.0, e_rot = 0.0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      e_tr += 0.5 * 1.7 * s.particles.velocity[i].squaredNorm();
      e_rot += 0.5 * (0.4 * 1.7 * 0.8 * 0.8) * s.particles.spin[i].squaredNorm();  // I = k m a^2
    }
    T_tr += e_tr / (1.5 * 108) / 2, T_rot += e_rot / (1.5 * 108) / 2;
    states.push_back(state.string());
  }
  // init's start: E_tr = (3/2)(N - 1) kT and E_rot = (3/2) N kT exactly (issue 11, item 12)
  CHECK(T_tr == Approx(0.65 * (107.0 / 108.0 + 1.44 * 107.0 / 108.0) / 2).epsilon(1e-12));
  CHECK(T_rot == Approx(0.65 * (1.0 + 0.64) / 2).epsilon(1e-12));
  const fs::path csv = work / "cooling.csv";
  const Result r = run(theory_program, cat(sets(settings), cat({"--curve", "cooling", "--output", csv.string(), "--input"}, states)),
                       work.path());
  INFO(describe(r));
  REQUIRE(r.status == 0);
  CHECK(r.out.find("cooling from the mean of 2 start states") != std::string::npos);
  const Csv c = read_csv(csv);
  CHECK(c["T_translational"].front() == Approx(T_tr).epsilon(1e-14));
  CHECK(c["T_rotational"].front() == Approx(T_rot).epsilon(1e-14));
  CHECK(c["E_translational"].front() == 1.5 * c["T_translational"].front());
  CHECK(c["T_translational"].back() < 0.5 * c["T_translational"].front());  // it cools from there
  // A state of another system is refused, naming the file and the key; so are states for another
  // curve and the output written over a state.
  const auto refused = [&](const std::vector<std::string>& args, const std::string& what) {
    const Result e = run(theory_program, args, work.path());
    INFO(describe(e));
    check_one_error_line(e, "edbd-theory");
    CHECK(e.status == 2);
    CHECK(e.err.find(what) != std::string::npos);
  };
  const fs::path out = work / "refused.csv";
  refused(cat(sets(cat(settings, {"system.kT=0.7"})), {"--curve", "cooling", "--output", out.string(), "--input", states[0]}),
          states[0] + " was made with system.kT = 0.65");
  refused(cat(sets(settings), {"--curve", "rdf", "--output", out.string(), "--input", states[0]}),
          "read only by --curve cooling");
  CHECK_FALSE(fs::exists(out));
  const std::string before = read_text(states[0]);
  const Result same = run(theory_program, cat(sets(settings), {"--curve", "cooling", "--output", states[0], "--input", states[0]}),
                          work.path());
  check_one_error_line(same, "edbd-theory");
  CHECK(same.status != 0);
  CHECK(read_text(states[0]) == before);
}

TEST_CASE("edbd-theory: errors give one line, the exit status and no file", "[tools][theory][errors]") {
  TempDir work("theory-err");
  const fs::path dir = work / "out";
  fs::create_directories(dir);
  const fs::path csv = dir / "c.csv";
  const auto settings = sets(base_settings);
  struct Case {
    std::vector<std::string> args;
    int status;
  };
  write_text(work / "plain-file", "not a directory");
  const std::vector<Case> cases{
      {cat(settings, {"--curve", "bogus", "--output", csv.string()}), 2},
      {cat(settings, {"--output", csv.string()}), 2},                                   // no --curve
      {cat(settings, {"--curve", "rdf"}), 2},                                           // no --output
      {cat(settings, {"--curve", "cooling", "--output", csv.string()}), 2},             // Brownian mode
      {cat(sets({"system.kT=-1"}), {"--curve", "rdf", "--output", csv.string()}), 2},   // bad config
      {cat(settings, {"--curve", "rdf", "--output", (work / "plain-file" / "c.csv").string()}), 1},
      {cat(settings, {"--curve", "rdf", "--output", (dir / "no-such-dir" / "c.csv").string()}), 1},
  };
  for (const Case& k : cases) {
    const Result r = run(theory_program, k.args, work.path());
    INFO(join({k.args.begin(), k.args.end()}));
    check_one_error_line(r, "edbd-theory");
    CHECK(r.status == k.status);
    CHECK(listing(dir).empty());
  }
  const Result r = run(theory_program, cat(settings, {"--curve", "cooling", "--output", csv.string()}), work.path());
  CHECK(r.err.find("cooling needs dynamics.mode newtonian") != std::string::npos);
  // --help names every curve and the conventions
  const Result h = run(theory_program, {"--help"}, work.path());
  CHECK(h.status == 0);
  for (const char* name : {"equation-of-state", "rdf", "structure-factor", "diffusion", "free-particle", "cooling",
                           "ballistic", "tc_time"})
    CHECK(h.out.find(name) != std::string::npos);
}
