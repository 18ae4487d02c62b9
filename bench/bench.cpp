// edbd benchmark program: one machine-readable line per case, key=value pairs.
// Cases (issue "engine"): (a) N = 1372 at phi = 0.494, (b) N = 1e5 at phi = 0.45,
// (c) cost per collision for N = 1e3 .. 1e6 at phi = 0.45; all Newtonian smooth elastic, timed
// after equilibrating away from the FCC lattice. Usage: edbd-bench [case ...] (default: all).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <malloc.h>
#include <unistd.h>

#include <filesystem>

#include "cli/config.hpp"
#include "core/compression.hpp"
#include "core/growth_compression.hpp"
#include "core/initial_state.hpp"
#include "io/h5md.hpp"
#include "pipeline/stages.hpp"
#include "core/random.hpp"
#include "core/random_batch.hpp"
#include "core/simulation.hpp"
#include "core/version.hpp"
#include "bd/brownian_dynamics.hpp"

namespace {

using namespace edbd;

double g_skin = SimulationOptions{}.neighbour_skin;  // --skin overrides, for tuning
double g_brownian_time = 1000.0;                     // --brownian-time overrides
double g_growth_rate = 0.02;                         // --growth-rate overrides (d sigma/dt / sqrt(kT/m))

// Resident set size of this process now (Linux /proc/self/statm), 0 where unknown.
double resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0.0;
  long total = 0, resident = 0;
  const int got = std::fscanf(f, "%ld %ld", &total, &resident);
  std::fclose(f);
  return got == 2 ? static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) : 0.0;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of the calling thread (robust on a shared machine).
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Smallest FCC size 4 n^3 >= n_target.
std::size_t fcc_size(std::size_t n_target) {
  std::size_t n = 1;
  while (4 * n * n * n < n_target) ++n;
  return 4 * n * n * n;
}

Simulation newtonian_system(std::size_t n, double phi, uint64_t seed) {
  ParticleState s = ParticleState::uniform(n, 1.0, 1.0, 0.4);
  const Box box = place_on_fcc_lattice(s, phi, seed);
  assign_maxwell_boltzmann(s, 1.0, seed + 1);
  assign_random_orientations(s, seed + 2);
  SimulationOptions options;
  options.neighbour_skin = g_skin;
  return Simulation(std::move(s), box, options);
}

void newtonian_case(const char* name, std::size_t n_target, double phi,
                    double equilibration_per_particle, double timed_per_particle) {
  const std::size_t n = fcc_size(n_target);
  // Freed memory of the cases before stays resident in malloc's heap and would be reused
  // unseen: without the trim, c_scaling_1e6 after the smaller cases showed 230.6 B per particle
  // instead of its 258 alone.
  ::malloc_trim(0);
  const double rss0 = resident_bytes();
  Simulation sim = newtonian_system(n, phi, 42);
  const auto eq0 = std::chrono::steady_clock::now();
  sim.run_collisions(static_cast<uint64_t>(equilibration_per_particle * n));
  const double eq_wall = seconds_since(eq0);
  sim.reset_counters();
  const auto t0 = std::chrono::steady_clock::now();
  sim.run_collisions(static_cast<uint64_t>(timed_per_particle * n));
  const double wall = seconds_since(t0);
  const double rss = resident_bytes() - rss0;  // the simulation's pages (the start state is freed)
  const auto& c = sim.counters();
  const double per_collision_ns = 1e9 * wall / c.collisions;
  std::printf(
      "case=%s N=%zu phi=%.3f collisions=%llu wall_s=%.3f collisions_per_s=%.4g "
      "ns_per_collision=%.1f bytes_per_particle=%.1f list_rebuilds_per_collision=%.3f "
      "skin=%.2f stale_per_collision=%.3f pair_checks_per_collision=%.1f equilibration_wall_s=%.2f "
      "rss_bytes_per_particle=%.1f contact_kernel=%s version=%s\n",
      name, n, phi, static_cast<unsigned long long>(c.collisions), wall, c.collisions / wall,
      per_collision_ns, static_cast<double>(sim.memory_bytes()) / n,
      static_cast<double>(c.list_rebuilds) / c.collisions,
      g_skin, static_cast<double>(c.stale_events) / c.collisions,
      static_cast<double>(c.pair_checks) / c.collisions, eq_wall, rss / n, contact_kernels().name, version);
  std::fflush(stdout);
}

