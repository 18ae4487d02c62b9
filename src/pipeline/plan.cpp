#include "pipeline/plan.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "base/number_text.hpp"
#include "bd/pair_potential.hpp"
#include "cli/stage_parameters.hpp"
#include "pipeline/stages.hpp"
#include "theory/free_brownian.hpp"
#include "theory/hard_sphere_theory.hpp"

namespace edbd::pipeline {

namespace {

std::string json_string(const std::string& s) {
  std::string r = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') r += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      r += ' ';
      continue;
    }
    r += c;
  }
  return r + "\"";
}

std::string json_number(double x) { return std::isfinite(x) ? format_real(x) : "null"; }

// Collisions and redraws per particle and unit time of the production dynamics at kT.
double event_rate(const cli::Config& c) {
  const double sigma = 2.0 * c.system.radius;
  double rate = theory::enskog_collision_frequency_cs(c.system.packing_fraction, sigma, c.system.kT, c.system.mass);
  if (c.dynamics.mode == cli::DynamicsMode::brownian) {
    if (std::isfinite(c.dynamics.dt_t)) rate += 1.0 / c.dynamics.dt_t;
    if (std::isfinite(c.dynamics.dt_r)) rate += 1.0 / c.dynamics.dt_r;
  }
  return rate;
}

}  // namespace

std::vector<PointParameters> read_points(const std::string& path) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw cli::ConfigError(path + ": " + e.msg);
  }
  if (!doc.IsSequence()) throw cli::ConfigError(path + ": expected a list of points");
  std::vector<PointParameters> points;
  for (const YAML::Node& node : doc) {
    PointParameters p;
    if (!node.IsMap() || !node["label"] || !node["parameters"] || !node["parameters"].IsMap())
      throw cli::ConfigError(path + ": every point needs a label and a parameters mapping");
    p.label = node["label"].as<std::string>();
    for (const auto& kv : node["parameters"]) {
      if (!kv.second.IsScalar())
        throw cli::ConfigError(p.label + ": " + kv.first.as<std::string>() + ": expected a single value");
      p.parameters.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
    }
    if (node["origins"] && node["origins"].IsMap())
      for (const auto& kv : node["origins"]) p.origins[kv.first.as<std::string>()] = kv.second.as<std::string>();
    points.push_back(std::move(p));
  }
  return points;
}

PointPlan plan_point(const PointParameters& point) {
  PointPlan plan;
  plan.label = point.label;
  const auto origin = [&](const std::string& key) {
    const auto it = point.origins.find(key);
    return it == point.origins.end() ? std::string() : it->second;
  };
  for (const auto& [key, value] : point.parameters) {
    try {
      cli::set_value(plan.config, key, value);
    } catch (const cli::ConfigError& e) {
      // set_value's message starts with the key (or names the unknown one): add the value.
      std::string what = e.what();
      if (what.rfind(key + ": ", 0) == 0) what = what.substr(key.size() + 2);
      const std::string where = origin(key).empty() ? "" : " (set in " + origin(key) + ")";
      throw cli::ConfigError(point.label + ": " + key + " = " + value + where + ": " + what);
    }
  }
  try {
    cli::validate(plan.config);
  } catch (const cli::ConfigError& e) {
    // A cross-key message starts with the key it is about.
    std::string what = e.what();
    const std::string key = what.substr(0, what.find_first_of(": "));
    if (!origin(key).empty()) what += " (" + key + " set in " + origin(key) + ")";
    throw cli::ConfigError(point.label + ": " + what);
  }
  for (const std::string& stage : cli::stage_names())
    plan.stage_parameters[stage] = cli::stage_parameters(stage, plan.config);
  plan.work = stage_work(plan.config);
  return plan;
}

