#pragma once
// Run configuration of the stage programs (init, equilibrate, produce): a typed registry of every
// run parameter, YAML loading with strict key checking, --set overrides, validation and the
// builders of the engine's option types.
//
// A config is a YAML mapping of sections to mappings of keys to scalars, e.g.
//
//   system:   {n_particles: 1372, packing_fraction: 0.3}
//   dynamics: {mode: brownian, rule: coulomb, friction: 0.5}
//
// Every key missing from a file keeps its default (see parameters() or `--print-config`, which
// prints each parameter with its unit, range and meaning). Units: the program's unit system is
// set by system.radius (length), system.mass (mass) and system.kT (energy); time is in
// length * sqrt(mass / energy). sigma = 2 * radius is the contact distance.
//
// Layers of checking:
//   1. parse time (load_config, apply_override, set_value): unknown section or key, wrong type,
//      and the range of each value on its own (e.g. e_n in [0, 1]); errors name the key and
//      the file (with line) or the override;
//   2. validate(const Config&): everything that involves several keys (random close packing for
//      disordered starts, N = 4 n^3 for fcc, parameters the chosen collision rule would ignore,
//      ...), and the single-key ranges again (the structs are plain and may be edited in code).
// All errors are ConfigError (a std::invalid_argument) with a one-line message.
//
// Implementation, one file per job: config_text.* (value text: reals, integers, suggestions),
// config_registry.* (the parameter machinery and lookups), config_parameters.cpp (the parameter
// table: add a parameter there), config_yaml.cpp (files, overrides, to_yaml),
// config_validation.cpp (validate), engine_options.cpp (the builders below). Reals are written by
// format_real (base/number_text.hpp).
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/collision_rule_table.hpp"
#include "core/collision_rules.hpp"
#include "core/growth_compression.hpp"
#include "core/particles.hpp"
#include "core/simulation.hpp"

