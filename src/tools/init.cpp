// edbd-init: the initial configuration of a run (FCC, random insertion or compression).
#include "io/atomic_file.hpp"
#include "io/state_file.hpp"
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
  return edbd::cli::run_program(argc, argv, spec, [](const edbd::cli::Invocation& inv) {
    edbd::io::check_output_writable(inv.output);
    edbd::io::write_state_file(inv.output, edbd::pipeline::initial_state(inv));
    inv.log() << inv.program << ": wrote " << inv.output << "\n";
    return 0;
  });
}
