// GSL fits of diffusion coefficients (analysis/fits.hpp): exact synthetic curves (the fits and
// their range rules must return the parameters to rounding), the ensemble combination, and the
// D_t and D_r fits on a simulated free Brownian (EDBD) system against kT dt_t / (2 m) and
// kT dt_r / (2 I) within 2 %.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "analysis/correlations.hpp"
#include "analysis/fits.hpp"
#include "core/initial_state.hpp"
#include "core/particles.hpp"
#include "core/simulation.hpp"
#include "theory/free_brownian.hpp"

using namespace edbd;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
std::vector<double> log_lags(double from, double to, double per_decade) {
  std::vector<double> t;
  for (int j = 0;; ++j) {
    const double x = from * std::pow(10.0, j / per_decade);
    if (x > to * (1 + 1e-12)) break;
    t.push_back(x);
  }
  return t;
}
}  // namespace

TEST_CASE("analysis: fits recover the parameters of exact synthetic curves and document their ranges",
          "[analysis]") {
  const double kT = 0.65, m = 1.7, dt = 0.01;
  const double D = theory::edbd_translational_diffusion(kT, m, dt);
  const auto t = log_lags(1e-4, 10.0, 10.0);
  std::vector<double> msd, se;
  for (double x : t) {
    msd.push_back(theory::free_msd_phase_averaged(x, kT, m, dt));
    se.push_back(1e-3 * msd.back());
  }
  const std::vector<std::size_t> groups(t.size(), 8);
  // (a) long time: the intercept absorbs -2 D dt; the slope rule starts where
  // ln((2t - dt/3)/(t - dt/3))/ln 2 <= 1.05, i.e. t >= ~5.2 dt.
  const auto a = analysis::fit_long_time_diffusion(t, msd, se, groups);
  INFO("long-time fit " << a.value << " +- " << a.error << " over [" << a.t_min << ", " << a.t_max << "], "
                        << a.rule << ", intercept " << a.second);
  CHECK(a.value == Approx(D).epsilon(1e-9));
  CHECK(a.second == Approx(-2.0 * D * dt).epsilon(1e-6));
  CHECK(a.t_min > 5.0 * dt);
  CHECK(a.t_min < 7.0 * dt);
  CHECK(a.t_max == Approx(10.0));
  CHECK(a.rule.rfind("slope", 0) == 0);
  // (b) short time over [dt, 3 dt]: exact.
  const auto b = analysis::fit_short_time_diffusion(t, msd, se, groups, dt);
  CHECK(b.value == Approx(D).epsilon(1e-9));
  CHECK(b.t_min >= dt * (1 - 1e-9));
  CHECK(b.t_max <= 3 * dt * (1 + 1e-9));
  CHECK(b.points >= 4);
  // Points with fewer than 2 origin groups are not used.
  auto few = groups;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > 1.0) few[i] = 1;
  const auto a2 = analysis::fit_long_time_diffusion(t, msd, se, few);
  CHECK(a2.t_max <= 1.0);
  CHECK(a2.value == Approx(D).epsilon(1e-9));
  // Sub-diffusive everywhere (MSD ~ t^0.6): fallback to the last decade, and it says so.
  std::vector<double> sub;
  for (double x : t) sub.push_back(std::pow(x, 0.6));
  const auto c = analysis::fit_long_time_diffusion(t, sub, se, groups);
  CHECK(c.rule.rfind("fallback", 0) == 0);
  CHECK(c.t_min == Approx(1.0));
  // (c) P_2 = A exp(-6 D_r t) over 0.05 < P_2 < 0.9.
  const double D_r = 3.3, A = 0.93;
  std::vector<double> p2, s2;
  for (double x : t) {
    p2.push_back(x < 1e-3 ? 1.0 - x : A * std::exp(-6.0 * D_r * x));  // a short-time part outside the window
    s2.push_back(1e-3);
  }
  const auto r = analysis::fit_rotational_diffusion(t, p2, s2, groups);
  INFO("rotational fit " << r.value << " +- " << r.error << " A " << r.second << " " << r.rule);
  CHECK(r.value == Approx(D_r).epsilon(1e-8));
  CHECK(r.second == Approx(A).epsilon(1e-8));
  CHECK(A * std::exp(-6.0 * D_r * r.t_min) < 0.9);
  CHECK(A * std::exp(-6.0 * D_r * r.t_max) > 0.05);
  // (d) ensemble: mean, spread SE, propagated fit error, max of both.
  std::vector<analysis::Estimate> sys(4);
  const double vals[4] = {1.0, 1.2, 0.9, 1.1}, errs[4] = {0.01, 0.02, 0.01, 0.02};
  for (int i = 0; i < 4; ++i) sys[i].value = vals[i], sys[i].error = errs[i], sys[i].t_min = i, sys[i].t_max = 10 + i;
  const auto comb = analysis::combine_systems(sys);
  const double sd = std::sqrt((0.05 * 0.05 + 0.15 * 0.15 + 0.15 * 0.15 + 0.05 * 0.05) / 3.0);
  CHECK(comb.mean == Approx(1.05));
  CHECK(comb.spread_error == Approx(sd / 2.0));
  CHECK(comb.fit_error == Approx(std::sqrt(0.0001 + 0.0004 + 0.0001 + 0.0004) / 4.0));
  CHECK(comb.error == Approx(sd / 2.0));
  CHECK(comb.systems == 4);
  CHECK(comb.t_min == 0.0);
  CHECK(comb.t_max == 13.0);
  // Identical systems: the spread vanishes, the fit errors remain.
  for (auto& s : sys) s.value = 2.0;
  CHECK(analysis::combine_systems(sys).error == Approx(std::sqrt(0.001) / 4.0));
  // A failed fit (NaN) is skipped; one system: its own error.
  sys.resize(2);
  sys[1].value = std::nan("");
  const auto one = analysis::combine_systems(sys);
  CHECK(one.systems == 1);
  CHECK(one.error == Approx(0.01));
}

