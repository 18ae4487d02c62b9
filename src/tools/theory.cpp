// edbd-theory: theory curves (CSV) for the workflow's figures, from the theory library.
#include <CLI/CLI.hpp>

#include "pipeline/theory_curves.hpp"

int main(int argc, char** argv) {
  std::string curve;
  std::vector<std::string> states;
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
        app.add_option("--input", states,
                       "State files (edbd-init or edbd-equilibrate) the cooling curve starts from: their mean "
                       "T_tr and T_rot instead of system.kT")
            ->expected(1, -1);
      }};
  return edbd::cli::run_program(argc, argv, spec, [&](const edbd::cli::Invocation& inv) {
    return edbd::pipeline::write_theory_curve(inv, curve, states);
  });
}
