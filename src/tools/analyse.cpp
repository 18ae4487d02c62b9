// edbd-analyse: structure, dynamics and fitted diffusion coefficients of trajectories.
#include <CLI/CLI.hpp>

#include "pipeline/stages.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> trajectories;
  const edbd::cli::ProgramSpec spec{
      .name = "analyse",
      .summary = "Analyses one or several H5MD trajectories of one state point (ensemble mode): "
                 "energies, MSD, P1, P2, F_s, alpha_2, g(r), S(k), pressure, Q6, D_t and D_r.",
      .input = "",
      .output = "HDF5 results file to write (CSV tables are written beside it)",
      .resume = false,
      .extra_options = [&](CLI::App& app) {
        app.add_option("--input", trajectories, "H5MD trajectories of independent systems")
            ->required()
            ->expected(1, -1);
      }};
  return edbd::cli::run_program(argc, argv, spec, [&](const edbd::cli::Invocation& inv) {
    return edbd::pipeline::analyse(inv, trajectories);
  });
}
