#pragma once
// The plan of a workflow config, made before any job runs (edbd-config --check): every point's
// merged parameter set checked against the parameter registry, the parameters each stage of the
// point reads (cli/stage_parameters.hpp), and the work of each stage, the inputs of the
// workflow's cost model (workflow/cost_model.yaml).
#include <iosfwd>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cli/config.hpp"

namespace edbd::pipeline {

// One point as the workflow names it, with its parameters as --set text ("section.key" -> value)
// and, for the error messages, where in the workflow config each parameter was set.
struct PointParameters {
  std::string label;  // e.g. "study smooth_phi_series, point packing_fraction-0.45"
  std::vector<std::pair<std::string, std::string>> parameters;
  std::map<std::string, std::string> origins;  // "section.key" -> e.g. "studies.free_particle.vary"
};

// The work of one point's stages for one system: counts that set the wall time of its jobs.
struct StageWork {
  double produce_duration = 0;       // produce.duration (the segments' ends are fractions of it)
  double init_particles = 0;         // N
  double init_compression = 0;       // N times the integral of g_CS over the compression's phi range, over the growth rate
  double equilibrate_time = 0;       // estimated equilibration time (until the MSD criterion)
  double equilibrate_events = 0;     // collisions (and redraws) of it, N per particle rate
  double equilibrate_particle_steps = 0;  // brownian-dynamics equilibration: N times its steps
  double equilibrate_pair_steps = 0;      // ... times the Verlet-list partners per particle
  double produce_events = 0;         // collisions and redraws of the production run (event-driven)
  double produce_particle_steps = 0;  // brownian-dynamics production: N duration / bd_time_step
  double produce_pair_steps = 0;      // ... times the Verlet-list partners per particle
  double produce_frame_particles = 0;  // frames written times N
  double analyse_frame_particles = 0;  // frames read times N (MSD, F_s, <P_l> over lags)
  double analyse_structure = 0;        // structure frames times (N + FFT grid points)
};

struct PointPlan {
  std::string label;
  cli::Config config;
  std::map<std::string, std::vector<std::string>> stage_parameters;  // stage -> sections, keys
  StageWork work;
};

// Reads the points file (YAML or JSON: a list of {label, parameters: {section.key: value},
// origins: {section.key: where}}); plan_point sets a point's parameters over the defaults and
// validates the whole config. Throws cli::ConfigError "<label>: <key> = <value> (set in
// <origin>): <problem>" (a cross-key rule: "<label>: <problem> (<key> set in <origin>)") for an
// invalid point, or a file error.
std::vector<PointParameters> read_points(const std::string& path);
PointPlan plan_point(const PointParameters& point);

// The estimated work of each stage (rates from Enskog theory with the Carnahan-Starling contact
// value, physics.md sec. 7; the equilibration lasts until MSD = min_msd_sigma2 sigma^2 at the
// Enskog diffusion coefficient, in whole check intervals, at most max_time).
StageWork stage_work(const cli::Config& config);

// The plans as JSON: {"points": [{"label", "stages": {stage: [...]}, "work": {...}}]}.
void write_plans_json(std::ostream& out, const std::vector<PointPlan>& plans);
// The stage table as YAML text (stage: list of parameters with their condition and meaning).
void write_stage_table(std::ostream& out);

}  // namespace edbd::pipeline
