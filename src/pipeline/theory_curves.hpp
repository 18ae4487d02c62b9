#pragma once
// Theory curves for the workflow's figures (the program edbd-theory): every curve is evaluated by the
// theory library (src/theory) or, for homogeneous cooling under a general rule, by
// theory/kinetic_cooling.hpp, with the physical parameters of the run config (system.radius,
// system.mass, system.kT, system.inertia_factor, system.packing_fraction, dynamics.*,
// produce.min_lag, produce.duration, analyse.fs_k_sigma, run.seed), so that plotting scripts never
// re-implement a formula. Each curve is a table whose first column is the abscissa; the column names
// are a contract with the plotting scripts (see theory_curves_help()).
#include <iosfwd>
#include <string>
#include <vector>

#include "base/table.hpp"
#include "cli/config.hpp"
#include "cli/program.hpp"

namespace edbd::pipeline {

// The curve names, in help order: equation-of-state, rdf, structure-factor, diffusion,
// free-particle, cooling, state-point.
const std::vector<std::string>& theory_curve_names();

// Multi-line description of every curve (grid, columns, conventions) for --help.
std::string theory_curves_help();

// Initial temperatures of the cooling curve.
struct CoolingStart {
  double T_tr = 0.0, T_rot = 0.0;
};

// The start of the cooling curve: system.kT for both without states; else the mean over the state
// files of T_tr = 2 E_tr / (3 N) and T_rot = 2 E_rot / (3 N) (the energies per particle of their
// velocities and spins, so that the curve starts at the simulated E per particle). Each state must
// have been made with this config's system.* values (a ConfigError names the file and the first
// differing key); unreadable files are io::IoErrors.
CoolingStart cooling_start(const cli::Config& config, const std::vector<std::string>& states);

// The table of one curve. Throws cli::UsageError for an unknown name or a curve the config does not
// allow (cooling in Brownian mode); notes (e.g. an ignored tc_time) go to `log`.
Table theory_curve(const std::string& curve, const cli::Config& config, std::ostream& log,
                   const CoolingStart& start);

// The single curves (see theory_curves_help() for grids and columns).
Table equation_of_state_curve();
Table rdf_curve(const cli::Config& config);
Table structure_factor_curve(const cli::Config& config);
Table diffusion_curve();
Table free_particle_curve(const cli::Config& config);
Table cooling_curve(const cli::Config& config, std::ostream& log, const CoolingStart& start);

// Times of the free-particle curve: 40 log-spaced points per decade from produce.min_lag to
// produce.duration (both included) united with dt_t j/20, j = 1 .. 400 (to 20 dt_t); sorted, unique.
std::vector<double> free_particle_times(const cli::Config& config);

// Times of the cooling curve: 0, produce.duration k/200 (k = 1 .. 200) and 199 log-spaced points from
// produce.min_lag below produce.duration; sorted, unique (400 unless two coincide exactly).
std::vector<double> cooling_times(const cli::Config& config);

// Monte Carlo settings of the cooling curve (theory/kinetic_cooling.hpp): table points in
// x = T_rot/(T_tr + T_rot), samples (common random numbers, seed stage_seed(run.seed,
// RunStage::theory_cooling)), RK4 steps per Enskog collision time.
inline constexpr std::size_t cooling_table_points = 81;
inline constexpr std::size_t cooling_samples = 200000;
inline constexpr double cooling_steps_per_collision = 20.0;

// The body of edbd-theory: checks that --output can be written (and is none of the states), builds
// the curve and writes it as CSV (header row, full precision, atomic). `states` (--input) are the
// start states of the cooling curve; another curve given states is a UsageError. Returns the exit
// status.
int write_theory_curve(const cli::Invocation& invocation, const std::string& curve,
                       const std::vector<std::string>& states = {});

}  // namespace edbd::pipeline
