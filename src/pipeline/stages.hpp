#pragma once
// The stages of the research pipeline over the engine, the I/O layer and the analysis library.
// The programs in src/tools are thin mains around these functions (parse, call, write, report).
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "bd/brownian_dynamics.hpp"
#include "cli/program.hpp"
#include "core/simulation.hpp"
#include "io/output_guard.hpp"
#include "io/provenance.hpp"
#include "io/state_file.hpp"

namespace edbd::pipeline {

// Provenance of an output file written by the invoked program.
io::Provenance provenance(const cli::Invocation& invocation);

// The start of every stage, before anything is written: `outputs` (the first is the main output,
// e.g. {"--output", t.h5md}, then files derived from it) must not be any of `inputs` or the
// --config file (a UsageError otherwise), the main output must be writable, and its lock
// (io::OutputLock, held until the returned object goes) must be free: a second run on the same
// output fails naming the first.
io::OutputLock claim_outputs(const cli::Invocation& invocation, const std::vector<io::NamedFile>& outputs,
                             std::vector<io::NamedFile> inputs);

// Memory (issue 11, item 9), before anything is allocated: the memory the invoked program needs for
// system.n_particles (memory_needed_bytes: measured bytes per particle of edbd-init,
// edbd-equilibrate and edbd-produce plus a base; 0 for other programs) against the machine's
// (machine_memory_bytes: the smallest of the physical memory, a cgroup limit and the process's
// address-space limit, RLIMIT_AS). More than the machine has is a run-time error naming both
// amounts (require_memory).
double memory_needed_bytes(const std::string& program, uint64_t n_particles);
double machine_memory_bytes();
void check_memory(const cli::Invocation& invocation);

// The run-time error "<what> needs about <need> of memory (<basis>), this machine has <bytes>
// (<limit that sets it>; <available> available): <remedy>" when need > machine_memory_bytes();
// nothing when it fits or the machine's memory is unknown.
void require_memory(const std::string& what, double need, const std::string& basis, const std::string& remedy);

// edbd-analyse's need for one trajectory of N particles and its frames, of a production with
// `origins` time origins, with the S(k) grid analyse.fft_grid (analysis_fft_bytes: its arrays):
// measured bytes per particle, per particle and kept origin frame, and per origin and frame, plus
// the base (common.cpp).
double analysis_fft_bytes(int fft_grid);
double analyse_memory_needed_bytes(uint64_t n_particles, std::size_t frames, std::size_t origins, int fft_grid);
// edbd-analyse, before any frame is read: the largest need of the trajectories (analysed one after
// the other) from their headers (N, frames) and the config (produce.n_origins, analyse.fft_grid).
void check_analyse_memory(const cli::Invocation& invocation, const std::vector<std::string>& trajectories);

// Stage 1: the initial configuration of the config (FCC, random insertion or compression),
// Maxwell-Boltzmann velocities and random orientations, all from the init stage seed.
io::StateFile initial_state(const cli::Invocation& invocation);

// edbd-init: writes initial_state() to the output. Returns the exit status.
int init(const cli::Invocation& invocation);

// edbd-export: the input trajectory as extended XYZ (io/extxyz.hpp). Returns the exit status.
int export_xyz(const cli::Invocation& invocation);

// Reads a state file and checks that it matches the config's system (N, radii, masses): a
// mismatch means the wrong input was given.
io::StateFile read_input_state(const cli::Invocation& invocation);

// The checkpoint of an interrupted run of the same program, config and seed (--resume).
io::StateFile read_checkpoint(const cli::Invocation& invocation, const std::filesystem::path& path);

// A fresh engine at the input state (all particles at one time), or the checkpointed engine.
Simulation start_engine(const io::StateFile& state, const SimulationOptions& options);

// Writes checkpoints at a fixed wall-clock interval (atomic, so a kill never damages one).
class Checkpointer {
 public:
  Checkpointer(std::filesystem::path path, double interval_wall_s);
  const std::filesystem::path& path() const { return path_; }
  bool due() const;
  void write(const Simulation& sim, const io::Provenance& provenance,
             const std::map<std::string, double>& observables,
             const std::map<std::string, std::vector<double>>& arrays);
  // A Brownian dynamics checkpoint: the particles plus its step and counters as observables.
  void write(const bd::BrownianDynamics& sim, const io::Provenance& provenance,
             std::map<std::string, double> observables, const std::map<std::string, std::vector<double>>& arrays);
  void remove() const;

 private:
  std::filesystem::path path_;
  double interval_;
  double last_;
};

// A safe point of a checkpointed run: after SIGTERM/SIGINT (cli/interrupt.hpp) runs
// save_checkpoint and throws cli::Interrupted naming the checkpoint and the time reached
// ("production time 37.5": stage "production", stage_time 37.5); otherwise does nothing.
void stop_if_interrupted(const Checkpointer& checkpointer, const char* stage, double stage_time,
                         const std::function<void()>& save_checkpoint);

// Path of the checkpoint belonging to an output path.
std::filesystem::path checkpoint_path(const std::filesystem::path& output);

// Stage 2: Newtonian (or production-dynamics) run until the equilibration criterion holds:
// MSD above min_msd_sigma2 sigma^2, F_s(k sigma = fs_k_sigma) below fs_threshold, and the
// global Q6 below q6_max (no crystal remnants). Returns the exit status (0 = equilibrated).
int equilibrate(const cli::Invocation& invocation);

// Stage 3: production run writing an H5MD trajectory on log-spaced frames from several time
// origins, with energies and pressure. Returns the exit status.
// stop_after: production time after which the run writes its checkpoint and exits with status 0
// (a segment for a batch job's wall-time limit); --resume continues it, and the trajectory is
// bitwise that of an uninterrupted run. Infinity = run to the end.
// restart (a batch job that may be a retry): continue from the output's checkpoint when it is one
// of this program, config and seed, else start from the input (a checkpoint of another config,
// left by an earlier attempt, is then replaced).
int produce(const cli::Invocation& invocation, double stop_after = std::numeric_limits<double>::infinity(),
            bool restart = false);

// Stage 4: analysis of one or several trajectories of the same state point (ensemble mode):
// energies, MSD, <P1>, <P2>, F_s, alpha_2, g(r), S(k), pressure, Q6 and the fitted D_t, D_r;
// an HDF5 results file plus one CSV per table. Returns the exit status. The trajectories must be one
// ensemble of the analysis config: made by edbd-produce with its values of every parameter both
// stages read (system, dynamics, produce), each with its own seed and none given twice; otherwise
// a ConfigError (UsageError for a file given twice) naming the two files and the first differing key.
int analyse(const cli::Invocation& invocation, const std::vector<std::string>& trajectories);

// Time origins of the production run (the same arithmetic as its frame schedule).
std::vector<double> production_origins(const cli::ProduceConfig& produce, double start);

// Frame times of the production run: for each origin k duration / n_origins, the origin and
// log-spaced lags min_lag 10^(j / frames_per_decade) below the end; sorted, unique.
std::vector<double> production_frame_times(const cli::ProduceConfig& produce, double start);

}  // namespace edbd::pipeline