TEST_CASE("analysis: D_t and D_r fits on a simulated free Brownian system recover kT dt/(2m) and kT dt_r/(2I)",
          "[analysis][slow]") {
  // A very dilute gas of tiny spheres (zero collisions, asserted), units not 1: kT = 0.65,
  // m = 1.7, a = 8e-4, k = 0.4 (I = k m a^2), dt_t = 1e-3, dt_r with x_r = kT dt_r^2 / I = 0.02.
  // EDBD forms (physics.md s7): MSD = 6 D_t (t - dt_t/3) for t >= dt_t (origins spread over the
  // redraw phase: origin spacing (50 + golden ratio) dt_t), so the long-time fit uses the slope
  // only (the intercept absorbs -2 D_t dt_t) and the short-time fit uses the exact form.
  // <P_2> decays at 6 D_r (1 + x_r/12) (theory::brownian_rotor_long_time_rate): the fitted D_r is
  // divided by (1 + x_r/12) = 1.0017 before the comparison (the raw value is also within 2 %).
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = 2000;
  const double kT = 0.65, m = 1.7, a = 8e-4, kI = 0.4;
  const double inertia = kI * m * a * a;
  const double dt_t = 1e-3;
  const double x_r = 0.02;
  const double dt_r = std::sqrt(x_r * inertia / kT);
  const double D_t = theory::edbd_translational_diffusion(kT, m, dt_t);
  const double D_r = theory::edbd_rotational_diffusion(kT, inertia, dt_r);
  const double box_edge = 10.0;

  ParticleState s = ParticleState::uniform(n, a, m, kI);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, box_edge);
  for (auto& r : s.position) r = Vec3(u(rng), u(rng), u(rng));
  assign_maxwell_boltzmann(s, kT, 32);
  assign_random_orientations(s, 33);
  SimulationOptions options;
  options.kT = kT;
  options.translational_redraw_interval = dt_t;
  options.rotational_redraw_interval = dt_r;
  options.seed = 34;
  Simulation sim(std::move(s), Box(box_edge), options);

  // Schedule: 40 origins (50 + 0.618...) dt_t apart, starting off the redraw clocks; log-spaced
  // lags 1e-5 ... < spacing, 10 per decade; windows do not overlap (max_lag = spacing).
  const int origins = 40;
  const double spacing = (50.0 + 0.5 * (std::sqrt(5.0) - 1.0)) * dt_t;
  const double t_start = 0.01234;
  std::vector<double> times;
  for (int o = 0; o <= origins; ++o) {
    const double t0 = t_start + o * spacing;
    times.push_back(t0);
    if (o == origins) break;
    for (double l : log_lags(1e-5, spacing, 10.0))
      if (l < spacing * (1 - 1e-9)) times.push_back(t0 + l);
  }
  analysis::LagOptions opt;
  opt.max_lag = spacing * (1 + 1e-9);
  analysis::CorrelationAccumulator acc(times, {}, opt);
  REQUIRE(acc.exact_lags());
  REQUIRE(acc.origins().size() == static_cast<std::size_t>(origins));
  std::vector<Vec3> pos(n), ax(n);
  double analysis_time = 0.0;
  for (std::size_t f = 0; f < times.size(); ++f) {
    sim.run_until(times[f]);
    for (uint32_t i = 0; i < n; ++i) {
      pos[i] = sim.unwrapped_position(i);
      ax[i] = sim.orientation(i) * Vec3::UnitZ();
    }
    const auto t_a = std::chrono::steady_clock::now();
    acc.add_frame(f, pos, ax);
    analysis_time += seconds_since(t_a);
  }
  INFO("collisions " << sim.counters().collisions);
  REQUIRE(sim.counters().collisions == 0);
  const auto res = acc.results();

  const auto lt = analysis::fit_long_time_diffusion(res);
  const auto st = analysis::fit_short_time_diffusion(res, dt_t);
  const auto rot = analysis::fit_rotational_diffusion(res);
  const double correction = theory::brownian_rotor_long_time_rate(2, kT, inertia, dt_r) / (6.0 * D_r);
  const double D_r_fit = rot.value / correction;
  WARN("free Brownian: D_t = kT dt/(2m) = " << D_t << "; long-time fit " << lt.value << " +- " << lt.error
       << " (" << (lt.value / D_t - 1) * 100 << " %, " << lt.points << " points over [" << lt.t_min << ", "
       << lt.t_max << "] = [" << lt.t_min / dt_t << ", " << lt.t_max / dt_t << "] dt_t, " << lt.rule
       << ", chi2/dof " << lt.chi2_dof << "); short-time fit " << st.value << " +- " << st.error << " ("
       << (st.value / D_t - 1) * 100 << " %, " << st.points << " points)");
  WARN("free Brownian: D_r = kT dt_r/(2I) = " << D_r << "; P2 fit " << rot.value << " +- " << rot.error
       << " (raw " << (rot.value / D_r - 1) * 100 << " %), corrected by 1 + x_r/12 = " << correction << ": "
       << D_r_fit << " (" << (D_r_fit / D_r - 1) * 100 << " %), A = " << rot.second << ", " << rot.points
       << " points over [" << rot.t_min / dt_r << ", " << rot.t_max / dt_r << "] dt_r, chi2/dof " << rot.chi2_dof);
  WARN("free Brownian test: " << seconds_since(start) << " s (analysis " << analysis_time << " s, "
       << times.size() << " frames, " << acc.planned_pairs() << " pairs)");
  CHECK(std::abs(lt.value - D_t) < 0.02 * D_t);
  CHECK(std::abs(lt.value - D_t) < 3.0 * lt.error);
  CHECK(lt.t_min >= 4.0 * dt_t);
  CHECK(std::abs(st.value - D_t) < 0.02 * D_t);
  CHECK(std::abs(D_r_fit - D_r) < 0.02 * D_r);
  CHECK(std::abs(D_r_fit - D_r) < 3.0 * rot.error / correction);
  CHECK(std::abs(rot.value - D_r) < 0.02 * D_r);
  CHECK(rot.error < 0.01 * D_r);
}

