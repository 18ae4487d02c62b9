#pragma once
// The parameters each stage program reads: the one table of which config sections (or single keys)
// a stage's results depend on, some only under a condition. Every stage validates just these
// (run_program), the workflow passes each job just these (`edbd-config --stages`, one call per
// config), and tests/tools/test_stage_parameters.cpp changes everything outside a stage's
// parameters and checks that its output keeps its bytes.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "cli/config.hpp"

namespace edbd::cli {

struct StageRead {
  const char* stage;      // "init", "equilibrate", "produce", "analyse", "theory"
  const char* parameter;  // a whole section ("system") or one key ("dynamics.neighbour_skin")
  const char* when;       // "" (always) or the condition in words
  bool (*applies)(const Config&);  // nullptr = always
  const char* why;        // what the stage does with it
};

// The table, in stage order (init, equilibrate, produce, analyse, theory).
const std::vector<StageRead>& stage_read_table();
// The stage names of the table, in order.
const std::vector<std::string>& stage_names();
bool is_stage(std::string_view name);

// The sections and keys `stage` reads under `config` (conditions evaluated), in table order.
// Throws ConfigError for an unknown stage.
std::vector<std::string> stage_parameters(std::string_view stage, const Config& config);

// Whether the parameter "section.key" is among `parameters` (a section name covers its keys).
bool covers(const std::vector<std::string>& parameters, std::string_view name);

// The first parameter, in registry order, that `stage_a` reads under `a` and `stage_b` reads under
// `b` and whose values differ ("" if none): whether two runs' results can be combined or compared.
// The run section is not compared (seeds differ on purpose; intervals are wall-clock settings).
std::string first_difference(std::string_view stage_a, const Config& a, std::string_view stage_b, const Config& b);

// The filter of validate() for a stage under `config`; every parameter for a program that is not
// a stage of the table (export, config).
ParameterFilter stage_filter(std::string_view program, const Config& config);

}  // namespace edbd::cli