// Same number of normals as the thesis run draws, and nothing else: the floor of any EDBD code.
double random_number_floor_seconds(std::size_t n, double t_total, double dt_t, double dt_r) {
  const auto redraws_t = static_cast<uint64_t>(t_total / dt_t);
  const auto redraws_r = static_cast<uint64_t>(t_total / dt_r);
  const auto t0 = std::chrono::steady_clock::now();
  double sink = 0.0;
  for (uint64_t k = 0; k < redraws_t + redraws_r; ++k)
    for (uint32_t i = 0; i < n; ++i) {
      RandomStream rng(7, make_stream_id(RandomPurpose::general, k), i);
      sink += rng.normal() + rng.normal() + rng.normal();
    }
  const double wall = seconds_since(t0);
  if (sink == 12345.678) std::printf("#\n");  // keep the loop
  return wall;
}

// The batched normals of the Brownian redraws alone (random_batch.hpp): ns per particle triple,
// the kernel the engine uses, on N-particle redraws; thread CPU time, best of 5 rounds.
double ns_per_normal_triple(uint32_t n) {
  constexpr uint64_t redraws = 1000;
  std::vector<double> out(3 * std::size_t{n});
  double best = infinity, sink = 0.0;
  for (int round = 0; round < 5; ++round) {
    const double c0 = thread_cpu_seconds();
    for (uint64_t k = 0; k < redraws; ++k) {
      normal_triples(7, make_stream_id(RandomPurpose::general, k), 0, n, out.data());
      sink += out[3 * (k % n)];
    }
    best = std::min(best, thread_cpu_seconds() - c0);
  }
  if (sink == 12345.678) std::printf("#\n");  // keep the loop
  return 1e9 * best / (static_cast<double>(redraws) * n);
}

// The thesis's standard system: N = 1372, a = 1, phi = 0.494, dt_t = 0.01, dt_r = 0.003,
// Coulomb friction mu = 0.5, simulated to t_total; plus the same with a smooth rule and no
// rotational bath, to split the cost.
void thesis_brownian_case(double t_total) {
  const std::size_t n = 1372;
  const double phi = 0.494, dt_t = 0.01, dt_r = 0.003;
  auto run = [&](const CollisionRule& rule, double rotational_interval, SimulationCounters& counters) {
    ParticleState s = ParticleState::uniform(n, 1.0, 1.0, 0.4);
    const Box box = place_on_fcc_lattice(s, phi, 42);
    assign_maxwell_boltzmann(s, 1.0, 43);
    assign_random_orientations(s, 44);
    SimulationOptions options;
    options.rule = rule;
    options.translational_redraw_interval = dt_t;
    options.rotational_redraw_interval = rotational_interval;
    options.seed = 45;
    options.neighbour_skin = g_skin;
    Simulation sim(std::move(s), box, options);
    const auto t0 = std::chrono::steady_clock::now();
    sim.run_until(t_total);
    counters = sim.counters();
    return seconds_since(t0);
  };
  SimulationCounters full{}, smooth{};
  const double wall = run(coulomb_rule(0.5, 1.0), dt_r, full);
  const double wall_smooth = run(SmoothRule{}, infinity, smooth);
  const double floor = random_number_floor_seconds(n, t_total, dt_t, dt_r);
  const double triple_ns = ns_per_normal_triple(static_cast<uint32_t>(n));
  std::printf(
      "case=d_thesis_brownian N=%zu phi=%.3f t=%.0f dt_t=%g dt_r=%g rule=coulomb mu=0.5 wall_s=%.2f "
      "wall_s_smooth_translational_only=%.2f random_floor_s=%.2f ns_per_normal_triple=%.2f "
      "normal_triples_kernel=%s collisions=%llu "
      "collisions_per_s=%.4g predictions=%llu pair_checks=%llu redraws=%llu version=%s\n",
      n, phi, t_total, dt_t, dt_r, wall, wall_smooth, floor, triple_ns, normal_triples_variant().name,
      static_cast<unsigned long long>(full.collisions), full.collisions / wall,
      static_cast<unsigned long long>(full.predictions), static_cast<unsigned long long>(full.pair_checks),
      static_cast<unsigned long long>(full.translational_redraws), version);
  std::fflush(stdout);
}

