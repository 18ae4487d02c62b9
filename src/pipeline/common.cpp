#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include "base/number_text.hpp"
#include "cli/interrupt.hpp"
#include "core/initial_state.hpp"
#include "io/atomic_file.hpp"
#include "pipeline/dynamics_engines.hpp"
#include "pipeline/stages.hpp"

namespace edbd::pipeline {

namespace {
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

io::Provenance provenance(const cli::Invocation& invocation) {
  io::Provenance p;
  p.program = invocation.program;
  p.config_yaml = invocation.config_yaml;
  p.command_line = invocation.command_line;
  p.seed = invocation.config.run.seed;
  return p;
}

namespace {

// Peak resident memory per particle of the stage programs, measured: max RSS (GNU time) of
// edbd-init, edbd-equilibrate and edbd-produce at N = 32000 and N = 256000 (phi = 0.3, 2026-12),
// the slope between them rounded up, plus the programs' own base. For equilibrate and produce the
// larger of the event-driven engine and time-stepping Brownian dynamics (dynamics.method; the
// slopes on 2026-12-21: equilibrate 842 and 907, produce 654 and 710 bytes per particle).
struct MemoryUse {
  std::string_view program;
  double bytes_per_particle;
};
constexpr MemoryUse memory_use[] = {{"edbd-init", 200}, {"edbd-equilibrate", 950}, {"edbd-produce", 750}};
constexpr double base_bytes = 64.0 * (1 << 20);

// The first number of a file such as /sys/fs/cgroup/memory.max ("max" or missing: 0).
double number_in(const char* path) {
  std::ifstream in(path);
  double x = 0.0;
  return in >> x ? x : 0.0;
}

// "MemAvailable:  123 kB" of /proc/meminfo, in bytes (0 if unknown).
double available_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0.0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024.0;
  return 0.0;
}

}  // namespace

double machine_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  double bytes = pages > 0 && page > 0 ? double(pages) * double(page) : 0.0;
  for (const char* limit : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    const double l = number_in(limit);  // a container's limit, if below the machine's memory
    if (l > 0.0 && (bytes == 0.0 || l < bytes)) bytes = l;
  }
  return bytes;
}

namespace {
// The measured use of a program, or nullptr for one that was not measured.
const MemoryUse* memory_use_of(const std::string& program) {
  for (const MemoryUse& m : memory_use)
    if (m.program == program) return &m;
  return nullptr;
}
}  // namespace

double memory_needed_bytes(const std::string& program, uint64_t n_particles) {
  const MemoryUse* m = memory_use_of(program);
  return m ? base_bytes + m->bytes_per_particle * static_cast<double>(n_particles) : 0.0;
}

void check_memory(const cli::Invocation& invocation) {
  const uint64_t n = invocation.config.system.n_particles;
  const double need = memory_needed_bytes(invocation.program, n), have = machine_memory_bytes();
  if (need == 0.0 || have == 0.0 || need <= have) return;
  const double per_particle = memory_use_of(invocation.program)->bytes_per_particle;
  const double available = available_bytes();
  throw std::runtime_error("system.n_particles = " + std::to_string(n) + " needs about " + byte_text(need) +
                           " of memory (" + std::to_string(static_cast<int>(per_particle)) +
                           " bytes per particle, as measured for " + invocation.program + "), this machine has " +
                           byte_text(have) + (available > 0.0 ? " (" + byte_text(available) + " available)" : std::string()) +
                           ": use fewer particles or a machine with more memory");
}

io::OutputLock claim_outputs(const cli::Invocation& invocation, const std::vector<io::NamedFile>& outputs,
                             std::vector<io::NamedFile> inputs) {
  if (!invocation.config_file.empty()) inputs.push_back({"--config", invocation.config_file});
  const std::string clash = io::input_as_output(outputs, inputs);
  if (!clash.empty()) throw cli::UsageError(clash + ": refusing to overwrite an input");
  io::check_output_writable(outputs.front().path);
  return io::OutputLock(outputs.front().path, invocation.program);
}

