#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/bond_order.hpp"
#include "analysis/correlations.hpp"
#include "analysis/ensemble_table.hpp"
#include "analysis/fits.hpp"
#include "analysis/pressure.hpp"
#include "analysis/rdf.hpp"
#include "analysis/structure_factor.hpp"
#include "base/number_text.hpp"
#include "core/mechanics.hpp"
#include "io/atomic_file.hpp"
#include "io/h5md.hpp"
#include "io/tables.hpp"
#include "cli/stage_parameters.hpp"
#include "pipeline/stages.hpp"
#include "theory/free_brownian.hpp"

namespace edbd::pipeline {

namespace {


// Three significant digits, for reasons.
std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

analysis::Estimate measured(double value, double error, double t_min, double t_max, int points,
                            std::string rule) {
  analysis::Estimate e;
  e.value = value, e.error = error, e.t_min = t_min, e.t_max = t_max, e.points = points;
  e.rule = std::move(rule);
  return e;
}

struct SystemResult {
  std::vector<Table> tables;
  std::map<std::string, analysis::Estimate> estimates;  // structure and pressure
  analysis::CorrelationResults correlations;             // for the ensemble fits of D_t, D_r
  bool origins_at_redraws = false;                       // time origins on the redraw clock
};

// D_t (long and short time) and D_r fitted to the ensemble-mean correlations of the systems,
// with the delete-one-system jackknife error (fits.hpp fit_ensemble).
std::map<std::string, analysis::Estimate> dynamics_estimates(const std::vector<SystemResult>& systems,
                                                             const cli::Config& config) {
  std::vector<analysis::CorrelationResults> c;
  bool at_redraws = true;
  for (const auto& s : systems) c.push_back(s.correlations), at_redraws = at_redraws && s.origins_at_redraws;
  std::map<std::string, analysis::Estimate> out;
  out["D_t_long"] = analysis::fit_ensemble(c, analysis::long_time_diffusion_fit());
  analysis::Estimate dr = analysis::fit_ensemble(c, analysis::rotational_diffusion_fit());
  const bool brownian = config.dynamics.mode == cli::DynamicsMode::brownian;
  if (brownian && std::isfinite(config.dynamics.dt_r)) {
    // The EDBD rotor's P2 decays at 6 D_r (1 + x_r / 12), x_r = kT dt_r^2 / I (physics.md sec. 7).
    const double kT = config.system.kT, dt_r = config.dynamics.dt_r, inertia = cli::moment_of_inertia(config);
    const double factor = theory::brownian_rotor_long_time_rate(2, kT, inertia, dt_r) /
                          (6.0 * theory::edbd_rotational_diffusion(kT, inertia, dt_r));
    dr.value /= factor, dr.error /= factor;
  }
  if (brownian) {
    analysis::ShortTimeFitOptions short_fit;
    short_fit.origins_at_redraws = at_redraws;
    out["D_t_short"] = analysis::fit_ensemble(c, analysis::short_time_diffusion_fit(config.dynamics.dt_t, short_fit));
  }
  out["D_r"] = dr;
  return out;
}

Table series_table(const std::string& name, const std::vector<double>& x, const std::string& x_name,
                   const std::vector<std::pair<std::string, const analysis::CorrelationSeries*>>& series) {
  Table t{name, {}, {}};
  t.add_column(x_name, x);
  for (const auto& [column, s] : series) {
    t.add_column(column, s->mean);
    t.add_column(column + "_err", s->se);
  }
  return t;
}

// Frames evenly spread over the trajectory for the structural averages.
std::vector<std::size_t> structure_frames(std::size_t frames, uint64_t wanted) {
  std::vector<std::size_t> picked;
  const std::size_t m = std::min<std::size_t>(frames, wanted);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t f = m == 1 ? frames - 1 : k * (frames - 1) / (m - 1);
    if (picked.empty() || f != picked.back()) picked.push_back(f);
  }
  return picked;
}

SystemResult analyse_system(const std::string& path, const cli::Config& config) {
  const io::H5mdReader reader(path);
  const std::size_t frames = reader.frames();
  if (frames < 3) throw std::invalid_argument(path + ": needs at least 3 complete frames, has " + std::to_string(frames));
  const std::size_t n = reader.size();
  if (n != config.system.n_particles)
    throw cli::ConfigError(path + " holds " + std::to_string(n) + " particles, the config says " +
                           std::to_string(config.system.n_particles));
  const std::vector<double>& times = reader.times();
  const double sigma = 2.0 * config.system.radius;
  const Box box(reader.box_edge(0));
  const bool brownian = config.dynamics.mode == cli::DynamicsMode::brownian;
  SystemResult out;

  // Energies against the time since the start of production (systems of an ensemble start
  // production at different equilibration times).
  const auto e_tr = reader.observable("translational_kinetic_energy");
  const auto e_rot = reader.observable("rotational_kinetic_energy");
  std::vector<double> elapsed(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) elapsed[i] = times[i] - times.front();
  Table energies{"energies", {}, {}};
  energies.add_column("time", elapsed);
  energies.add_column("translational", e_tr);
  energies.add_column("rotational", e_rot);
  out.tables.push_back(energies);
  std::vector<double> kT(frames, config.system.kT);
  if (!brownian)
    for (std::size_t f = 0; f < frames; ++f) kT[f] = kinetic_temperature(e_tr[f]);
  const auto z = analysis::compressibility_factor(times, reader.observable("collision_virial"), kT,
                                                  static_cast<double>(n));
  // Newtonian runs: kT(t) = 2 <E_tr>/3 per particle, i.e. over 3N degrees of freedom (the total
  // momentum's 3 are counted; 2E/3(N-1) would be 0.07 % higher at N = 1372).
  out.estimates["compressibility_factor"] =
      measured(z.mean, z.error, times.front(), times.back(), z.blocks,
               brownian ? "collision virial, block average, kT of the bath"
                        : "collision virial, block average, kT = 2 E_tr / (3 N) (not 3 (N - 1))");

  // Collisions per particle and unit time and the mean free time 1 / rate (physics.md sec. 6), with
  // block errors; time-stepping Brownian dynamics has no collisions (its counter holds steps).
  if (config.dynamics.method == cli::DynamicsMethod::brownian_dynamics) {
    const std::string none = "no collisions: dynamics.method = brownian-dynamics steps a continuous potential";
    out.estimates["collision_rate"] = measured(std::nan(""), std::nan(""), times.front(), times.back(), 0, none);
    out.estimates["mean_free_time"] = out.estimates["collision_rate"];
  } else {
    const auto rate = analysis::collision_rate(times, reader.observable("collisions"), static_cast<double>(n));
    out.estimates["collision_rate"] =
        measured(rate.mean, rate.error, times.front(), times.back(), rate.blocks, "2 dC / (N dt), block average");
    out.estimates["mean_free_time"] = measured(1.0 / rate.mean, rate.error / (rate.mean * rate.mean), times.front(),
                                               times.back(), rate.blocks, "1 / collision_rate");
  }

  // Time correlations over the production schedule's origins.
  analysis::LagOptions lags;
  lags.origin_times = production_origins(config.produce, times.front());
  const double k = config.analyse.fs_k_sigma / sigma;
  analysis::CorrelationAccumulator correlations(times, {k}, lags);
  for (std::size_t f = 0; f < frames; ++f)
    correlations.add_frame(f, reader.unwrapped_positions(f), reader.orientations(f));
  const auto c = correlations.results();
  out.tables.push_back(series_table("dynamics", c.lag, "lag",
                                    {{"msd", &c.msd}, {"alpha2", &c.alpha2}, {"p1", &c.p1},
                                     {"p2", &c.p2}, {"fs", &c.fs.front()}}));
  out.correlations = c;
  if (brownian) {
    const double phase = std::remainder(times.front(), config.dynamics.dt_t);
    out.origins_at_redraws = std::abs(phase) < 1e-9 * config.dynamics.dt_t;
  }

  // Structure: g(r), S(k) and Q6 over evenly picked frames.
  analysis::RdfAccumulator rdf(0.5 * box.edge * (1.0 - 1e-9), config.analyse.rdf_bin_sigma * sigma);
  const auto grid = static_cast<int>(config.analyse.fft_grid);
  const double k_limit = analysis::FftStructureFactor::valid_k_max(grid, box);
  const double k_max = config.analyse.sk_max_sigma > 0.0 ? config.analyse.sk_max_sigma / sigma
                                                         : k_limit * (1.0 - 1e-9);
  if (!(k_max < k_limit))
    throw cli::ConfigError("analyse.sk_max_sigma = " + format_real(config.analyse.sk_max_sigma) +
                           " is not below half the Nyquist wave number of the FFT grid (k sigma < " +
                           format_real(k_limit * sigma) +
                           "); raise analyse.fft_grid");
  analysis::FftOptions fft;
  fft.grid = grid;
  analysis::FftStructureFactor sk(k_max, 2.0 * pi / box.edge, fft);
  double q6 = 0.0, bonds_per_particle = 0.0;
  const auto picked = structure_frames(frames, config.analyse.structure_frames);
  for (std::size_t f : picked) {
    const auto r = reader.positions(f);
    rdf.add_frame(r, box);
    sk.add_frame(r, box);
    const analysis::BondOrder b = analysis::bond_order_q6(r, box, config.equilibrate.q6_cutoff_sigma * sigma);
    q6 += b.global_q6 / static_cast<double>(picked.size());
    // random_q6 = sqrt(2 / bonds): 2 bonds / N per particle (each bond has two ends)
    const double bonds = b.random_q6 > 0.0 ? 2.0 / (b.random_q6 * b.random_q6) : 0.0;
    bonds_per_particle += 2.0 * bonds / static_cast<double>(n) / static_cast<double>(picked.size());
  }
  Table g{"rdf", {}, {}};
  g.add_column("r", rdf.r());
  g.add_column("g", rdf.g());
  g.add_column("g_err", rdf.g_error());
  out.tables.push_back(g);
  const auto s = sk.result();
  Table st{"structure_factor", {}, {}};
  st.add_column("k", s.k_mean);
  st.add_column("S", s.S);
  st.add_column("S_err", s.S_error);
  out.tables.push_back(st);
  try {
    const auto contact = rdf.contact_value(sigma, 0.1 * sigma);
    out.estimates["contact_value"] = measured(contact.value, contact.error, sigma, 1.1 * sigma,
                                              contact.bins_used, "quadratic fit of g over [sigma, 1.1 sigma]");
  } catch (const std::invalid_argument&) {
    // Too few pairs near contact (a very dilute system): no estimate rather than no analysis.
    out.estimates["contact_value"] = measured(std::nan(""), std::nan(""), sigma, 1.1 * sigma, 0,
                                              "none: too few pairs within [sigma, 1.1 sigma]");
  }
  out.estimates["q6"] = measured(q6, 0.0, times[picked.front()], times[picked.back()],
                                 static_cast<int>(picked.size()), "frame average of the global Q6");
  if (bonds_per_particle < 1.0)
    out.estimates["q6"] = measured(std::nan(""), std::nan(""), times[picked.front()], times[picked.back()], 0,
                                   "no bond order: " + short_number(bonds_per_particle) +
                                       " bonds per particle within the Q6 cutoff (needs >= 1)");
  analysis::Estimate& contact_estimate = out.estimates["contact_value"];
  if (std::isfinite(contact_estimate.value) && !(contact_estimate.error < 0.5 * std::abs(contact_estimate.value)))
    contact_estimate = measured(std::nan(""), std::nan(""), sigma, 1.1 * sigma, 0,
                                "not resolved: " + short_number(contact_estimate.value) + " +- " +
                                    short_number(contact_estimate.error) + " (error above half the value)");
  return out;
}

// Scalars without meaning (issue 11, item 11; the rules are listed in analysis/fits.hpp, (f)):
// D_r when nothing randomises the spins (no rotational bath: Newtonian, or dt_r infinite, and a
// collision rule that never changes spins: free rotation, not diffusion), D_t_long and D_r from a
// single system with fewer than 2 time origins (no error across origins). NaN with the reason.
void apply_meaning_rules(std::map<std::string, io::ScalarResult>& scalars, const cli::Config& config,
                         const std::vector<SystemResult>& systems) {
  const auto none = [&](const std::string& name, const std::string& reason) {
    auto& s = scalars.at(name);
    s = {std::nan(""), std::nan(""), reason};
  };
  if (systems.size() == 1 && config.produce.n_origins < 2)
    for (const char* name : {"D_t_long", "D_r"})
      if (scalars.count(name))
        none(name, "one system with produce.n_origins = " + std::to_string(config.produce.n_origins) +
                       ": no error across time origins (needs >= 2 origins or >= 2 systems)");
  const bool rotational_bath = config.dynamics.mode == cli::DynamicsMode::brownian && std::isfinite(config.dynamics.dt_r);
  if (!rotational_bath && !changes_spins(cli::collision_rule(config)))
    none("D_r", "no rotational diffusion: no rotational bath and the " + config.dynamics.rule +
                    " rule never changes spins (free rotation)");
}

// The tables of the analysis, each also written as "<output stem>.<name>.csv".
const std::vector<std::string> table_names{"energies", "dynamics", "rdf", "structure_factor"};

std::filesystem::path csv_path(const std::filesystem::path& output, const std::string& table) {
  return std::filesystem::path(output).replace_extension().string() + "." + table + ".csv";
}

// One ensemble (issue 11, item 10): every trajectory was made by edbd-produce with the
// parameters of the analysis config that change results (cli::first_difference of produce and
// analyse: system, dynamics, produce), and with its own seed. Otherwise one line naming the two
// files (or the file and the analysis config) and the first differing key.
void check_one_ensemble(const cli::Invocation& invocation, const std::vector<std::string>& trajectories) {
  const std::string config_name =
      invocation.config_file.empty() ? std::string("the analysis config (defaults and --set)")
                                     : "the analysis config " + invocation.config_file;
  struct Source {
    std::string path;
    cli::Config config;
  };
  std::vector<Source> sources;
  for (const std::string& path : trajectories) {
    for (const Source& s : sources)
      if (io::same_file(s.path, path))
        throw cli::UsageError("--input " + path + " is the same file as --input " + s.path +
                              ": an ensemble needs independent systems");
    const io::Provenance prov = io::H5mdReader(path).provenance();
    if (prov.program != "edbd-produce")
      throw cli::ConfigError(path + ": written by " + (prov.program.empty() ? "an unknown program" : prov.program) +
                             ", not edbd-produce: its parameters cannot be checked against the analysis config");
    sources.push_back({path, cli::parse_config(prov.config_yaml, path + " (provenance)")});
  }
  const auto value = [](const cli::Config& c, const std::string& key) { return cli::get_value(c, key); };
  for (std::size_t i = 1; i < sources.size(); ++i) {
    const Source &a = sources.front(), &b = sources[i];
    const std::string key = cli::first_difference("produce", a.config, "produce", b.config);
    if (!key.empty())
      throw cli::ConfigError(a.path + " and " + b.path + " differ in " + key + " (" + value(a.config, key) + " and " +
                             value(b.config, key) + "): not one ensemble");
  }
  for (std::size_t i = 0; i < sources.size(); ++i)
    for (std::size_t j = i + 1; j < sources.size(); ++j)
      if (sources[i].config.run.seed == sources[j].config.run.seed)
        throw cli::ConfigError(sources[i].path + " and " + sources[j].path + " have the same seed (run.seed = " +
                               std::to_string(sources[i].config.run.seed) +
                               "): the same system twice, not independent ones");
  for (const Source& s : sources) {
    const std::string key = cli::first_difference("produce", s.config, "analyse", invocation.config);
    if (!key.empty())
      throw cli::ConfigError(s.path + " and " + config_name + " differ in " + key + " (" + value(s.config, key) +
                             " and " + value(invocation.config, key) + "): analyse it with the config it was made with");
  }
}

}  // namespace

