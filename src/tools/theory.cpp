// edbd-theory: theory curves (CSV) for the workflow's figures, from the theory library.
#include <CLI/CLI.hpp>

#include "pipeline/theory_curves.hpp"

int main(int argc, char** argv) {
  std::string curve;
  const edbd::cli::ProgramSpec spec{
      .name = "theory",
      .summary = "Writes one theory curve as CSV for the figures, with the physical parameters of the "
                 "config (the same --config/--set as the stage programs).\n" +
                 edbd::pipeline::theory_curves_help(),
      .input = "",
      .output = "CSV file to write",
      .resume = false,
      .extra_options = [&](CLI::App& app) {
        app.add_option("--curve", curve, "The curve to write (required; see above)")
            ->type_name("NAME")
            ->check(CLI::IsMember(edbd::pipeline::theory_curve_names()));
      }};
  return edbd::cli::run_program(argc, argv, spec, [&](const edbd::cli::Invocation& inv) {
    return edbd::pipeline::write_theory_curve(inv, curve);
  });
}