// Analysis speed: all observables of 1000 frames of 1372 particles (issue "analysis program").
void analysis_case() {
  const std::size_t n = 1372, frames = 1000;
  const double phi = 0.3, duration = 100.0;
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("edbd-bench-" + std::to_string(::getpid()) + ".h5md");
  {
    Simulation sim = newtonian_system(n, phi, 7);
    sim.run_collisions(20 * n);
    io::H5mdSetup setup;
    setup.species.assign(n, 0), setup.radius.assign(n, 1.0), setup.mass.assign(n, 1.0);
    setup.extra_observables = {"collision_virial", "collisions"};
    io::H5mdWriter writer(path, setup);
    const double t0 = sim.time(), w0 = sim.counters().virial;
    for (std::size_t f = 0; f < frames; ++f) {
      sim.run_until(t0 + duration * static_cast<double>(f) / frames);
      const ParticleState s = sim.snapshot();
      io::H5mdFrame frame;
      frame.step = static_cast<int64_t>(f), frame.time = sim.time() - t0, frame.box_edge = sim.box().edge;
      frame.position = s.position, frame.image = s.image, frame.velocity = s.velocity;
      frame.orientation = s.orientation;
      frame.translational_kinetic_energy = sim.translational_kinetic_energy() / n;
      frame.rotational_kinetic_energy = sim.rotational_kinetic_energy() / n;
      frame.extra_observables = {{"collision_virial", sim.counters().virial - w0},
                                 {"collisions", static_cast<double>(sim.counters().collisions)}};
      writer.write_frame(frame);
    }
    writer.close();
  }
  cli::Invocation inv;
  inv.program = "edbd-bench";
  inv.config.system.n_particles = n;
  inv.config.system.packing_fraction = phi;
  inv.config.dynamics.mode = cli::DynamicsMode::newtonian;
  inv.config.produce.duration = duration;
  inv.config.analyse.structure_frames = frames;
  inv.quiet = true;
  inv.output = (std::filesystem::temp_directory_path() / ("edbd-bench-" + std::to_string(::getpid()) + ".results.h5")).string();
  const auto t0 = std::chrono::steady_clock::now();
  pipeline::analyse(inv, {path.string()});
  const double wall = seconds_since(t0);
  std::printf("case=e_analysis N=%zu frames=%zu phi=%.3f observables=all structure_frames=%zu wall_s=%.2f "
              "frames_per_s=%.4g version=%s\n",
              n, frames, phi, frames, wall, frames / wall, version);
  const std::filesystem::path stem = std::filesystem::path(inv.output).replace_extension();
  for (const char* t : {"energies", "dynamics", "rdf", "structure_factor"})
    std::filesystem::remove(stem.string() + "." + t + ".csv");
  std::filesystem::remove(inv.output);
  std::filesystem::remove(path);
  std::fflush(stdout);
}