int analyse(const cli::Invocation& invocation, const std::vector<std::string>& trajectories) {
  if (trajectories.empty()) throw cli::UsageError("give at least one trajectory with --input");
  std::vector<io::NamedFile> outputs{{"--output", invocation.output}}, inputs;
  for (const std::string& t : table_names) outputs.push_back({"analysis table", csv_path(invocation.output, t)});
  for (const std::string& path : trajectories) inputs.push_back({"--input", path});
  const io::OutputLock lock = claim_outputs(invocation, outputs, inputs);
  check_one_ensemble(invocation, trajectories);
  check_analyse_memory(invocation, trajectories);  // before any frame is read
  const cli::Config& config = invocation.config;
  std::vector<SystemResult> systems;
  for (const std::string& path : trajectories) {
    invocation.log() << invocation.program << ": analysing " << path << "\n";
    systems.push_back(analyse_system(path, config));
  }
  std::vector<Table> tables;
  for (std::size_t t = 0; t < systems.front().tables.size(); ++t) {
    std::vector<Table> per_system;
    for (const auto& s : systems) per_system.push_back(s.tables[t]);
    tables.push_back(analysis::ensemble_table(per_system));
  }
  std::map<std::string, io::ScalarResult> scalars;
  for (const auto& [name, e] : dynamics_estimates(systems, config))
    scalars[name] = {e.value, e.error, std::isfinite(e.value) ? std::string() : "fit failed: " + e.rule};
  for (const auto& [name, _] : systems.front().estimates) {
    std::vector<analysis::Estimate> values;
    for (const auto& s : systems) values.push_back(s.estimates.at(name));
    const auto combined = analysis::combine_systems(values);
    scalars[name] = {combined.mean, combined.error,
                     combined.systems > 0 ? std::string() : values.front().rule};  // its reason
  }
  apply_meaning_rules(scalars, config, systems);
  if (config.dynamics.mode == cli::DynamicsMode::brownian) {
    // The free EDBD particle (physics.md sec. 4), exact (error 0): D0 = kT dt_t / (2 m), the time
    // scale tau_t = a^2 / D0 and, with a rotational bath, Dr0 = kT dt_r / (2 I), tau_r = 1 / Dr0;
    // the measured D also normalised by them.
    const double d0 = theory::edbd_translational_diffusion(config.system.kT, config.system.mass, config.dynamics.dt_t);
    scalars["D0"] = {d0, 0.0, ""};
    scalars["tau_t"] = {theory::translational_time_scale(config.system.radius, d0), 0.0, ""};
    scalars["D_t_long_over_D0"] = {scalars["D_t_long"].value / d0, scalars["D_t_long"].error / d0,
                                   scalars["D_t_long"].reason};
    scalars["D_t_short_over_D0"] = {scalars["D_t_short"].value / d0, scalars["D_t_short"].error / d0,
                                    scalars["D_t_short"].reason};
    if (std::isfinite(config.dynamics.dt_r)) {
      const double dr0 = theory::edbd_rotational_diffusion(config.system.kT, cli::moment_of_inertia(config), config.dynamics.dt_r);
      scalars["Dr0"] = {dr0, 0.0, ""};
      scalars["tau_r"] = {theory::rotational_time_scale(dr0), 0.0, ""};
      scalars["D_r_over_Dr0"] = {scalars["D_r"].value / dr0, scalars["D_r"].error / dr0, scalars["D_r"].reason};
    }
  }
  std::vector<std::filesystem::path> csvs;
  for (const Table& t : tables) {
    if (std::find(table_names.begin(), table_names.end(), t.name) == table_names.end())
      throw std::logic_error("analysis table '" + t.name + "' missing from table_names");
    csvs.push_back(csv_path(invocation.output, t.name));
  }
  // All or none (a full disk): never a results file without its tables, or old tables beside it.
  io::write_results_and_csvs(invocation.output, tables, scalars, provenance(invocation), csvs);
  for (const auto& [name, s] : scalars)
    invocation.log() << "  " << name << " = " << s.value << " +- " << s.error
                     << (s.reason.empty() ? std::string() : " (" + s.reason + ")") << "\n";
  invocation.log() << invocation.program << ": wrote " << invocation.output << " and "
                   << csv_path(invocation.output, "*").string() << " (" << systems.size() << " system(s))\n";
  return 0;
}

}  // namespace edbd::pipeline