namespace edbd::cli {

// Bad command line or bad configuration: run_program exits with status 2 for these.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};
class ConfigError : public UsageError {
 public:
  using UsageError::UsageError;
};

// Random close packing of monodisperse hard spheres: no disordered start goes above it.
inline constexpr double random_close_packing = 0.64;
// Close packing of spheres, pi / (3 sqrt 2) = 0.7405: the configuration range ends below it.
inline constexpr double max_packing_fraction = 0.74;

enum class InitMethod { fcc, random, compress };
enum class DynamicsMode { brownian, newtonian };
enum class EquilibrationDynamics { newtonian_elastic, production };
// How the Brownian motion is simulated: the event-driven engine (hard spheres, redraws every dt_t)
// or the time-stepping Brownian dynamics engine (src/bd: a continuous pair potential, overdamped).
enum class DynamicsMethod { event_driven, brownian_dynamics };
enum class BdPotential { pseudo_hard_sphere, inverse_power_law };
enum class BdIntegrator { euler_maruyama, leimkuhler_matthews };

struct SystemConfig {
  uint64_t n_particles = 1372;
  double packing_fraction = 0.3;
  double radius = 1.0;
  double mass = 1.0;
  double inertia_factor = 0.4;
  double kT = 1.0;
  bool operator==(const SystemConfig&) const = default;
};

struct InitConfig {
  InitMethod method = InitMethod::fcc;
  double fcc_displacement = 1.0;
  uint64_t random_max_attempts = 100000000;
  double random_max_packing_fraction = 0.38;
  double compress_initial_packing_fraction = 0.2;
  double compress_growth_rate = 0.02;
  double compress_collisions_per_rescale = 2.0;
  double compress_max_collisions_per_particle = 1e5;
  double compress_max_packing_fraction = 0.6;
  bool operator==(const InitConfig&) const = default;
};

// The collision-rule parameters (normal_restitution, friction, ...) are the core's
// CollisionRuleParameters (core/collision_rule_table.hpp), whose table describes each rule.
struct DynamicsConfig : CollisionRuleParameters {
  DynamicsMode mode = DynamicsMode::brownian;
  double dt_t = 0.01;
  double dt_r = 0.003;
  std::string rule = "smooth";  // a name of collision_rule_table()
  double tc_time = 0.0;
  double neighbour_skin = SimulationOptions{}.neighbour_skin;  // the engine's default
  // dynamics.method = brownian-dynamics (docs/physics.md section 8); the bd_* keys serve only it.
  DynamicsMethod method = DynamicsMethod::event_driven;
  BdPotential bd_potential = BdPotential::pseudo_hard_sphere;
  BdIntegrator bd_integrator = BdIntegrator::leimkuhler_matthews;
  double bd_time_step = 0.004;
  uint64_t bd_exponent = 12;
  double bd_epsilon_over_kT = 1.0;
  double bd_cutoff = 2.5;
  bool operator==(const DynamicsConfig&) const = default;
};

struct EquilibrateConfig {
  EquilibrationDynamics dynamics = EquilibrationDynamics::newtonian_elastic;
  double max_time = 10000.0;
  double check_interval = 100.0;
  double min_msd_sigma2 = 5.0;
  double fs_k_sigma = 7.0;
  double fs_threshold = 0.1;
  double q6_max = 0.05;
  double q6_cutoff_sigma = 1.4;
  bool operator==(const EquilibrateConfig&) const = default;
};

struct ProduceConfig {
  double duration = 1000.0;
  double min_lag = 0.001;
  uint64_t frames_per_decade = 10;
  uint64_t n_origins = 4;
  double observable_interval = 10.0;
  bool operator==(const ProduceConfig&) const = default;
};

struct AnalyseConfig {
  double fs_k_sigma = 7.0;        // k sigma of F_s(k, t)
  double rdf_bin_sigma = 0.02;    // g(r) bin width / sigma
  double sk_max_sigma = 0.0;      // largest k sigma of S(k); 0 = the FFT grid's limit
  uint64_t fft_grid = 64;         // FFT grid points per side for S(k)
  uint64_t structure_frames = 50; // frames (the regular ones, evenly picked) for g(r), S(k), Q6
  bool operator==(const AnalyseConfig&) const = default;
};

struct RunConfig {
  uint64_t seed = 1;
  double progress_interval_s = 30.0;
  double checkpoint_interval_s = 600.0;
  bool operator==(const RunConfig&) const = default;
};

// The full effective configuration; default-constructed = every parameter at its default.
struct Config {
  SystemConfig system;
  InitConfig init;
  DynamicsConfig dynamics;
  EquilibrateConfig equilibrate;
  ProduceConfig produce;
  AnalyseConfig analyse;
  RunConfig run;
  bool operator==(const Config&) const = default;
};

// ---------------------------------------------------------------------------------------------
// Registry
// ---------------------------------------------------------------------------------------------

enum class ParameterType { real, integer, choice };

struct ParameterInfo {
  std::string name;  // "section.key"
  std::string section, key;
  ParameterType type;
  std::string type_name;      // "real", "integer", "choice"
  std::string default_value;  // as written by to_yaml
  std::string unit;           // e.g. "time", "length", "dimensionless", "wall-clock seconds"
  std::string symbol;         // e.g. "e_n", "mu"; may be empty
  std::string range;  // allowed values on their own, e.g. "[0, 1]" or "fcc | random | compress"
  std::string doc;    // meaning, one or more sentences
  std::vector<std::string> choices;  // for type choice
};

// Every run parameter, in the stable order used by to_yaml (sections: system, init, dynamics,
// equilibrate, produce, run).
const std::vector<ParameterInfo>& parameters();
const std::vector<std::string>& sections();
// nullptr when there is no such parameter.
const ParameterInfo* find_parameter(std::string_view name);

// The value of a parameter as YAML text (reals in shortest round-trip form, .inf for infinity).
std::string get_value(const Config& config, std::string_view name);
// Typed parse of `text` into the parameter, with its single-key range check. Throws ConfigError
// "<name>: <problem>" (with a did-you-mean suggestion for an unknown name).
void set_value(Config& config, std::string_view name, std::string_view text);

// ---------------------------------------------------------------------------------------------
// Files, overrides, provenance
// ---------------------------------------------------------------------------------------------

// Reads the YAML file at `path` over `base` (keys missing from the file keep base's values).
// Throws ConfigError naming the file (and line) for an unreadable file, a YAML syntax error, an
// unknown section or key, a wrong type or an out-of-range value. Does not call validate().
Config load_config(const std::string& path, const Config& base = Config{});
// Same for YAML text; `source` names it in error messages.
Config parse_config(std::string_view yaml_text, std::string_view source = "<config>",
                    const Config& base = Config{});

// Applies one --set override "section.key=value". Throws ConfigError
// "--set 'section.key=value': <problem>".
void apply_override(Config& config, std::string_view assignment);

// The full effective config as YAML: every key of every section in the registry's order.
// with_comments adds, above each key, a comment with its meaning and range and, after the value,
// its unit. Both forms load back to the same Config (to_yaml -> parse_config is exact).
std::string to_yaml(const Config& config, bool with_comments = false);

// Cross-key validation (see top of file) plus the single-key ranges; throws ConfigError.
void validate(const Config& config);

// Which parameters ("section.key") a validation covers: a stage validates only what it reads
// (cli/stage_parameters.hpp), so a section it ignores may stay at defaults that would clash.
using ParameterFilter = std::function<bool(std::string_view name)>;
// validate() restricted to the covered parameters: their single-key ranges, and each cross-key
// rule whose keys are all covered.
void validate(const Config& config, const ParameterFilter& covered);

// ---------------------------------------------------------------------------------------------
// Builders (each validates the parameters it reads)
// ---------------------------------------------------------------------------------------------

// The production collision rule, checked with edbd::validate(rule) and, for the pair of two
// identical particles of the system, edbd::validate(rule, pair).
CollisionRule collision_rule(const Config& config);

// Options of the production run (produce): rule, kT, dt_t/dt_r (infinity in newtonian mode),
// tc_time, neighbour skin, and the seed stage_seed(run.seed, RunStage::produce) (core/random.hpp).
SimulationOptions simulation_options(const Config& config);

// Options of the equilibration run: newtonian-elastic = smooth elastic Newtonian dynamics with
// kT and skin from the config; production = simulation_options() with the equilibrate seed.
SimulationOptions equilibration_options(const Config& config);

// Options of the compression start (init.method compress): growth rate g for a contact distance
// growing at init.compress_growth_rate sqrt(kT/m) (core/growth_compression.hpp), kT, rescale
// interval and collision limit.
GrowthCompressionOptions compression_options(const Config& config);

// The moment of inertia I = k m a^2 of the configured spheres (core/mechanics.hpp).
double moment_of_inertia(const Config& config);

// N identical particles with the configured radius, mass and inertia factor (at the origin).
ParticleState make_particles(const Config& config);

// Names used in config files.
std::string to_string(InitMethod m);
std::string to_string(DynamicsMode m);
std::string to_string(EquilibrationDynamics d);
std::string to_string(DynamicsMethod m);
std::string to_string(BdPotential p);
std::string to_string(BdIntegrator i);

}  // namespace edbd::cli
