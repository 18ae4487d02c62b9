// The table of the parameters each stage reads (stage_parameters.hpp). Derived from the stage code
// in src/pipeline: what each stage function and the builders it calls read from the Config.
#include "cli/stage_parameters.hpp"

#include <algorithm>

#include "cli/config_text.hpp"

namespace edbd::cli {

namespace {

bool production_equilibration(const Config& c) {
  return c.equilibrate.dynamics == EquilibrationDynamics::production;
}

}  // namespace

const std::vector<StageRead>& stage_read_table() {
  static const std::vector<StageRead> table = {
      {"init", "system", "", nullptr, "N, packing fraction, sizes, masses, inertia and kT of the start"},
      {"init", "init", "", nullptr, "method (fcc, random, compress) and its settings"},
      {"init", "run", "", nullptr, "seed (init stage seed), progress interval"},
      {"equilibrate", "system", "", nullptr, "the input's system (checked), kT of the dynamics"},
      {"equilibrate", "equilibrate", "", nullptr, "dynamics, criterion and its check interval"},
      {"equilibrate", "dynamics.neighbour_skin", "", nullptr, "neighbour-list skin of the engine"},
      {"equilibrate", "dynamics", "equilibrate.dynamics = production", production_equilibration,
       "the production dynamics then drive the equilibration"},
      {"equilibrate", "run", "", nullptr, "seed (equilibrate stage seed), progress and checkpoint intervals"},
      {"produce", "system", "", nullptr, "the input's system (checked), kT of the bath"},
      {"produce", "dynamics", "", nullptr, "mode, collision rule, redraw intervals, skin"},
      {"produce", "produce", "", nullptr, "duration, frame schedule, observable interval"},
      {"produce", "run", "", nullptr, "seed (produce stage seed), progress and checkpoint intervals"},
      {"analyse", "system", "", nullptr, "sizes, masses, kT: units of every observable"},
      {"analyse", "dynamics", "", nullptr, "dt_t, dt_r and the rule: free values D_0, D_r,0 and fit ranges"},
      {"analyse", "equilibrate.q6_cutoff_sigma", "", nullptr, "bond cutoff of Q6 (the equilibration's)"},
      {"analyse", "produce", "", nullptr, "the frame schedule (time origins and lags)"},
      {"analyse", "analyse", "", nullptr, "F_s wave number, g(r) bins, S(k) grid, structure frames"},
      {"analyse", "run", "", nullptr, "seed, progress interval"},
      {"theory", "system", "", nullptr, "packing fraction, sizes, masses, kT of the curves"},
      {"theory", "dynamics", "", nullptr, "redraw intervals (free particle) and the rule (cooling)"},
      {"theory", "produce", "", nullptr, "time range of the curves (min_lag to duration)"},
      {"theory", "analyse", "", nullptr, "F_s wave number"},
      {"theory", "run", "", nullptr, "seed of the cooling Monte Carlo"},
  };
  return table;
}

const std::vector<std::string>& stage_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const StageRead& r : stage_read_table())
      if (std::find(v.begin(), v.end(), r.stage) == v.end()) v.emplace_back(r.stage);
    return v;
  }();
  return names;
}

bool is_stage(std::string_view name) {
  const auto& names = stage_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::vector<std::string> stage_parameters(std::string_view stage, const Config& config) {
  if (!is_stage(stage))
    throw ConfigError("unknown stage '" + std::string(stage) + "' (stages: " + join(stage_names(), ", ") + ")");
  std::vector<std::string> v;
  for (const StageRead& r : stage_read_table())
    if (r.stage == stage && (r.applies == nullptr || r.applies(config)) &&
        std::find(v.begin(), v.end(), r.parameter) == v.end())
      v.emplace_back(r.parameter);
  return v;
}

bool covers(const std::vector<std::string>& parameters, std::string_view name) {
  const std::string_view section = name.substr(0, name.find('.'));
  return std::any_of(parameters.begin(), parameters.end(),
                     [&](const std::string& p) { return p == name || p == section; });
}

std::string first_difference(std::string_view stage_a, const Config& a, std::string_view stage_b, const Config& b) {
  const std::vector<std::string> read_a = stage_parameters(stage_a, a), read_b = stage_parameters(stage_b, b);
  for (const ParameterInfo& p : parameters()) {
    if (p.section == "run" || !covers(read_a, p.name) || !covers(read_b, p.name)) continue;
    if (get_value(a, p.name) != get_value(b, p.name)) return p.name;
  }
  return {};
}

ParameterFilter stage_filter(std::string_view program, const Config& config) {
  if (!is_stage(program)) return [](std::string_view) { return true; };
  return [parameters = stage_parameters(program, config)](std::string_view name) {
    return covers(parameters, name);
  };
}

}  // namespace edbd::cli
