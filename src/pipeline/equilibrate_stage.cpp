#include <cmath>
#include <sstream>

#include "analysis/bond_order.hpp"
#include "analysis/displacements.hpp"
#include "base/number_text.hpp"
#include "pipeline/dynamics_engines.hpp"
#include "pipeline/stages.hpp"

namespace edbd::pipeline {

namespace {

template <class Engine>
std::vector<Vec3> unwrapped_positions(const Engine& sim) {
  std::vector<Vec3> r(sim.size());
  for (uint32_t i = 0; i < sim.size(); ++i) r[i] = sim.unwrapped_position(i);
  return r;
}

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  for (const Vec3& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

std::vector<Vec3> unflatten(const std::vector<double>& v) {
  std::vector<Vec3> out;
  for (std::size_t k = 0; k + 2 < v.size(); k += 3) out.emplace_back(v[k], v[k + 1], v[k + 2]);
  return out;
}

// The monitor series of the equilibration criterion, kept across checkpoints.
struct Monitor {
  std::vector<double> time, msd_sigma2, fs, q6, solid_fraction;
  std::map<std::string, std::vector<double>> arrays() const {
    return {{"monitor_time", time}, {"monitor_msd_sigma2", msd_sigma2}, {"monitor_fs", fs},
            {"monitor_q6", q6}, {"monitor_solid_fraction", solid_fraction}};
  }
  static Monitor from(const std::map<std::string, std::vector<double>>& a) {
    const auto get = [&](const char* name) {
      const auto it = a.find(name);
      if (it == a.end()) throw std::invalid_argument(std::string("checkpoint lacks ") + name);
      return it->second;
    };
    return {get("monitor_time"), get("monitor_msd_sigma2"), get("monitor_fs"), get("monitor_q6"),
            get("monitor_solid_fraction")};
  }
};

// The equilibration loop, for either engine (pipeline/dynamics_engines.hpp).
template <class Engine>
int run_equilibration(const cli::Invocation& invocation, Engine& sim, const io::StateFile& start,
                      Checkpointer& checkpointer) {
  const cli::Config& config = invocation.config;
  const auto& criterion = config.equilibrate;
  const io::Provenance prov = provenance(invocation);
  const double sigma = 2.0 * config.system.radius;
  const double k = criterion.fs_k_sigma / sigma;
  Monitor monitor;
  std::vector<Vec3> reference = unwrapped_positions(sim);
  double t_start = sim.time();
  if (invocation.resume) {
    monitor = Monitor::from(start.observable_arrays);
    reference = unflatten(start.observable_arrays.at("reference_positions"));
    t_start = start.observables.at("start_time");
  }
  cli::Progress progress = invocation.progress("equilibrate", criterion.max_time);
  progress.begin(sim.time() - t_start, events(sim));
  const auto save_checkpoint = [&] {
    auto arrays = monitor.arrays();
    arrays["reference_positions"] = flatten(reference);
    checkpointer.write(sim, prov, {{"start_time", t_start}}, arrays);
  };
  for (;;) {
    const double next = t_start + static_cast<double>(monitor.time.size() + 1) * criterion.check_interval;
    run_chunked(sim, next, [&] {
      progress.update(sim.time() - t_start, events(sim));
      if (checkpointer.due()) save_checkpoint();
      stop_if_interrupted(checkpointer, "equilibration", sim.time() - t_start, save_checkpoint);
    });
    const std::vector<Vec3> now = unwrapped_positions(sim);
    std::vector<Vec3> folded(sim.size());
    for (uint32_t i = 0; i < sim.size(); ++i) folded[i] = sim.position(i);
    const auto order = analysis::bond_order_q6(folded, sim.box(), criterion.q6_cutoff_sigma * sigma);
    monitor.time.push_back(sim.time() - t_start);
    monitor.msd_sigma2.push_back(analysis::mean_squared_displacement(reference, now) / (sigma * sigma));
    monitor.fs.push_back(analysis::self_intermediate_scattering(reference, now, k));
    monitor.q6.push_back(order.global_q6);
    monitor.solid_fraction.push_back(order.solid_fraction);
    std::ostringstream status;
    status << "t = " << monitor.time.back() << ": MSD = " << monitor.msd_sigma2.back()
           << " sigma^2 (need >= " << criterion.min_msd_sigma2 << "), F_s(k sigma = "
           << criterion.fs_k_sigma << ") = " << monitor.fs.back() << " (need < "
           << criterion.fs_threshold << "), Q6 = " << monitor.q6.back() << " (need < "
           << criterion.q6_max + 3.0 * order.random_q6 << "), solid fraction " << monitor.solid_fraction.back();
    invocation.log() << invocation.program << ": " << status.str() << "\n";
    // Crystallinity: Q6 below q6_max plus three times its value for random bond directions
    // (a small or dilute fluid has few bonds and a large random Q6; a crystal has ~0.57).
    const double q6_limit = criterion.q6_max + 3.0 * order.random_q6;
    const bool equilibrated = monitor.msd_sigma2.back() >= criterion.min_msd_sigma2 &&
                              monitor.fs.back() < criterion.fs_threshold &&
                              monitor.q6.back() < q6_limit;
    if (equilibrated) {
      const std::map<std::string, double> observables{
          {"equilibration_time", monitor.time.back()},
          {"msd_sigma2", monitor.msd_sigma2.back()},
          {"fs", monitor.fs.back()},
          {"q6", monitor.q6.back()},
          {"solid_fraction", monitor.solid_fraction.back()}};
      io::write_state_file(invocation.output, sim.snapshot(), sim.box().edge, sim.time(), prov,
                           nullptr, observables, monitor.arrays());
      checkpointer.remove();
      progress.finish(sim.time() - t_start, events(sim));
      return 0;
    }
    // (the scheduled time: a time-stepping engine stops on its step grid, up to one step short)
    if (static_cast<double>(monitor.time.size()) * criterion.check_interval >= criterion.max_time * (1.0 - 1e-12)) {
      checkpointer.remove();
      throw std::runtime_error("not equilibrated within equilibrate.max_time = " +
                               format_real(criterion.max_time) + ": " + status.str());
    }
  }
}

}  // namespace

int equilibrate(const cli::Invocation& invocation) {
  const cli::Config& config = invocation.config;
  check_memory(invocation);  // before anything is allocated
  const io::OutputLock lock = claim_outputs(
      invocation, {{"--output", invocation.output}, {"checkpoint", checkpoint_path(invocation.output)}},
      {{"--input", invocation.input}});
  Checkpointer checkpointer(checkpoint_path(invocation.output), config.run.checkpoint_interval_s);
  const io::StateFile start = invocation.resume ? read_checkpoint(invocation, checkpointer.path())
                                                : read_input_state(invocation);
  if (config.dynamics.method == cli::DynamicsMethod::brownian_dynamics &&
      config.equilibrate.dynamics == cli::EquilibrationDynamics::production) {
    bd::BrownianDynamics sim =
        start_brownian_dynamics(start, brownian_dynamics_options(config, start.particles, RunStage::equilibrate));
    return run_equilibration(invocation, sim, start, checkpointer);
  }
  Simulation sim = start_engine(start, cli::equilibration_options(config));
  return run_equilibration(invocation, sim, start, checkpointer);
}

}  // namespace edbd::pipeline