io::StateFile read_input_state(const cli::Invocation& invocation) {
  io::StateFile state = io::read_state_file(invocation.input);
  const auto& system = invocation.config.system;
  const auto& p = state.particles;
  if (p.size() != system.n_particles)
    throw cli::ConfigError(invocation.input + " holds " + std::to_string(p.size()) +
                           " particles, the config says system.n_particles = " +
                           std::to_string(system.n_particles));
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.radius[i] != system.radius || p.mass[i] != system.mass)
      throw cli::ConfigError(invocation.input + ": particle " + std::to_string(i) +
                             " has radius/mass other than system.radius/system.mass of the config");
  const double phi = sphere_volume(p) / Box(state.box_edge).volume();
  if (std::abs(phi / system.packing_fraction - 1.0) > 1e-9)
    throw cli::ConfigError(invocation.input + " is at packing fraction " + format_real(phi) +
                           ", the config says system.packing_fraction = " +
                           format_real(system.packing_fraction));
  return state;
}

io::StateFile read_checkpoint(const cli::Invocation& invocation, const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw cli::UsageError("--resume: no checkpoint " + path.string());
  io::StateFile state = io::read_state_file(path);
  if (!state.engine && !is_brownian_dynamics_checkpoint(state))
    throw cli::UsageError("--resume: " + path.string() + " is not a checkpoint");
  if (state.provenance.program != invocation.program)
    throw cli::UsageError("--resume: " + path.string() + " was written by " + state.provenance.program);
  // Wall-clock settings (progress and checkpoint intervals) may change between attempts.
  cli::Config recorded = cli::parse_config(state.provenance.config_yaml, path.string());
  recorded.run.progress_interval_s = invocation.config.run.progress_interval_s;
  recorded.run.checkpoint_interval_s = invocation.config.run.checkpoint_interval_s;
  if (!(recorded == invocation.config))
    throw cli::UsageError("--resume: " + path.string() +
                          " was written with another config or seed; resume with the same ones");
  return state;
}

Simulation start_engine(const io::StateFile& state, const SimulationOptions& options) {
  if (state.engine) return Simulation::resume(*state.engine, options);
  ParticleState particles = state.particles;
  for (double& t : particles.local_time)
    if (t != state.time) throw std::invalid_argument("state file: particles are not all at the file's time");
  return Simulation(std::move(particles), Box(state.box_edge), options);
}

std::filesystem::path checkpoint_path(const std::filesystem::path& output) {
  return std::filesystem::path(output.string() + ".checkpoint.h5");
}

Checkpointer::Checkpointer(std::filesystem::path path, double interval_wall_s)
    : path_(std::move(path)), interval_(interval_wall_s), last_(wall_seconds()) {
  io::remove_stale_temporaries(path_);
}

bool Checkpointer::due() const { return wall_seconds() - last_ >= interval_; }

void Checkpointer::write(const Simulation& sim, const io::Provenance& provenance,
                         const std::map<std::string, double>& observables,
                         const std::map<std::string, std::vector<double>>& arrays) {
  const EngineState engine = sim.checkpoint();
  io::write_state_file(path_, engine.particles, sim.box().edge, sim.time(), provenance, &engine,
                       observables, arrays);
  last_ = wall_seconds();
}

void Checkpointer::write(const bd::BrownianDynamics& sim, const io::Provenance& provenance,
                         std::map<std::string, double> observables,
                         const std::map<std::string, std::vector<double>>& arrays) {
  observables.merge(brownian_dynamics_checkpoint_observables(sim));
  io::write_state_file(path_, sim.state(), sim.box().edge, sim.time(), provenance, nullptr, observables, arrays);
  last_ = wall_seconds();
}

void stop_if_interrupted(const Checkpointer& checkpointer, const char* stage, double stage_time,
                         const std::function<void()>& save_checkpoint) {
  const int signal = cli::pending_interrupt();
  if (signal == 0) return;
  save_checkpoint();
  throw cli::Interrupted(signal, "interrupted by " + cli::signal_name(signal) + " at " + stage + " time " +
                                     format_real(stage_time) +
                                     ": checkpoint " + checkpointer.path().string() +
                                     " written; continue with --resume (exit status " +
                                     std::to_string(cli::interrupted_exit_status) + ")");
}

void Checkpointer::remove() const {
  std::filesystem::remove(path_);
  io::remove_stale_temporaries(path_);
}

}  // namespace edbd::pipeline
