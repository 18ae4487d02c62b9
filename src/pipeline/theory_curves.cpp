// Theory curves of edbd-theory; see theory_curves.hpp.
#include "pipeline/theory_curves.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <ostream>

#include "base/number_text.hpp"
#include "core/random.hpp"
#include "cli/config_registry.hpp"
#include "io/state_file.hpp"
#include "io/tables.hpp"
#include "pipeline/stages.hpp"
#include "theory/free_brownian.hpp"
#include "theory/hard_sphere_theory.hpp"
#include "theory/kinetic_cooling.hpp"

namespace edbd::pipeline {

namespace {

// A table of the abscissa `x_name` = xs and one column per (name, f(x)).
Table tabulate(const std::string& name, const std::string& x_name, const std::vector<double>& xs,
               const std::vector<std::pair<std::string, std::function<double(double)>>>& columns) {
  Table t{name, {}, {}};
  t.add_column(x_name, xs);
  for (const auto& [column, f] : columns) {
    std::vector<double> v;
    v.reserve(xs.size());
    for (double x : xs) v.push_back(f(x));
    t.add_column(column, std::move(v));
  }
  return t;
}

// j / denominator for j = first .. last (exact quotients, no accumulated steps).
std::vector<double> ratio_grid(int first, int last, double denominator) {
  std::vector<double> v;
  for (int j = first; j <= last; ++j) v.push_back(j / denominator);
  return v;
}

void sort_unique(std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

double sigma_of(const cli::Config& c) { return 2.0 * c.system.radius; }

}  // namespace

const std::vector<std::string>& theory_curve_names() {
  static const std::vector<std::string> names{"equation-of-state", "rdf",           "structure-factor",
                                              "diffusion",         "free-particle", "cooling",
                                              "state-point"};
  return names;
}

std::string theory_curves_help() {
  return "Curves (--curve NAME; the CSV has a header row, then one row per point; sigma = 2 system.radius):\n"
         "  equation-of-state  packing_fraction,Z_carnahan_starling,Z_percus_yevick_virial,\n"
         "                     Z_percus_yevick_compressibility,contact_value_carnahan_starling\n"
         "                     at phi = 0.0025, 0.005, ..., 0.55.\n"
         "  rdf                r_over_sigma,g_percus_yevick,g_verlet_weis at system.packing_fraction,\n"
         "                     r/sigma = 1, 1.005, ..., 5 (r/sigma = 1 is the contact value g(sigma+)).\n"
         "  structure-factor   k_sigma,S_percus_yevick,S_verlet_weis at system.packing_fraction,\n"
         "                     k sigma = 0.1, 0.15, ..., 30.\n"
         "  diffusion          packing_fraction,dilute_limit,van_blaaderen_short,van_blaaderen_long:\n"
         "                     D/D_0 = 1 - 2 phi and van Blaaderen et al. 1992 (with hydrodynamics),\n"
         "                     phi = 0, 0.005, ..., 0.55.\n"
         "  free-particle      time,msd_from_redraw,msd_phase_averaged,msd_diffusive,fs_from_redraw,\n"
         "                     p1_brownian_rotor,p2_brownian_rotor,p2_rotational_diffusion,\n"
         "                     p1_newtonian_rotor,p2_newtonian_rotor: one free sphere (system.kT, mass,\n"
         "                     radius, I = inertia_factor m a^2) under the EDBD redraws dynamics.dt_t,\n"
         "                     dynamics.dt_r; F_s at k = analyse.fs_k_sigma/sigma; D_t = kT dt_t/(2m),\n"
         "                     D_r = kT dt_r/(2I). dt_r = .inf: the Brownian rotor columns are the\n"
         "                     Newtonian rotor, p2_rotational_diffusion = 1. dynamics.mode newtonian: no\n"
         "                     redraws at all, all three msd columns are the ballistic 3 (kT/m) t^2 and\n"
         "                     the rotor columns the Newtonian rotor. Times: 40 log-spaced per decade from\n"
         "                     produce.min_lag to produce.duration, and dt_t/20, 2 dt_t/20, ..., 20 dt_t.\n"
         "  cooling            time,T_translational,T_rotational,E_translational,E_rotational:\n"
         "                     homogeneous cooling (dynamics.mode newtonian only) under the configured\n"
         "                     dynamics.rule, molecular chaos, Enskog rate with the Carnahan-Starling\n"
         "                     contact value at system.packing_fraction; T = m<v^2>/3, I<w^2>/3, E = 3T/2\n"
         "                     per particle; at t = 0 T = system.kT, or with --input STATE... the mean\n"
         "                     over the start states of 2 E_tr/(3N) and 2 E_rot/(3N) (made with this\n"
         "                     config's system.* values); 400 times in [0, produce.duration]\n"
         "                     (linear and log-spaced). Per-collision energy changes by Monte Carlo of the\n"
         "                     rule (seed from run.seed). The TC model is not homogeneous: dynamics.tc_time\n"
         "                     is ignored (a note says so).\n"
         "  state-point        packing_fraction,Z_carnahan_starling,Z_carnahan_starling_relative_accuracy,\n"
         "                     contact_value_carnahan_starling,D_t_long_over_D0_dilute_limit,\n"
         "                     energy_equipartition,q6_perfect_fcc,freezing_packing_fraction: one row of\n"
         "                     reference numbers at system.packing_fraction and system.kT: CS Z and its\n"
         "                     accuracy (relative, 0.3 %), the dilute Brownian limit D_L/D_0 = 1 - 2 phi,\n"
         "                     the equipartition energy 3 kT/2 per particle (translational = rotational),\n"
         "                     the Q6 of the perfect fcc crystal, 13/(16 sqrt 2), and the hard-sphere\n"
         "                     freezing point phi_f = 0.494.";
}

Table equation_of_state_curve() {
  return tabulate("equation-of-state", "packing_fraction", ratio_grid(1, 220, 400.0),
                  {{"Z_carnahan_starling", theory::cs_compressibility_factor},
                   {"Z_percus_yevick_virial", theory::py_virial_compressibility_factor},
                   {"Z_percus_yevick_compressibility", theory::py_compressibility_route_factor},
                   {"contact_value_carnahan_starling", theory::cs_contact_value}});
}

Table rdf_curve(const cli::Config& config) {
  const double phi = config.system.packing_fraction, sigma = sigma_of(config);
  const double r_max = 5.05 * sigma;  // past the last point, so that rounding never leaves the grids
  const theory::PercusYevickRdf py(phi, sigma, r_max);
  const theory::VerletWeisRdf vw(phi, sigma, r_max);
  std::vector<double> x = ratio_grid(200, 1000, 200.0);  // r/sigma = 1 .. 5, step 0.005
  return tabulate("rdf", "r_over_sigma", x,
                  {{"g_percus_yevick", [&](double q) { return py(q * sigma); }},
                   {"g_verlet_weis", [&](double q) { return vw(q * sigma); }}});
}

Table structure_factor_curve(const cli::Config& config) {
  const double phi = config.system.packing_fraction, sigma = sigma_of(config);
  return tabulate("structure-factor", "k_sigma", ratio_grid(2, 600, 20.0),  // 0.1 .. 30, step 0.05
                  {{"S_percus_yevick", [&](double ks) { return theory::py_structure_factor(ks / sigma, phi, sigma); }},
                   {"S_verlet_weis",
                    [&](double ks) { return theory::verlet_weis_structure_factor(ks / sigma, phi, sigma); }}});
}

Table diffusion_curve() {
  return tabulate("diffusion", "packing_fraction", ratio_grid(0, 110, 200.0),
                  {{"dilute_limit", theory::dilute_brownian_long_time_ratio},
                   {"van_blaaderen_short", theory::van_blaaderen_short_time_ratio},
                   {"van_blaaderen_long", theory::van_blaaderen_long_time_ratio}});
}

std::vector<double> free_particle_times(const cli::Config& config) {
  const double t0 = config.produce.min_lag, t1 = config.produce.duration, dt = config.dynamics.dt_t;
  std::vector<double> t;
  const int decades = static_cast<int>(std::floor(40.0 * std::log10(t1 / t0) + 1e-9));
  for (int j = 0; j <= decades; ++j) t.push_back(std::min(t0 * std::pow(10.0, j / 40.0), t1));
  t.push_back(t1);
  for (int j = 1; j <= 400; ++j) t.push_back(dt * (j / 20.0));  // exact multiples of dt at j = 20 k
  sort_unique(t);
  return t;
}

std::vector<double> cooling_times(const cli::Config& config) {
  const double t0 = config.produce.min_lag, t1 = config.produce.duration;
  std::vector<double> t{0.0};
  for (int k = 1; k <= 200; ++k) t.push_back(t1 * (k / 200.0));
  for (int j = 0; j < 199; ++j) t.push_back(t0 * std::pow(t1 / t0, j / 199.0));
  sort_unique(t);
  return t;
}

Table free_particle_curve(const cli::Config& config) {
  const double kT = config.system.kT, m = config.system.mass, I = cli::moment_of_inertia(config);
  const double k = config.analyse.fs_k_sigma / sigma_of(config);
  const bool brownian = config.dynamics.mode == cli::DynamicsMode::brownian;
  const double dt = config.dynamics.dt_t, dt_r = config.dynamics.dt_r;
  const bool rotor_bath = brownian && std::isfinite(dt_r);
  const double D_r = rotor_bath ? theory::edbd_rotational_diffusion(kT, I, dt_r) : 0.0;
  using F = std::function<double(double)>;
  const F msd_redraw = brownian ? F([=](double t) { return theory::free_msd_from_redraw(t, kT, m, dt); })
                                : F([=](double t) { return theory::free_msd_ballistic(t, kT, m); });
  const F msd_phase = brownian ? F([=](double t) { return theory::free_msd_phase_averaged(t, kT, m, dt); })
                               : msd_redraw;
  const F msd_diffusive =
      brownian ? F([=](double t) { return 6.0 * theory::edbd_translational_diffusion(kT, m, dt) * t; }) : msd_redraw;
  const auto newtonian_rotor = [=](int l) {
    return F([=](double t) { return theory::newtonian_rotor_orientational_correlation(l, t, kT, I); });
  };
  const auto brownian_rotor = [=](int l) {
    return rotor_bath
               ? F([=](double t) { return theory::brownian_rotor_orientational_correlation(l, t, kT, I, dt_r); })
               : newtonian_rotor(l);
  };
  return tabulate(
      "free-particle", "time", free_particle_times(config),
      {{"msd_from_redraw", msd_redraw},
       {"msd_phase_averaged", msd_phase},
       {"msd_diffusive", msd_diffusive},
       {"fs_from_redraw", [=](double t) { return theory::free_self_intermediate_scattering(k, msd_redraw(t)); }},
       {"p1_brownian_rotor", brownian_rotor(1)},
       {"p2_brownian_rotor", brownian_rotor(2)},
       {"p2_rotational_diffusion", [=](double t) { return theory::rotational_diffusion_correlation(2, t, D_r); }},
       {"p1_newtonian_rotor", newtonian_rotor(1)},
       {"p2_newtonian_rotor", newtonian_rotor(2)}});
}

CoolingStart cooling_start(const cli::Config& config, const std::vector<std::string>& states) {
  if (states.empty()) return {config.system.kT, config.system.kT};
  CoolingStart mean;
  for (const std::string& path : states) {
    const io::StateFile state = io::read_state_file(path);
    const cli::Config made_with = cli::parse_config(state.provenance.config_yaml, path + " (provenance)");
    for (const std::string& name : cli::keys_of("system")) {
      const std::string key = "system." + name;
      if (cli::get_value(made_with, key) != cli::get_value(config, key))
        throw cli::ConfigError(path + " was made with " + key + " = " + cli::get_value(made_with, key) +
                               ", the config has " + cli::get_value(config, key) + ": not a start state of this curve");
    }
    const double energy_per_T = 1.5 * static_cast<double>(state.particles.size());  // E = (3/2) N T
    mean.T_tr += state.particles.translational_kinetic_energy() / energy_per_T / states.size();
    mean.T_rot += state.particles.rotational_kinetic_energy() / energy_per_T / states.size();
  }
  return mean;
}

Table cooling_curve(const cli::Config& config, std::ostream& log, const CoolingStart& start) {
  if (config.dynamics.mode != cli::DynamicsMode::newtonian)
    throw cli::UsageError("cooling needs dynamics.mode newtonian");
  if (config.dynamics.tc_time > 0.0)
    log << "edbd-theory: note: dynamics.tc_time = " << format_real(config.dynamics.tc_time)
        << " ignored (the TC model is not homogeneous; the cooling curve uses the rule without it)\n";
  const CollisionRule rule = cli::collision_rule(config);
  const double phi = config.system.packing_fraction, kT = config.system.kT;
  theory::CoolingGas gas;
  gas.species = {config.system.mass, config.system.radius, cli::moment_of_inertia(config)};
  gas.number_density = theory::number_density(phi, config.system.radius);
  gas.contact_value = theory::cs_contact_value(phi);
  const auto samples =
      theory::draw_collision_samples(cooling_samples, stage_seed(config.run.seed, RunStage::theory_cooling));
  const auto table = theory::tabulate_collision_averages(rule, gas.species, kT, cooling_table_points, samples);
  const auto states =
      theory::integrate_kinetic_cooling(table, gas, start.T_tr, start.T_rot, cooling_times(config),
                                        cooling_steps_per_collision);
  std::vector<double> t, T_tr, T_rot, E_tr, E_rot;
  for (const auto& s : states) {
    t.push_back(s.t);
    T_tr.push_back(s.T_tr);
    T_rot.push_back(s.T_rot);
    E_tr.push_back(theory::equipartition_energy(s.T_tr));
    E_rot.push_back(theory::equipartition_energy(s.T_rot));
  }
  Table out{"cooling", {}, {}};
  out.add_column("time", t);
  out.add_column("T_translational", T_tr);
  out.add_column("T_rotational", T_rot);
  out.add_column("E_translational", E_tr);
  out.add_column("E_rotational", E_rot);
  return out;
}

Table state_point_curve(const cli::Config& config) {
  const double phi = config.system.packing_fraction;
  Table t{"state-point", {}, {}};
  t.add_column("packing_fraction", {phi});
  t.add_column("Z_carnahan_starling", {theory::cs_compressibility_factor(phi)});
  t.add_column("Z_carnahan_starling_relative_accuracy", {theory::cs_relative_accuracy});
  t.add_column("contact_value_carnahan_starling", {theory::cs_contact_value(phi)});
  t.add_column("D_t_long_over_D0_dilute_limit", {theory::dilute_brownian_long_time_ratio(phi)});
  t.add_column("energy_equipartition", {theory::equipartition_energy(config.system.kT)});
  t.add_column("q6_perfect_fcc", {theory::fcc_q6()});
  t.add_column("freezing_packing_fraction", {theory::freezing_packing_fraction});
  return t;
}

Table theory_curve(const std::string& curve, const cli::Config& config, std::ostream& log,
                   const CoolingStart& start) {
  if (curve == "equation-of-state") return equation_of_state_curve();
  if (curve == "rdf") return rdf_curve(config);
  if (curve == "structure-factor") return structure_factor_curve(config);
  if (curve == "diffusion") return diffusion_curve();
  if (curve == "free-particle") return free_particle_curve(config);
  if (curve == "cooling") return cooling_curve(config, log, start);
  if (curve == "state-point") return state_point_curve(config);
  std::string names;
  for (const auto& n : theory_curve_names()) names += (names.empty() ? "" : ", ") + n;
  throw cli::UsageError("--curve '" + curve + "' is not one of " + names);
}

int write_theory_curve(const cli::Invocation& invocation, const std::string& curve,
                       const std::vector<std::string>& states) {
  if (curve.empty()) throw cli::UsageError("--curve is required (see --help)");
  if (!states.empty() && curve != "cooling")
    throw cli::UsageError("--input (start states) is read only by --curve cooling, not by --curve " + curve);
  std::vector<io::NamedFile> inputs;
  for (const std::string& path : states) inputs.push_back({"--input", path});
  const io::OutputLock lock = claim_outputs(invocation, {{"--output", invocation.output}}, inputs);
  const CoolingStart start = cooling_start(invocation.config, states);
  if (!states.empty())
    invocation.log() << invocation.program << ": cooling from the mean of " << states.size()
                     << " start states: T_tr = " << format_real(start.T_tr) << ", T_rot = " << format_real(start.T_rot)
                     << " (system.kT = " << format_real(invocation.config.system.kT) << ")\n";
  const Table table = theory_curve(curve, invocation.config, invocation.log(), start);
  io::write_csv(invocation.output, table);
  invocation.log() << invocation.program << ": wrote " << curve << " (" << table.rows() << " rows) to "
                   << invocation.output << "\n";
  return 0;
}

}  // namespace edbd::pipeline
