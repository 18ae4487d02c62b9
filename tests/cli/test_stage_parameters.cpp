// The table of the parameters each stage reads and the stage-restricted validation.
#include <catch2/catch.hpp>

#include <algorithm>

#include "cli/stage_parameters.hpp"

using namespace edbd::cli;

namespace {

Config with(std::initializer_list<const char*> assignments) {
  Config c;
  for (const char* a : assignments) apply_override(c, a);
  return c;
}

}  // namespace

TEST_CASE("the stage table names real sections and keys, and every stage reads system and run") {
  for (const StageRead& r : stage_read_table()) {
    INFO(r.stage << ": " << r.parameter);
    const std::string p = r.parameter;
    const auto& secs = sections();
    CHECK((find_parameter(p) != nullptr || std::find(secs.begin(), secs.end(), p) != secs.end()));
    CHECK(std::string(r.why).size() > 5);
    CHECK((std::string(r.when).empty() == (r.applies == nullptr)));
  }
  CHECK(stage_names() == std::vector<std::string>{"init", "equilibrate", "produce", "analyse", "theory"});
  for (const std::string& stage : stage_names()) {
    const auto reads = stage_parameters(stage, Config{});
    CHECK(covers(reads, "system.radius"));
    CHECK(covers(reads, "run.seed"));
  }
  CHECK_THROWS_WITH(stage_parameters("bogus", Config{}), Catch::Contains("unknown stage 'bogus'"));
}

TEST_CASE("equilibration reads the dynamics only when it uses the production dynamics") {
  const auto elastic = stage_parameters("equilibrate", Config{});
  CHECK(covers(elastic, "dynamics.neighbour_skin"));
  CHECK_FALSE(covers(elastic, "dynamics.friction"));
  CHECK_FALSE(covers(elastic, "init.method"));
  const auto production = stage_parameters("equilibrate", with({"equilibrate.dynamics=production"}));
  CHECK(covers(production, "dynamics.friction"));
  // The analysis reads the equilibration's Q6 cutoff, nothing else of it.
  const auto analyse = stage_parameters("analyse", Config{});
  CHECK(covers(analyse, "equilibrate.q6_cutoff_sigma"));
  CHECK_FALSE(covers(analyse, "equilibrate.max_time"));
  CHECK_FALSE(covers(analyse, "init.method"));
}

TEST_CASE("a stage validates what it reads: defaults of a section it ignores cannot clash") {
  // N = 1000 is not 4 n^3; with init.method = compress it is fine, but a stage that does not read
  // init sees the default fcc and must not complain.
  const Config c = with({"system.n_particles=1000"});
  CHECK_THROWS_WITH(validate(c), Catch::Contains("system.n_particles: N = 1000 is not of the form 4 n^3"));
  CHECK_THROWS_WITH(validate(c, stage_filter("init", c)), Catch::Contains("4 n^3"));
  for (const char* stage : {"equilibrate", "produce", "analyse", "theory"}) {
    INFO(stage);
    CHECK_NOTHROW(validate(c, stage_filter(stage, c)));
  }
  CHECK_THROWS(validate(c, stage_filter("export", c)));  // not a stage of the table: everything
  // A rule parameter the rule ignores: an error wherever the dynamics are read.
  const Config r = with({"dynamics.friction=0.5"});
  CHECK_THROWS_WITH(validate(r, stage_filter("produce", r)), Catch::Contains("has no effect with dynamics.rule"));
  CHECK_NOTHROW(validate(r, stage_filter("init", r)));
  CHECK_NOTHROW(validate(r, stage_filter("equilibrate", r)));
  // Cross-key rules of one section still apply to the stage that reads it.
  const Config p = with({"produce.duration=1", "produce.observable_interval=2"});
  CHECK_THROWS_WITH(validate(p, stage_filter("produce", p)), Catch::Contains("produce.observable_interval"));
  CHECK_NOTHROW(validate(p, stage_filter("equilibrate", p)));
}