StageWork stage_work(const cli::Config& c) {
  StageWork w;
  w.produce_duration = c.produce.duration;
  const double n = static_cast<double>(c.system.n_particles);
  const double sigma = 2.0 * c.system.radius;
  w.init_particles = n;
  if (c.init.method == cli::InitMethod::compress) {
    const double start = std::min(c.system.packing_fraction, c.init.compress_initial_packing_fraction);
    // Growth compression (core/growth_compression.hpp): each sphere collides at the Enskog rate,
    // proportional to phi g(sigma) / sigma, for the time d(sigma) / rate that a growth by
    // d(sigma) = sigma d(phi) / (3 phi) takes: its collisions are N times the integral of the
    // contact value over the compression's phi range, over the growth rate.
    w.init_compression = n * theory::cs_contact_value_integral(start, c.system.packing_fraction) /
                         c.init.compress_growth_rate;
  }
  // Equilibration: Newtonian elastic (or the production dynamics) until the MSD criterion.
  const cli::EquilibrateConfig& eq = c.equilibrate;
  const bool time_stepping = c.dynamics.method == cli::DynamicsMethod::brownian_dynamics;
  const bool production_equilibration = eq.dynamics == cli::EquilibrationDynamics::production;
  // Diffusion of the equilibration: Enskog's (Newtonian), or for time-stepping Brownian dynamics
  // D_0 = kT dt_t / (2 m) times the dilute limit 1 - 2 phi, at least 0.1 D_0 (a cost estimate only).
  const double d_brownian = theory::edbd_translational_diffusion(c.system.kT, c.system.mass, c.dynamics.dt_t) *
                            std::max(0.1, 1.0 - 2.0 * c.system.packing_fraction);
  const double d_equilibrate =
      time_stepping && production_equilibration
          ? d_brownian
          : theory::enskog_self_diffusion_cs(c.system.packing_fraction, sigma, c.system.kT, c.system.mass);
  const double t_msd = eq.min_msd_sigma2 * sigma * sigma / (6.0 * d_equilibrate);
  w.equilibrate_time = std::min(eq.max_time, eq.check_interval * std::max(1.0, std::ceil(t_msd / eq.check_interval)));
  // Time-stepping Brownian dynamics: each step costs a constant per particle plus one force
  // evaluation per Verlet-list partner (half list: phi (r_list/a)^3 / 2 partners per particle,
  // r_list = (interaction range + skin) sigma, sigma = 2 a; the pseudo hard sphere's sigma/d_eff
  // = 1.0001 is ignored).
  const double range = c.dynamics.bd_potential == cli::BdPotential::pseudo_hard_sphere
                           ? bd::PseudoHardSphere::cutoff
                           : c.dynamics.bd_cutoff;
  const double list_over_a = 2.0 * (range + c.dynamics.neighbour_skin);
  const double partners = 0.5 * c.system.packing_fraction * list_over_a * list_over_a * list_over_a;
  if (time_stepping && production_equilibration) {
    w.equilibrate_particle_steps = n * std::ceil(w.equilibrate_time / c.dynamics.bd_time_step);
    w.equilibrate_pair_steps = partners * w.equilibrate_particle_steps;
  } else {
    const double eq_rate = production_equilibration
                               ? event_rate(c)
                               : theory::enskog_collision_frequency_cs(c.system.packing_fraction, sigma,
                                                                       c.system.kT, c.system.mass);
    w.equilibrate_events = n * w.equilibrate_time * eq_rate;
  }
  const double frames = static_cast<double>(production_frame_times(c.produce, 0.0).size());
  if (time_stepping) {
    w.produce_particle_steps = n * std::ceil(c.produce.duration / c.dynamics.bd_time_step);
    w.produce_pair_steps = partners * w.produce_particle_steps;
  } else {
    w.produce_events = n * c.produce.duration * event_rate(c);
  }
  w.produce_frame_particles = n * frames;
  w.analyse_frame_particles = n * frames;
  const double grid = static_cast<double>(c.analyse.fft_grid);
  w.analyse_structure = std::min(frames, static_cast<double>(c.analyse.structure_frames)) * (n + grid * grid * grid);
  return w;
}

void write_plans_json(std::ostream& out, const std::vector<PointPlan>& plans) {
  out << "{\"points\": [";
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const PointPlan& p = plans[i];
    out << (i ? ",\n  " : "\n  ") << "{\"label\": " << json_string(p.label) << ", \"stages\": {";
    bool first = true;
    for (const auto& [stage, parameters] : p.stage_parameters) {
      out << (first ? "" : ", ") << json_string(stage) << ": [";
      for (std::size_t k = 0; k < parameters.size(); ++k) out << (k ? ", " : "") << json_string(parameters[k]);
      out << "]";
      first = false;
    }
    const StageWork& w = p.work;
    out << "}, \"work\": {\"produce_duration\": " << json_number(w.produce_duration)
        << ", \"init_particles\": " << json_number(w.init_particles)
        << ", \"init_compression\": " << json_number(w.init_compression)
        << ", \"equilibrate_time\": " << json_number(w.equilibrate_time)
        << ", \"equilibrate_events\": " << json_number(w.equilibrate_events)
        << ", \"equilibrate_particle_steps\": " << json_number(w.equilibrate_particle_steps)
        << ", \"equilibrate_pair_steps\": " << json_number(w.equilibrate_pair_steps)
        << ", \"produce_events\": " << json_number(w.produce_events)
        << ", \"produce_particle_steps\": " << json_number(w.produce_particle_steps)
        << ", \"produce_pair_steps\": " << json_number(w.produce_pair_steps)
        << ", \"produce_frame_particles\": " << json_number(w.produce_frame_particles)
        << ", \"analyse_frame_particles\": " << json_number(w.analyse_frame_particles)
        << ", \"analyse_structure\": " << json_number(w.analyse_structure) << "}}";
  }
  out << "\n]}\n";
}

void write_stage_table(std::ostream& out) {
  out << "# The parameters each stage reads (src/cli/stage_parameters.cpp): whole sections or single keys.\n";
  for (const std::string& stage : cli::stage_names()) {
    out << stage << ":\n";
    for (const cli::StageRead& r : cli::stage_read_table()) {
      if (r.stage != stage) continue;
      out << "  - " << r.parameter;
      if (*r.when) out << "  # when " << r.when << ";";
      else out << "  #";
      out << " " << r.why << "\n";
    }
  }
}

}  // namespace edbd::pipeline
