// edbd-init: the initial configuration of a run (FCC, random insertion or compression).
#include "pipeline/stages.hpp"

int main(int argc, char** argv) {
  const edbd::cli::ProgramSpec spec{
      .name = "init",
      .summary = "Writes the initial state file: positions (FCC, random insertion or compression "
                 "to the packing fraction), Maxwell-Boltzmann velocities, random orientations.",
      .input = "",
      .output = "state file to write (HDF5)",
      .resume = false,
      .extra_options = {}};
  return edbd::cli::run_program(argc, argv, spec, edbd::pipeline::init);
}