TEST_CASE("analysis: short-time fit with time origins on redraws uses the exact cusped MSD", "[analysis][fits]") {
  // Free EDBD MSD from an origin at a redraw, 3 (kT/m) (n dt^2 + s^2), at log-spaced lags that
  // fall between the redraws: the redraw-aligned model recovers D exactly, the phase-averaged
  // 6 D (t - dt/3) does not (it is the wrong shape for these origins).
  const double kT = 0.65, mass = 1.7, dt = 0.02, d = kT * dt / (2.0 * mass);
  std::vector<double> lag, msd, se;
  std::vector<std::size_t> groups;
  for (int j = 0; j < 30; ++j) {
    lag.push_back(0.001 * std::pow(10.0, j / 10.0));
    msd.push_back(edbd::theory::free_msd_from_redraw(lag.back(), kT, mass, dt));
    se.push_back(1e-3 * msd.back());
    groups.push_back(4);
  }
  edbd::analysis::ShortTimeFitOptions aligned;
  aligned.origins_at_redraws = true;
  const auto exact = edbd::analysis::fit_short_time_diffusion(lag, msd, se, groups, dt, aligned);
  CHECK(exact.value == Approx(d).epsilon(1e-9));
  const auto averaged = edbd::analysis::fit_short_time_diffusion(lag, msd, se, groups, dt);
  CHECK(std::abs(averaged.value / d - 1.0) > 0.02);
}