// Time-stepping Brownian dynamics (src/bd, issue 13): N = 1372 pseudo hard spheres at phi_eff = 0.45
// (kT = 1.5 epsilon), Leimkuhler-Matthews at dt = 1e-5 sigma^2/D_0, rotation with
// D_r = 3 D_0 / sigma^2, from a hard-sphere fluid of the event-driven engine. Interleaved with the
// random-number floor (the same batches of normals drawn alone), three rounds; the best round's
// rates, in wall time and in this thread's CPU time (the machine may be shared).
void brownian_dynamics_case() {
  const std::size_t n = 1372;
  const double phi = 0.45, radius = 0.5, D = 1.0, sigma = 2.0 * radius, dt = 1e-5 * sigma * sigma / D;
  const uint64_t steps = 4000;
  ParticleState s = ParticleState::uniform(n, radius, 1.0, 0.4);
  const Box box = place_on_fcc_lattice(s, phi, 42);
  assign_maxwell_boltzmann(s, 1.0, 43);
  assign_random_orientations(s, 44);
  {
    Simulation hs(std::move(s), box, SimulationOptions{});
    hs.run_collisions(300 * n);
    s = hs.snapshot();
  }
  bd::BrownianOptions o;
  o.potential = bd::pseudo_hard_sphere(1.0 / 1.5, 1.0);
  o.kT = 1.0;
  o.time_step = dt;
  o.integrator = bd::Integrator::leimkuhler_matthews;
  o.translational_diffusion.assign(n, D);
  o.rotational_diffusion.assign(n, 3.0 * D / (sigma * sigma));
  o.seed = 45;
  bd::BrownianDynamics sim(std::move(s), box, o);
  sim.run_steps(200);
  double best_wall = infinity, best_cpu = infinity, floor_wall = infinity, floor_cpu = infinity, sink = 0.0;
  sim.reset_counters();
  for (int round = 0; round < 3; ++round) {
    auto w0 = std::chrono::steady_clock::now();
    double c0 = thread_cpu_seconds();
    sim.run_steps(steps);
    best_wall = std::min(best_wall, seconds_since(w0)), best_cpu = std::min(best_cpu, thread_cpu_seconds() - c0);
    w0 = std::chrono::steady_clock::now(), c0 = thread_cpu_seconds();
    for (uint64_t k = 0; k < steps; ++k)
      for (uint32_t i = 0; i < n; ++i) {
        RandomStream rng(7, make_stream_id(RandomPurpose::brownian_displacement, k), i);
        sink += rng.normal() + rng.normal() + rng.normal() + rng.normal() + rng.normal() + rng.normal();
      }
    floor_wall = std::min(floor_wall, seconds_since(w0)), floor_cpu = std::min(floor_cpu, thread_cpu_seconds() - c0);
  }
  if (sink == 12345.678) std::printf("#\n");  // keep the loop
  const double particle_steps = static_cast<double>(n) * static_cast<double>(steps);
  const auto& c = sim.counters();
  std::printf(
      "case=g_bd_1372_phi0.45 N=%zu phi_eff=%.2f potential=pseudo_hard_sphere integrator=leimkuhler_matthews "
      "dt=%g rotation=1 steps_per_round=%llu wall_s=%.3f cpu_s=%.3f particle_steps_per_s=%.4g "
      "particle_steps_per_cpu_s=%.4g random_floor_particle_steps_per_cpu_s=%.4g bd_over_random_floor=%.2f "
      "list_rebuilds_per_step=%.3f skin=%.2f Z=%.3f version=%s\n",
      n, phi, dt, static_cast<unsigned long long>(steps), best_wall, best_cpu, particle_steps / best_wall,
      particle_steps / best_cpu, particle_steps / floor_cpu, best_cpu / floor_cpu,
      static_cast<double>(c.list_rebuilds) / static_cast<double>(c.steps), o.neighbour_skin,
      1.0 + c.virial_sum / (3.0 * static_cast<double>(n) * o.kT * static_cast<double>(c.steps)), version);
  std::fflush(stdout);
}

// Compression (issue "engine", item 3): N = 1372 spheres from a random insertion at phi = 0.2 to
// phi_target, by event-driven growth (compress_by_growth, the init stage's method, at growth rate
// d sigma/dt = rate sqrt(kT/m)) and, in the same run as the baseline, by the former alternation of
// Newtonian runs and box shrinks limited by the closest pair (compress). Same start for both.
void compression_case(const char* name, std::size_t n, double phi_target, double rate, bool baseline) {
  ParticleState start = ParticleState::uniform(n, 1.0, 1.0, 0.4);
  const Box box = place_randomly(start, 0.2, 42);
  assign_maxwell_boltzmann(start, 1.0, 43);
  ParticleState grown = start;
  GrowthCompressionOptions o;
  o.growth_rate = growth_rate_for(grown, 1.0, rate);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const GrowthCompressionResult r = compress_by_growth(grown, box, phi_target, o);
  const double wall = seconds_since(t0);
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  double wall_old = std::nan("");
  unsigned long long steps_old = 0;
  double cpu_old = std::nan("");
  if (baseline) {
    ParticleState shrunk = start;
    const auto t1 = std::chrono::steady_clock::now();
    const std::clock_t c1 = std::clock();
    steps_old = compress(shrunk, box, phi_target).steps;
    wall_old = seconds_since(t1);
    cpu_old = static_cast<double>(std::clock() - c1) / CLOCKS_PER_SEC;
  }
  std::printf(
      "case=%s N=%zu phi_start=0.200 phi=%.3f growth_rate_over_thermal=%g wall_s=%.3f cpu_s=%.3f "
      "collisions=%llu collisions_per_s=%.4g rescales=%llu list_epochs=%llu wall_s_old=%.3f cpu_s_old=%.3f "
      "steps_old=%llu ratio_new_over_old=%.4f cpu_ratio_new_over_old=%.4f version=%s\n",
      name, n, phi_target, rate, wall, cpu, static_cast<unsigned long long>(r.collisions), r.collisions / wall,
      static_cast<unsigned long long>(r.rescales), static_cast<unsigned long long>(r.list_epochs), wall_old,
      cpu_old, steps_old, wall / wall_old, cpu / cpu_old, version);
  std::fflush(stdout);
}

