// edbd-config: the workflow's view of the parameter registry, before any job runs.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/program.hpp"
#include "pipeline/plan.hpp"

int main(int argc, char** argv) {
  std::string points_file;
  bool stages = false;
  const edbd::cli::ProgramSpec spec{
      .name = "config",
      .summary = "Checks a workflow's points against the parameter registry (--check FILE: every point's merged "
                 "parameters set over the defaults and validated as one config; the first invalid point is one "
                 "error line naming it, the key and the value) and prints, as JSON, the parameters each stage "
                 "of every point reads and the work of each stage (the cost model's inputs). --stages prints "
                 "the table of the parameters each stage reads.",
      .input = "",
      .output = "",
      .resume = false,
      .extra_options = [&](CLI::App& app) {
        app.add_option("--check", points_file,
                       "YAML list of points {label, parameters: {section.key: value}} to check and plan")
            ->type_name("FILE");
        app.add_flag("--stages", stages, "Print the parameters each stage reads and exit.");
      }};
  return edbd::cli::run_program(argc, argv, spec, [&](const edbd::cli::Invocation& inv) {
    if (stages) {
      edbd::pipeline::write_stage_table(*inv.out);
      return 0;
    }
    if (points_file.empty()) throw edbd::cli::UsageError("give --check FILE or --stages (see --help)");
    std::vector<edbd::pipeline::PointPlan> plans;
    for (const auto& point : edbd::pipeline::read_points(points_file))
      plans.push_back(edbd::pipeline::plan_point(point));
    edbd::pipeline::write_plans_json(*inv.out, plans);
    return 0;
  });
}
