// edbd-produce: the production run, writing an H5MD trajectory.
#include <CLI/CLI.hpp>
#include <limits>

#include "pipeline/stages.hpp"

int main(int argc, char** argv) {
  double stop_after = std::numeric_limits<double>::infinity();
  bool restart = false;
  const edbd::cli::ProgramSpec spec{
      .name = "produce",
      .summary = "Production run (Brownian or Newtonian, any collision rule) writing an H5MD "
                 "trajectory on log-spaced and regular frames, with energies and pressure.",
      .input = "equilibrated state file to start from",
      .output = "H5MD trajectory to write",
      .resume = true,
      .extra_options = [&](CLI::App& app) {
        app.add_option("--stop-after", stop_after,
                       "Production time T (time units): write the checkpoint after the last frame at or "
                       "before T and exit 0; --resume continues (segments of a batch job; the result is "
                       "bitwise that of one uninterrupted run)");
        app.add_flag("--restart", restart,
                     "For batch jobs that may be retries: continue from the output's checkpoint if it "
                     "belongs to this program, config and seed, else start from --input");
      }};
  return edbd::cli::run_program(argc, argv, spec, [&](const edbd::cli::Invocation& inv) {
    return edbd::pipeline::produce(inv, stop_after, restart);
  });
}
