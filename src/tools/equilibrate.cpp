// edbd-equilibrate: runs until the equilibration criterion holds (MSD, F_s, Q6).
#include "pipeline/stages.hpp"

int main(int argc, char** argv) {
  const edbd::cli::ProgramSpec spec{
      .name = "equilibrate",
      .summary = "Runs from an initial state until MSD, F_s(k sigma = 7, t) and the crystallinity "
                 "Q6 show the lattice is forgotten; fails with exit 1 if max_time passes first.",
      .input = "state file to start from",
      .output = "equilibrated state file to write (HDF5)",
      .resume = true,
      .extra_options = {}};
  return edbd::cli::run_program(argc, argv, spec, edbd::pipeline::equilibrate);
}