namespace {

// Correlations of N independent 3D random walks (diffusion coefficient D) on a production-like
// schedule: 4 overlapping origins over [0, T], each with log-spaced lags (10 per decade) to T.
analysis::CorrelationResults random_walk_system(std::mt19937_64& rng, std::size_t n, double D, double T) {
  std::vector<double> origins{0.0, 0.25 * T, 0.5 * T, 0.75 * T}, times{T};
  for (double o : origins) {
    times.push_back(o);
    for (double l : log_lags(0.01, T, 10.0))
      if (o + l <= T) times.push_back(o + l);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
              times.end());
  analysis::LagOptions opt;
  opt.origin_times = origins;
  analysis::CorrelationAccumulator acc(times, {}, opt);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> r(n, Vec3::Zero());
  double t = 0.0;
  for (std::size_t f = 0; f < times.size(); ++f) {
    const double s = std::sqrt(2.0 * D * (times[f] - t));
    for (auto& x : r) x += s * Vec3(g(rng), g(rng), g(rng));
    t = times[f];
    acc.add_frame(f, r, std::vector<Vec3>{});
  }
  return acc.results();
}

}  // namespace

TEST_CASE("analysis: ensemble fit of D has a calibrated delete-one-system jackknife error",
          "[analysis][fits][ensemble]") {
  // 40 independent ensembles of M = 6 systems of 60 random walkers (D = 0.37, T = 50). Over the
  // ensembles z = (D_fit - D) / error should have <z^2> near 1: the jackknife error with M - 1 = 5
  // degrees of freedom gives <z^2> = 5/3 for Student-t z; with 40 ensembles the statistical
  // uncertainty of <z^2> is about 0.5, so 0.4 < <z^2> < 3.5 holds unless the error is off by a
  // factor of ~1.6 or more. The single-system curve-fit error (origins overlap; lags correlated)
  // is known to be too small: its <z^2> over the same systems must exceed the jackknife's.
  std::mt19937_64 rng(20261213);
  const double D = 0.37;
  const int ensembles = 40, M = 6;
  double z2_jack = 0.0, z2_single = 0.0;
  int singles = 0;
  for (int e = 0; e < ensembles; ++e) {
    std::vector<analysis::CorrelationResults> systems;
    for (int m = 0; m < M; ++m) systems.push_back(random_walk_system(rng, 60, D, 50.0));
    const auto fit = analysis::long_time_diffusion_fit();
    const analysis::Estimate est = analysis::fit_ensemble(systems, fit);
    REQUIRE(std::isfinite(est.value));
    REQUIRE(est.error > 0.0);
    z2_jack += std::pow((est.value - D) / est.error, 2) / ensembles;
    for (const auto& s : systems) {
      const analysis::Estimate one = fit(s, nullptr);
      if (std::isfinite(one.value) && one.error > 0.0) z2_single += std::pow((one.value - D) / one.error, 2), ++singles;
    }
  }
  z2_single /= singles;
  WARN("ensemble jackknife <z^2> = " << z2_jack << "; single-system fit error <z^2> = " << z2_single);
  CHECK(z2_jack > 0.4);
  CHECK(z2_jack < 3.5);
  CHECK(z2_single > z2_jack);
}

TEST_CASE("analysis: ensemble correlations average the systems and refuse different schedules",
          "[analysis][fits][ensemble]") {
  std::mt19937_64 rng(7);
  std::vector<analysis::CorrelationResults> systems{random_walk_system(rng, 20, 1.0, 10.0),
                                                    random_walk_system(rng, 20, 1.0, 10.0),
                                                    random_walk_system(rng, 20, 1.0, 10.0)};
  const auto mean = analysis::ensemble_correlations(systems);
  const auto without_first = analysis::ensemble_correlations(systems, 0);
  for (std::size_t i = 0; i < mean.lag.size(); i += 7) {
    const double expected = (systems[0].msd.mean[i] + systems[1].msd.mean[i] + systems[2].msd.mean[i]) / 3.0;
    CHECK(mean.msd.mean[i] == Approx(expected).epsilon(1e-14));
    CHECK(without_first.msd.mean[i] == Approx((systems[1].msd.mean[i] + systems[2].msd.mean[i]) / 2.0).epsilon(1e-14));
    CHECK(mean.groups[i] == systems[0].groups[i] + systems[1].groups[i] + systems[2].groups[i]);
    if (systems[0].groups[i] < 2) CHECK(std::isnan(mean.msd.se[i]));
    double var = 0.0;
    for (const auto& s : systems) var += std::pow(s.msd.mean[i] - expected, 2);
    if (systems[0].groups[i] >= 2) CHECK(mean.msd.se[i] >= std::sqrt(var / 2.0 / 3.0) * (1 - 1e-12));
  }
  systems.push_back(random_walk_system(rng, 20, 1.0, 12.0));  // another schedule
  CHECK_THROWS_WITH(analysis::ensemble_correlations(systems), Catch::Contains("lag bins"));
}
