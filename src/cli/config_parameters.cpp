// The parameter table: every run parameter with its section, key, type, range, unit, symbol and
// meaning, in the order of to_yaml and --print-config. A new parameter is a field in its section
// struct (config.hpp) and one entry here; collision-rule parameters come from the core's rule
// table (core/collision_rule_table.hpp).
#include <cmath>
#include <limits>

#include "cli/config_registry.hpp"
#include "core/collision_rule_table.hpp"

namespace edbd::cli {

namespace {

const ChoiceTable<InitMethod> init_methods = {
    {"fcc", InitMethod::fcc}, {"random", InitMethod::random}, {"compress", InitMethod::compress}};
const ChoiceTable<DynamicsMode> dynamics_modes = {{"brownian", DynamicsMode::brownian},
                                                  {"newtonian", DynamicsMode::newtonian}};
const ChoiceTable<EquilibrationDynamics> equilibration_dynamics = {
    {"newtonian-elastic", EquilibrationDynamics::newtonian_elastic},
    {"production", EquilibrationDynamics::production}};
const ChoiceTable<DynamicsMethod> dynamics_methods = {{"event-driven", DynamicsMethod::event_driven},
                                                      {"brownian-dynamics", DynamicsMethod::brownian_dynamics}};
const ChoiceTable<BdPotential> bd_potentials = {{"pseudo-hard-sphere", BdPotential::pseudo_hard_sphere},
                                                {"inverse-power-law", BdPotential::inverse_power_law}};
const ChoiceTable<BdIntegrator> bd_integrators = {{"euler-maruyama", BdIntegrator::euler_maruyama},
                                                  {"leimkuhler-matthews", BdIntegrator::leimkuhler_matthews}};

// The rule names of the core's table, for the choice parameter dynamics.rule.
ChoiceTable<std::string> rule_names() {
  ChoiceTable<std::string> t;
  for (const RuleDescription& rule : collision_rule_table()) t.emplace_back(rule.name, rule.name);
  return t;
}

std::string rule_doc() {
  std::string doc = "Collision rule (physics.md sec. 3): ";
  for (const RuleDescription& rule : collision_rule_table()) {
    if (&rule != &collision_rule_table().front()) doc += "; ";
    doc += std::string(rule.name) + " (" + rule.doc + ")";
  }
  return doc + ". Parameters the rule does not use must keep their defaults.";
}

}  // namespace

std::string to_string(InitMethod m) { return choice_name(init_methods, m); }
std::string to_string(DynamicsMode m) { return choice_name(dynamics_modes, m); }
std::string to_string(EquilibrationDynamics d) { return choice_name(equilibration_dynamics, d); }
std::string to_string(DynamicsMethod m) { return choice_name(dynamics_methods, m); }
std::string to_string(BdPotential p) { return choice_name(bd_potentials, p); }
std::string to_string(BdIntegrator i) { return choice_name(bd_integrators, i); }

std::vector<Param> build_registry() {
  using C = Config;
  std::vector<Param> r;
  // ---- system
  r.push_back(
      int_param("system", &C::system, "n_particles", &SystemConfig::n_particles,
                IntRange{2, 4294967295ull}, "count", "N",
                "Number of spheres. init.method fcc needs N = 4 n^3 (32, 108, 256, 500, 864, "
                "1372, 2048, 2916, 4000, ...)."));
  r.push_back(
      real_param("system", &C::system, "packing_fraction", &SystemConfig::packing_fraction,
                 RealRange{0.0, max_packing_fraction, false, false}, "dimensionless", "phi",
                 "Volume fraction N (4/3) pi a^3 / L^3 of the cubic periodic box. Disordered "
                 "starts (random, compress) are limited to random close packing (0.64); the "
                 "fluid ends at freezing (edbd-theory --curve state-point, column "
                 "freezing_packing_fraction)."));
  r.push_back(real_param("system", &C::system, "radius", &SystemConfig::radius, positive, "length",
                         "a", "Sphere radius a; the contact distance is sigma = 2 a."));
  r.push_back(real_param("system", &C::system, "mass", &SystemConfig::mass, positive, "mass", "m",
                         "Sphere mass m."));
  r.push_back(real_param("system", &C::system, "inertia_factor", &SystemConfig::inertia_factor,
                         RealRange{0.0, 2.0 / 3.0, false, true}, "dimensionless", "k",
                         "Moment of inertia I = k m a^2: 0.4 solid sphere, 2/3 thin shell (the "
                         "largest physical value)."));
  r.back().info.range = "(0, 2/3]";
  r.push_back(real_param("system", &C::system, "kT", &SystemConfig::kT, positive, "energy", "kT",
                         "Thermal energy: Maxwell-Boltzmann start and Brownian bath."));
  // ---- init
  r.push_back(
      choice_param("init", &C::init, "method", &InitConfig::method, init_methods, "init method",
                   "Initial configuration: fcc = FCC lattice with a random displacement that "
                   "cannot overlap (N = 4 n^3); random = random sequential insertion (low phi, "
                   "up to init.random_max_packing_fraction); compress = random insertion at "
                   "init.compress_initial_packing_fraction, then event-driven growth of the "
                   "spheres (Lubachevsky-Stillinger) onto the exact box of the target (amorphous, "
                   "up to init.compress_max_packing_fraction)."));
  r.push_back(real_param("init", &C::init, "fcc_displacement", &InitConfig::fcc_displacement,
                         unit_closed, "dimensionless", "",
                         "fcc: radius of the random displacement ball as a fraction of the largest "
                         "non-overlapping one, r_max - a (r_max = half the nearest-neighbour "
                         "distance); 0 = perfect lattice."));
  r.push_back(int_param("init", &C::init, "random_max_attempts", &InitConfig::random_max_attempts,
                        IntRange{1, std::numeric_limits<uint64_t>::max()}, "count", "",
                        "random/compress: total insertion trials for all particles before random "
                        "insertion gives up."));
  r.push_back(real_param(
      "init", &C::init, "random_max_packing_fraction", &InitConfig::random_max_packing_fraction,
      RealRange{0.0, random_close_packing, false, true}, "dimensionless", "",
      "random: largest phi accepted for random sequential insertion (it jams near "
      "0.38); above it use fcc or compress."));
  r.push_back(
      real_param("init", &C::init, "compress_initial_packing_fraction",
                 &InitConfig::compress_initial_packing_fraction,
                 RealRange{0.0, random_close_packing, false, false}, "dimensionless", "",
                 "compress: packing fraction of the random insertion the compression starts from "
                 "(at most init.random_max_packing_fraction)."));
  r.push_back(real_param("init", &C::init, "compress_growth_rate", &InitConfig::compress_growth_rate,
                         positive, "dimensionless", "",
                         "compress: growth speed of the contact distance in units of the thermal "
                         "speed sqrt(kT/m), d sigma/dt = rate sqrt(kT/m) (radii grow linearly, "
                         "a(t) = a (1 + g t)); slower = closer to equilibrium, faster = jams "
                         "earlier."));
  r.push_back(real_param("init", &C::init, "compress_collisions_per_rescale",
                         &InitConfig::compress_collisions_per_rescale, positive, "count", "",
                         "compress: collisions per particle between two rescalings of the "
                         "velocities to kT (the growth heats the system)."));
  r.push_back(real_param("init", &C::init, "compress_max_collisions_per_particle",
                         &InitConfig::compress_max_collisions_per_particle, positive, "count", "",
                         "compress: collisions per particle before the compression counts as "
                         "jammed (an error)."));
  r.push_back(real_param("init", &C::init, "compress_max_packing_fraction",
                         &InitConfig::compress_max_packing_fraction,
                         RealRange{0.0, random_close_packing, false, true}, "dimensionless", "",
                         "compress: largest target phi accepted (glassy states up to ~0.58 are "
                         "reached in seconds; compression jams before random close packing)."));
  // ---- dynamics
  r.push_back(choice_param("dynamics", &C::dynamics, "mode", &DynamicsConfig::mode, dynamics_modes,
                           "dynamics mode",
                           "brownian = velocity redraws every dt_t and spin redraws every dt_r "
                           "(Scala et al. 2007); newtonian = no redraws (dt_t, dt_r unused)."));
  r.push_back(real_param("dynamics", &C::dynamics, "dt_t", &DynamicsConfig::dt_t, positive, "time",
                         "dt_t",
                         "Interval of the Brownian velocity redraws; D_t = kT dt_t / (2 m) "
                         "(thesis standard 0.01)."));
  r.push_back(real_param("dynamics", &C::dynamics, "dt_r", &DynamicsConfig::dt_r, positive_or_inf,
                         "time", "dt_r",
                         "Interval of the Brownian spin redraws; D_r = kT dt_r / (2 I); "
                         "Stokes-Einstein-Debye gives dt_t/dt_r = 10/3 for solid spheres (thesis "
                         "0.003); .inf = no rotational bath."));
  r.push_back(choice_param("dynamics", &C::dynamics, "rule", &DynamicsConfig::rule, rule_names(),
                           "collision rule", rule_doc()));
  // The rules' parameters, as core/collision_rule_table.cpp describes them.
  for (const RuleParameterDescription& d : rule_parameter_table()) {
    r.push_back(real_param("dynamics", &C::dynamics, d.key,
                           static_cast<double DynamicsConfig::*>(d.field),
                           RealRange{d.lo, d.hi, d.lo_closed, d.hi_closed}, d.unit, d.symbol, d.doc));
    if (*d.range_text) r.back().info.range = d.range_text;
  }
  r.push_back(real_param("dynamics", &C::dynamics, "tc_time", &DynamicsConfig::tc_time,
                         non_negative, "time", "t_c",
                         "TC model (Luding & McNamara 1998): a collision of a particle that "
                         "collided within t_c is elastic and smooth; 0 = off. Against inelastic "
                         "collapse in newtonian runs with e_n < 1."));
  r.push_back(
      real_param("dynamics", &C::dynamics, "neighbour_skin", &DynamicsConfig::neighbour_skin,
                 unit_half_open, "sigma", "",
                 "Minimum near-neighbour list skin in units of the largest contact distance "
                 "(performance only; results do not depend on it beyond rounding)."));
  r.push_back(choice_param(
      "dynamics", &C::dynamics, "method", &DynamicsConfig::method, dynamics_methods, "dynamics method",
      "event-driven = hard spheres with Brownian velocity and spin redraws (this package's method); "
      "brownian-dynamics = time-stepping overdamped Brownian dynamics of a continuous pair potential "
      "(Ermak-McCammon; physics.md sec. 8) with the same free diffusion coefficients D_t = kT dt_t / "
      "(2 m), D_r = kT dt_r / (2 I), as an independent reference (needs mode brownian, rule smooth)."));
  r.push_back(choice_param(
      "dynamics", &C::dynamics, "bd_potential", &DynamicsConfig::bd_potential, bd_potentials,
      "pair potential",
      "brownian-dynamics: pseudo-hard-sphere = Mie 50/49 cut at its minimum and shifted (Jover et al. "
      "2012) at kT = 1.5 epsilon, with sigma set so that 2 a is its effective hard-sphere diameter "
      "from B_2 (phi is then phi_eff); inverse-power-law = epsilon (sigma/r)^n with sigma = 2 a, cut "
      "and shifted at bd_cutoff sigma (Tomilov et al. 2012: n = 12)."));
  r.push_back(choice_param("dynamics", &C::dynamics, "bd_integrator", &DynamicsConfig::bd_integrator,
                           bd_integrators, "integrator",
                           "brownian-dynamics: euler-maruyama (Ermak-McCammon; O(dt) error of "
                           "static averages) or leimkuhler-matthews (same cost, O(dt^2))."));
  r.push_back(real_param("dynamics", &C::dynamics, "bd_time_step", &DynamicsConfig::bd_time_step,
                         positive, "time", "dt",
                         "brownian-dynamics: time step. The pseudo hard sphere needs dt D_t / sigma^2 "
                         "of order 1e-5 (0.004 at the thesis units: a = 1, m = 1, kT = 1, dt_t = "
                         "0.01); produce.duration / produce.n_origins must be a multiple of it."));
  r.push_back(int_param("dynamics", &C::dynamics, "bd_exponent", &DynamicsConfig::bd_exponent,
                        IntRange{4, 64}, "count", "n",
                        "brownian-dynamics, inverse-power-law: exponent n (Tomilov et al.: 12)."));
  r.push_back(real_param("dynamics", &C::dynamics, "bd_epsilon_over_kT", &DynamicsConfig::bd_epsilon_over_kT,
                         positive, "dimensionless", "epsilon/kT",
                         "brownian-dynamics, inverse-power-law: energy scale epsilon in units of kT "
                         "(1 is an ASSUMPTION for Tomilov et al.'s soft spheres, whose epsilon is "
                         "not known here)."));
  r.push_back(real_param("dynamics", &C::dynamics, "bd_cutoff", &DynamicsConfig::bd_cutoff,
                         RealRange{1.0, infinity, false, false}, "sigma", "",
                         "brownian-dynamics, inverse-power-law: the potential is cut and shifted at "
                         "this distance in units of sigma = 2 a."));
  // ---- equilibrate
  r.push_back(choice_param("equilibrate", &C::equilibrate, "dynamics", &EquilibrateConfig::dynamics,
                           equilibration_dynamics, "equilibration dynamics",
                           "newtonian-elastic = smooth elastic Newtonian dynamics (fastest loss of "
                           "the start's memory, as in the thesis); production = the dynamics "
                           "section's mode and rule."));
  r.push_back(real_param("equilibrate", &C::equilibrate, "max_time", &EquilibrateConfig::max_time,
                         positive, "time", "",
                         "Simulated-time budget; a system that has not met every criterion by then "
                         "is an error (non-zero exit)."));
  r.push_back(real_param("equilibrate", &C::equilibrate, "check_interval",
                         &EquilibrateConfig::check_interval, positive, "time", "",
                         "Simulated time between evaluations of the criteria."));
  r.push_back(real_param("equilibrate", &C::equilibrate, "min_msd_sigma2",
                         &EquilibrateConfig::min_msd_sigma2, non_negative, "sigma^2", "",
                         "Criterion: mean-squared displacement since the start at least this many "
                         "sigma^2 (0 disables)."));
  r.push_back(real_param("equilibrate", &C::equilibrate, "fs_k_sigma",
                         &EquilibrateConfig::fs_k_sigma, positive, "1/sigma", "k sigma",
                         "Wave number of the self-intermediate scattering function F_s(k, t), in "
                         "units of 1/sigma (structure-factor peak ~7)."));
  r.push_back(real_param("equilibrate", &C::equilibrate, "fs_threshold",
                         &EquilibrateConfig::fs_threshold, unit_half_open, "dimensionless", "",
                         "Criterion: F_s(k, t) relative to the start decayed below this value (1 "
                         "disables)."));
  r.push_back(real_param("equilibrate", &C::equilibrate, "q6_max", &EquilibrateConfig::q6_max,
                         unit_half_open, "dimensionless", "Q6",
                         "Criterion: global Steinhardt bond order Q6 below this plus three times "
                         "its value for random bond directions, sqrt(2 / bonds) (perfect fcc "
                         "0.575); flags crystal remnants (1 disables)."));
  r.push_back(real_param(
      "equilibrate", &C::equilibrate, "q6_cutoff_sigma", &EquilibrateConfig::q6_cutoff_sigma,
      RealRange{1.0, infinity, false, false}, "sigma", "",
      "Bond length cut-off of Q6 in units of sigma (first minimum of g(r) ~ 1.4)."));
  // ---- produce
  r.push_back(real_param("produce", &C::produce, "duration", &ProduceConfig::duration, positive,
                         "time", "", "Simulated time of the production run."));
  r.push_back(real_param("produce", &C::produce, "min_lag", &ProduceConfig::min_lag, positive,
                         "time", "",
                         "First lag of the log-spaced frames after each time origin (below dt_t "
                         "resolves the ballistic regime)."));
  r.push_back(int_param("produce", &C::produce, "frames_per_decade",
                        &ProduceConfig::frames_per_decade, IntRange{1, 1000}, "count", "",
                        "Log-spaced frames per decade of lag: lags min_lag 10^(j / "
                        "frames_per_decade), j = 0, 1, ..."));
  r.push_back(int_param("produce", &C::produce, "n_origins", &ProduceConfig::n_origins,
                        IntRange{1, 100000}, "count", "",
                        "Time origins t_k = k duration / n_origins (k = 0 .. n_origins - 1); each "
                        "gets a frame at t_k and at t_k + each lag up to the end of the run."));
  r.push_back(real_param("produce", &C::produce, "observable_interval",
                         &ProduceConfig::observable_interval, positive, "time", "",
                         "Simulated time between the regularly spaced frames written besides the "
                         "log-spaced ones (energies, pressure and structure are sampled there)."));
  // ---- analyse
  r.push_back(real_param("analyse", &C::analyse, "fs_k_sigma", &AnalyseConfig::fs_k_sigma, positive,
                         "1/sigma", "k sigma",
                         "Wave number of the self-intermediate scattering function F_s(k, t), in "
                         "units of 1/sigma (the thesis's 7: the main peak of S(k))."));
  r.push_back(real_param("analyse", &C::analyse, "rdf_bin_sigma", &AnalyseConfig::rdf_bin_sigma,
                         positive, "sigma", "", "Bin width of g(r) in units of sigma."));
  r.push_back(real_param("analyse", &C::analyse, "sk_max_sigma", &AnalyseConfig::sk_max_sigma,
                         non_negative, "1/sigma", "",
                         "Largest k sigma of S(k); it must stay below half the FFT grid's Nyquist "
                         "wave number, pi M / (2 L); 0 = that limit."));
  r.push_back(int_param("analyse", &C::analyse, "fft_grid", &AnalyseConfig::fft_grid,
                        IntRange{8, 1024}, "count", "M", "FFT grid points per side for S(k)."));
  r.push_back(int_param("analyse", &C::analyse, "structure_frames", &AnalyseConfig::structure_frames,
                        IntRange{1, 1000000}, "count", "",
                        "Frames, evenly picked from the trajectory, over which g(r), S(k) and Q6 "
                        "are averaged."));
  // ---- run
  r.push_back(int_param("run", &C::run, "seed", &RunConfig::seed,
                        IntRange{0, std::numeric_limits<uint64_t>::max()}, "integer", "",
                        "Seed of every random number of the run (each stage uses its own stream "
                        "derived from it); --seed overrides it."));
  r.push_back(real_param("run", &C::run, "progress_interval_s", &RunConfig::progress_interval_s,
                         positive, "wall-clock seconds", "",
                         "Interval between progress lines (one plain line each)."));
  r.push_back(real_param("run", &C::run, "checkpoint_interval_s", &RunConfig::checkpoint_interval_s,
                         positive_or_inf, "wall-clock seconds", "",
                         "Interval between periodic checkpoints of long runs (--resume continues "
                         "from the last); .inf = none."));
  return r;
}

}  // namespace edbd::cli
