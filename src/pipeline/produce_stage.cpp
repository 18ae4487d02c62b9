#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "core/mechanics.hpp"
#include "io/atomic_file.hpp"
#include "io/h5md.hpp"
#include "pipeline/dynamics_engines.hpp"
#include "pipeline/stages.hpp"

namespace edbd::pipeline {

std::vector<double> production_origins(const cli::ProduceConfig& produce, double start) {
  std::vector<double> origins;
  for (uint64_t k = 0; k < produce.n_origins; ++k)
    origins.push_back(start + produce.duration * static_cast<double>(k) / static_cast<double>(produce.n_origins));
  return origins;
}

std::vector<double> production_frame_times(const cli::ProduceConfig& produce, double start) {
  const double end = start + produce.duration;
  std::vector<double> times{end};
  for (const double origin : production_origins(produce, start)) {
    times.push_back(origin);
    for (uint64_t j = 0;; ++j) {
      const double lag = produce.min_lag * std::pow(10.0, static_cast<double>(j) / produce.frames_per_decade);
      if (origin + lag > end) break;
      times.push_back(origin + lag);
    }
  }
  for (uint64_t m = 1; start + m * produce.observable_interval < end; ++m)
    times.push_back(start + m * produce.observable_interval);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

namespace {

// The frame times on the engine's time grid: unchanged for the event-driven engine; for the
// time-stepping engine each time rounded down to a step (as run_until), repeats dropped.
std::vector<double> engine_frame_times(const Simulation&, std::vector<double> times) { return times; }
std::vector<double> engine_frame_times(const bd::BrownianDynamics& sim, std::vector<double> times) {
  for (double& t : times) t = sim.start_time() + static_cast<double>(sim.step_at(t)) * sim.options().time_step;
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

// After a failed write of the partial trajectory or of a checkpoint: what stays on disk, as the
// end of the error line. With a checkpoint of this run (`checkpointed` = the frames it counts)
// whose frames the partial trajectory still holds (readable, the last of them too), both stay
// for --resume; otherwise both go (a checkpoint without its frames, or one left by an earlier
// run of another config, cannot be continued), and nothing is left.
std::string keep_resumable(const std::filesystem::path& partial, const std::filesystem::path& checkpoint,
                           std::optional<std::size_t> checkpointed) {
  std::error_code ec;
  if (checkpointed && std::filesystem::exists(checkpoint, ec)) {
    try {
      io::check_h5md_frames(partial, *checkpointed);
      return "; kept " + checkpoint.string() + " and " + partial.string() + " (" +
             std::to_string(*checkpointed) + " frames): make room, then continue with --resume";
    } catch (const std::exception&) {
      // unreadable after the failure: removed below
    }
  }
  std::filesystem::remove(partial, ec);
  std::filesystem::remove(checkpoint, ec);
  io::remove_stale_temporaries(checkpoint);
  return "; nothing kept (no checkpoint with the frames written so far): start again";
}

// The partial trajectory of a checkpoint that counts `frames` frames, opened to append after them:
// in place, or else (damaged after them: a failed write, a truncated file) by copying those
// frames into a new partial trajectory, with a log line. Throws IoError when neither works.
io::H5mdWriter continue_partial(const cli::Invocation& invocation, const std::filesystem::path& partial,
                                std::size_t frames) {
  std::string in_place;
  try {
    io::check_h5md_frames(partial, frames);
    return io::H5mdWriter::reopen(partial, frames);
  } catch (const io::IoError& e) {
    in_place = e.what();
  }
  try {
    io::write_atomically(partial, [&](const std::filesystem::path& tmp) { io::copy_h5md_frames(partial, tmp, frames); });
  } catch (const io::IoError& e) {
    throw io::IoError(std::string(e.what()) + " (" + partial.string() + " cannot be continued in place either: " +
                      in_place + ")");
  }
  invocation.log() << invocation.program << ": " << partial.string() << " cannot be continued in place (" << in_place
                   << "); recovered its first " << frames << " frames, those of the checkpoint\n";
  return io::H5mdWriter::reopen(partial, frames);
}

// Where produce() continues: the start state, whether it is a checkpoint (then `writer` holds its
// partial trajectory), and the checkpointer.
struct ProductionStart {
  const io::StateFile& state;
  bool resume;
  Checkpointer& checkpointer;
  std::optional<io::H5mdWriter>& writer;
};

// The production loop, for either engine (pipeline/dynamics_engines.hpp).
template <class Engine>
int run_production(const cli::Invocation& invocation, Engine& sim, const ProductionStart& start,
                   double stop_after, double kT_bath) {
  const cli::Config& config = invocation.config;
  const std::filesystem::path output = invocation.output;
  const std::filesystem::path partial = output.string() + ".partial";
  Checkpointer& checkpointer = start.checkpointer;
  const bool resume = start.resume;
  const io::Provenance prov = provenance(invocation);
  const double t_start = resume ? start.state.observables.at("start_time") : sim.time();
  const std::vector<double> times = engine_frame_times(sim, production_frame_times(config.produce, t_start));
  const double n = static_cast<double>(sim.size());

  std::size_t frame = 0;
  double virial_start = virial_integral(sim);
  std::optional<io::H5mdWriter>& writer = start.writer;
  // Frames counted by the newest checkpoint of this run (the one resumed, or the last written):
  // what a write failure leaves for --resume (keep_resumable).
  std::optional<std::size_t> checkpointed;
  if (resume) {
    frame = static_cast<std::size_t>(start.state.observables.at("frames_written"));
    virial_start = start.state.observables.at("virial_start");
    checkpointed = frame;
  } else {
    io::H5mdSetup setup;
    const ParticleState& particles = particle_state(sim);
    setup.species.assign(sim.size(), 0);
    setup.radius = particles.radius;
    setup.mass = particles.mass;
    setup.provenance = prov;
    setup.extra_observables = {"collision_virial", "collisions"};
    try {
      writer.emplace(partial, setup);
    } catch (const io::IoError& e) {
      writer.reset();
      throw io::IoError(e.what() + keep_resumable(partial, checkpointer.path(), std::nullopt));
    }
  }
  cli::Progress progress = invocation.progress("produce", config.produce.duration);
  progress.begin(sim.time() - t_start, events(sim));
  const auto save_checkpoint = [&] {
    checkpointer.write(sim, prov,
                       {{"start_time", t_start},
                        {"frames_written", static_cast<double>(frame)},
                        {"virial_start", virial_start}},
                       {});
    checkpointed = frame;
  };
  try {
    for (; frame < times.size(); ++frame) {
      if (times[frame] - t_start > stop_after) {
        // End of this segment: the checkpoint holds everything the next --resume needs.
        writer->close();
        save_checkpoint();
        invocation.log() << invocation.program << ": stopped at production time " << sim.time() - t_start
                         << " of " << config.produce.duration << " (--stop-after); continue with --resume\n";
        return 0;
      }
      run_chunked(sim, times[frame], [&] {
        progress.update(sim.time() - t_start, events(sim));
        if (checkpointer.due()) save_checkpoint();
        stop_if_interrupted(checkpointer, "production", sim.time() - t_start, [&] {
          writer->close();  // every written frame on disk, then the checkpoint that counts them
          save_checkpoint();
        });
      });
      const ParticleState data = sim.snapshot();
      const double e_tr = translational_energy_per_particle(sim);
      const double elapsed = sim.time() - t_start;
      // Virial pressure (physics.md secs. 6, 8): Z = 1 + W / (3 N kT t), W the time integral of the
      // collision or force virial since the start of production; kT of the bath or, in Newtonian
      // mode, the kinetic temperature.
      const double kT = std::isfinite(kT_bath) ? kT_bath : kinetic_temperature(e_tr);
      const double virial = virial_integral(sim) - virial_start;
      io::H5mdFrame f;
      f.step = static_cast<int64_t>(frame);
      f.time = sim.time();
      f.box_edge = sim.box().edge;
      f.position = data.position;
      f.image = data.image;
      f.velocity = data.velocity;
      f.orientation = data.orientation;
      f.translational_kinetic_energy = e_tr;
      f.rotational_kinetic_energy = rotational_energy_per_particle(sim);
      f.compressibility_factor = elapsed > 0.0 ? virial_compressibility_factor(virial, n, kT, elapsed) : std::nan("");
      // (for Brownian dynamics "collision_virial" is the force virial's integral, "collisions" the
      // particle steps: the names edbd-analyse reads)
      f.extra_observables = {{"collision_virial", virial}, {"collisions", static_cast<double>(events(sim))}};
      writer->write_frame(f);
    }
    writer->close();
  } catch (const io::IoError& e) {
    // A write failed (a full disk, say): the partial trajectory may be damaged from its last
    // flush on. Keep it only with a checkpoint whose frames it still holds.
    writer.reset();
    throw io::IoError(e.what() + keep_resumable(partial, checkpointer.path(), checkpointed));
  }
  std::filesystem::rename(partial, output);
  checkpointer.remove();
  progress.finish(sim.time() - t_start, events(sim));
  return 0;
}

}  // namespace

int produce(const cli::Invocation& invocation, double stop_after, bool restart) {
  const cli::Config& config = invocation.config;
  const std::filesystem::path output = invocation.output;
  const std::filesystem::path partial = output.string() + ".partial";
  if (!(stop_after > 0.0)) throw cli::UsageError("--stop-after must be > 0");
  check_memory(invocation);  // before anything is allocated
  const io::OutputLock lock =
      claim_outputs(invocation,
                    {{"--output", output}, {"partial trajectory", partial}, {"checkpoint", checkpoint_path(output)}},
                    {{"--input", invocation.input}});
  Checkpointer checkpointer(checkpoint_path(output), config.run.checkpoint_interval_s);
  bool resume = invocation.resume;
  if (restart && !resume && std::filesystem::exists(checkpointer.path())) {
    try {
      read_checkpoint(invocation, checkpointer.path());
      resume = true;
    } catch (const std::exception& e) {
      invocation.log() << invocation.program << ": --restart: not continuing " << checkpointer.path().string()
                       << " (" << e.what() << "); starting from the input\n";
    }
  }
  if (resume && std::filesystem::exists(output) && !std::filesystem::exists(partial)) {
    // Killed between the final rename and the removal of the checkpoint: the run is complete.
    checkpointer.remove();
    invocation.log() << invocation.program << ": " << output.string() << " is already complete\n";
    return 0;
  }
  std::optional<io::StateFile> checkpoint;
  std::optional<io::H5mdWriter> writer;
  if (resume) {
    checkpoint = read_checkpoint(invocation, checkpointer.path());
    const auto frames = static_cast<std::size_t>(checkpoint->observables.at("frames_written"));
    try {
      writer.emplace(continue_partial(invocation, partial, frames));
      if (!invocation.resume)
        invocation.log() << invocation.program << ": --restart: continuing " << checkpointer.path().string()
                         << " at time " << checkpoint->time << " after its " << frames << " frames\n";
    } catch (const io::IoError& e) {
      if (invocation.resume) throw io::IoError(std::string("--resume: ") + e.what());
      // A retry (--restart) always makes progress: without the checkpoint's frames, from the input.
      invocation.log() << invocation.program << ": --restart: the frames of " << checkpointer.path().string()
                       << " cannot be recovered (" << e.what() << "); starting over from the input\n";
      resume = false;
      checkpoint.reset();
    }
  }
  const io::StateFile start = resume ? std::move(*checkpoint) : read_input_state(invocation);
  const ProductionStart from{start, resume, checkpointer, writer};
  if (config.dynamics.method == cli::DynamicsMethod::brownian_dynamics) {
    bd::BrownianDynamics sim =
        start_brownian_dynamics(start, brownian_dynamics_options(config, start.particles, RunStage::produce));
    return run_production(invocation, sim, from, stop_after, config.system.kT);
  }
  const SimulationOptions options = cli::simulation_options(config);
  Simulation sim = start_engine(start, options);
  const bool brownian = std::isfinite(options.translational_redraw_interval);
  return run_production(invocation, sim, from, stop_after,
                        brownian ? options.kT : std::numeric_limits<double>::infinity());
}

}  // namespace edbd::pipeline
