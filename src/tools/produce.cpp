// edbd-produce: the production run, writing an H5MD trajectory.
#include "pipeline/stages.hpp"

int main(int argc, char** argv) {
  const edbd::cli::ProgramSpec spec{
      .name = "produce",
      .summary = "Production run (Brownian or Newtonian, any collision rule) writing an H5MD "
                 "trajectory on log-spaced and regular frames, with energies and pressure.",
      .input = "equilibrated state file to start from",
      .output = "H5MD trajectory to write",
      .resume = true,
      .extra_options = {}};
  return edbd::cli::run_program(argc, argv, spec, edbd::pipeline::produce);
}