// Particle order (README "Locality"): N = 256000 at phi = 0.45 from the FCC start, its ids
// shuffled (the order random insertion used to leave) or the shuffled state sorted along the
// Z-curve again (sort_along_z_curve, what edbd-init does), run alternately (shuffled, sorted,
// sorted, shuffled); ns per collision of each order (the mean of its two runs) and their ratio.
void order_case() {
  const std::size_t n = 256000;
  double ns[2] = {0.0, 0.0};
  for (const bool sorted : {false, true, true, false}) {
    ::malloc_trim(0);
    ParticleState s = ParticleState::uniform(n, 1.0, 1.0, 0.4);
    const Box box = place_on_fcc_lattice(s, 0.45, 42);
    assign_maxwell_boltzmann(s, 1.0, 43);
    std::vector<uint32_t> order(n);
    for (uint32_t i = 0; i < n; ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), std::mt19937_64(44));
    renumber_particles(s, order);
    if (sorted) sort_along_z_curve(s, box);
    SimulationOptions options;
    options.neighbour_skin = g_skin;
    Simulation sim(std::move(s), box, options);
    sim.run_collisions(5 * n);
    sim.reset_counters();
    const auto t0 = std::chrono::steady_clock::now();
    sim.run_collisions(10 * n);
    ns[sorted] += 0.5e9 * seconds_since(t0) / static_cast<double>(sim.counters().collisions);
  }
  std::printf("case=i_order_256000_phi0.45 N=%zu phi=0.450 ns_per_collision_shuffled=%.1f ns_per_collision=%.1f "
              "ratio_sorted_over_shuffled=%.3f version=%s\n", n, ns[0], ns[1], ns[1] / ns[0], version);
  std::fflush(stdout);
}

bool wanted(const std::vector<std::string>& cases, const std::string& name) {
  if (cases.empty()) return true;
  for (const auto& c : cases)
    if (name.rfind(c, 0) == 0) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> cases;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--help") || !std::strcmp(argv[k], "-h")) {
      std::printf("usage: edbd-bench [--skin fraction] [--brownian-time t] [--growth-rate r] [case-prefix ...]\ncases: a_1372_phi0.494 b_1e5_phi0.45 "
                  "c_scaling_1e3 c_scaling_1e4 c_scaling_1e5 c_scaling_1e6 d_thesis_brownian e_analysis g_bd_1372_phi0.45 "
                  "h_compress_1372_phi0.494 h_compress_1e5_phi0.58 i_order_256000_phi0.45\n");
      return 0;
    }
    if (!std::strcmp(argv[k], "--brownian-time") && k + 1 < argc) {
      g_brownian_time = std::atof(argv[++k]);
      continue;
    }
    if (!std::strcmp(argv[k], "--growth-rate") && k + 1 < argc) {
      g_growth_rate = std::atof(argv[++k]);
      continue;
    }
    if (!std::strcmp(argv[k], "--skin") && k + 1 < argc) {
      g_skin = std::atof(argv[++k]);
      continue;
    }
    cases.emplace_back(argv[k]);
  }
  if (wanted(cases, "a_1372_phi0.494")) newtonian_case("a_1372_phi0.494", 1372, 0.494, 50, 400);
  if (wanted(cases, "b_1e5_phi0.45")) newtonian_case("b_1e5_phi0.45", 100000, 0.45, 20, 50);
  const std::size_t sizes[] = {1000, 10000, 100000, 1000000};
  const char* names[] = {"c_scaling_1e3", "c_scaling_1e4", "c_scaling_1e5", "c_scaling_1e6"};
  for (int k = 0; k < 4; ++k)
    if (wanted(cases, names[k])) newtonian_case(names[k], sizes[k], 0.45, 20, k < 3 ? 50 : 20);
  if (wanted(cases, "d_thesis_brownian")) thesis_brownian_case(g_brownian_time);
  if (wanted(cases, "e_analysis")) analysis_case();
  if (wanted(cases, "g_bd_1372_phi0.45")) brownian_dynamics_case();
  if (wanted(cases, "h_compress_1372_phi0.494")) compression_case("h_compress_1372_phi0.494", 1372, 0.494, g_growth_rate, true);
  if (wanted(cases, "h_compress_1e5_phi0.58")) compression_case("h_compress_1e5_phi0.58", 100000, 0.58, g_growth_rate, false);
  if (wanted(cases, "i_order_256000_phi0.45")) order_case();
  return 0;
}
