#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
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
#include "io/h5md.hpp"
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

// edbd-analyse, per trajectory (the systems of an ensemble are analysed one after the other, so
// the largest counts): its frames are read one at a time; the time correlations keep a frame
// (positions and axes) while later frames still pair with it, in the production schedule's exact
// lags an origin frame until the end; the lag plan holds every (origin, later frame) pair while it
// is built; the S(k) grids are allocated whole (analysis_fft_bytes). Measured (GNU time, max RSS,
// phi = 0.3, produce.duration = 1, min_lag = 0.1, observable_interval = 0.1, 2026-12-24; MiB):
//   N       origins  frames  fft_grid  structure_frames  max RSS
//   1000    4        42      8         3                 21.3
//   8000    4        42      8         3                 23.0
//   32000   4        42      8         3                 32.1
//   64000   4        42      8         3                 44.2
//   8000    64       493     8         3                 48.6
//   32000   16       131     8         3                 47.3
//   32000   64       493     8         3                 124.2
//   2000    256      1939    8         3                 49.0
//   200     1000     6847    8         3                 212.6
//   200     2000     13724   8         3                 790.8
//   16000   4        122     64        50                34.7
//   64000   4        122     64        50                59.3
//   64000   16       449     64        50                76.5
//   1000    4        42      256       3                 534.4  (the grids: 514.0)
// Per particle 395 bytes (N = 32000 to 64000 at 4 origins, 192 of them the 4 kept frames) and 537
// with 50 structure frames (g(r), S(k) and the Q6 of each frame: 13 complex q6m per particle):
// 400 without the kept frames; per particle and kept origin frame 41 to 56 (48: a position and an
// axis); per origin and frame 27.9 and 28.7 (1000 and 2000 origins at N = 200, less the base and
// the kept frames). Rounded up (with the base, the model is 1.1 to 3.0 times each row above):
constexpr double analyse_bytes_per_particle = 400, analyse_bytes_per_kept_frame_particle = 64,
                 analyse_bytes_per_origin_frame = 32;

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

// The memory a run may use and what sets it: the physical memory, or a lower limit (its name).
struct MachineMemory {
  double bytes = 0.0;  // 0 if unknown
  std::string limit;   // "" for the physical memory
};

MachineMemory machine_memory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  MachineMemory m{pages > 0 && page > 0 ? double(pages) * double(page) : 0.0, ""};
  const auto lower = [&](double limit, const char* name) {
    if (limit > 0.0 && (m.bytes == 0.0 || limit < m.bytes)) m = {limit, name};
  };
  for (const char* limit : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"})
    lower(number_in(limit), "the cgroup limit");  // a container's or a batch job's
  // The address-space limit (ulimit -v, set by batch systems too): allocations beyond it fail.
  struct rlimit as {};
  if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY)
    lower(static_cast<double>(as.rlim_cur), "the address-space limit, ulimit -v");
  return m;
}

}  // namespace

double machine_memory_bytes() { return machine_memory().bytes; }

void require_memory(const std::string& what, double need, const std::string& basis, const std::string& remedy) {
  const MachineMemory have = machine_memory();
  if (need == 0.0 || have.bytes == 0.0 || need <= have.bytes) return;
  const double available = available_bytes();
  std::string notes = have.limit;
  if (available > 0.0) notes += (notes.empty() ? "" : "; ") + byte_text(available) + " available";
  throw std::runtime_error(what + " needs about " + byte_text(need) + " of memory (" + basis +
                           "), this machine has " + byte_text(have.bytes) +
                           (notes.empty() ? std::string() : " (" + notes + ")") + ": " + remedy);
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
  const MemoryUse* m = memory_use_of(invocation.program);
  if (!m) return;
  require_memory("system.n_particles = " + std::to_string(n), memory_needed_bytes(invocation.program, n),
                 std::to_string(static_cast<int>(m->bytes_per_particle)) + " bytes per particle, as measured for " +
                     invocation.program,
                 "use fewer particles or a machine with more memory");
}

double analysis_fft_bytes(int fft_grid) {
  const double m = fft_grid;  // two grids (interlaced): M^3 reals and M^2 (M/2 + 1) complex modes each
  return 2.0 * (m * m * m * sizeof(double) + m * m * (fft_grid / 2 + 1) * 2.0 * sizeof(double));
}

double analyse_memory_needed_bytes(uint64_t n_particles, std::size_t frames, std::size_t origins, int fft_grid) {
  const double n = static_cast<double>(n_particles), kept = static_cast<double>(std::min(frames, origins));
  return base_bytes + n * (analyse_bytes_per_particle + analyse_bytes_per_kept_frame_particle * kept) +
         analyse_bytes_per_origin_frame * static_cast<double>(origins) * static_cast<double>(frames) +
         analysis_fft_bytes(fft_grid);
}

void check_analyse_memory(const cli::Invocation& invocation, const std::vector<std::string>& trajectories) {
  const cli::Config& config = invocation.config;
  const int grid = static_cast<int>(config.analyse.fft_grid);
  const std::size_t origins = config.produce.n_origins;
  double need = 0.0;
  std::string largest;
  for (const std::string& path : trajectories) {
    const io::H5mdReader reader(path);
    const double bytes = analyse_memory_needed_bytes(reader.size(), reader.frames(), origins, grid);
    if (bytes > need)
      need = bytes, largest = path + " (" + std::to_string(reader.size()) + " particles, " +
                              std::to_string(reader.frames()) + " frames, " + std::to_string(origins) + " time origins)";
  }
  const auto count = [](double x) { return std::to_string(static_cast<int>(x)); };
  require_memory(largest, need,
                 count(analyse_bytes_per_particle) + " bytes per particle, " + count(analyse_bytes_per_kept_frame_particle) +
                     " per particle and time origin, " + count(analyse_bytes_per_origin_frame) +
                     " per time origin and frame, as measured for " + invocation.program + ", and " +
                     byte_text(analysis_fft_bytes(grid)) + " for the S(k) grids of analyse.fft_grid = " +
                     std::to_string(grid),
                 "lower analyse.fft_grid or use a machine with more memory");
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
