// Time correlation functions (analysis/correlations.hpp) on synthetic trajectories whose answers
// are known: a Gaussian random walk (MSD = 6 D t, alpha_2 = 0, D), rotational diffusion by small
// random rotations (<P_l> = f_l^n ~ exp(-l(l+1) D_r t)), and ballistic motion with uniform rotation
// (every lag exact to rounding: checks the lag bookkeeping).
//
// Statistics: the random walks use independent windows (origins further apart than the largest
// lag, max_lag = window), so the across-origin jackknife SE is a valid error; tolerances are 3 SE
// with fixed seeds. Units are not 1: D = 0.37, step dt = 0.013, D_r = 0.8.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "analysis/correlations.hpp"
#include "analysis/fits.hpp"
#include "theory/free_brownian.hpp"

using namespace edbd;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Log-spaced integer step offsets {0, round(10^(j / per_decade))} < window, unique.
std::vector<int> log_steps(int window, double per_decade) {
  std::set<int> s{0};
  for (int j = 0;; ++j) {
    const int v = static_cast<int>(std::lround(std::pow(10.0, j / per_decade)));
    if (v >= window) break;
    s.insert(v);
  }
  return {s.begin(), s.end()};
}

// Frames at o * window + offset (o < origins) and the final step origins * window.
std::vector<int> windowed_schedule(int window, int origins, const std::vector<int>& offsets) {
  std::vector<int> steps;
  for (int o = 0; o < origins; ++o)
    for (int s : offsets) steps.push_back(o * window + s);
  steps.push_back(origins * window);
  return steps;
}

}  // namespace

TEST_CASE("analysis: Gaussian random walk gives MSD = 6 D t, alpha_2 = 0 and D (exact and log lags)",
          "[analysis]") {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = 2000;
  const double D = 0.37, dt = 0.013, t0 = 5.0;
  const int window = 200, origins = 40;  // independent windows of 200 steps
  const auto offsets = log_steps(window, 8.0);
  const auto steps = windowed_schedule(window, origins, offsets);
  std::vector<double> times;
  for (int s : steps) times.push_back(t0 + s * dt);

  analysis::LagOptions exact_opt;
  exact_opt.max_lag = window * dt * (1 + 1e-9);
  analysis::LagOptions log_opt = exact_opt;
  log_opt.binning = analysis::LagBinning::logarithmic;
  log_opt.max_total_pairs = 0;
  const std::vector<double> k = {1.3, 4.1};
  analysis::CorrelationAccumulator exact(times, k, exact_opt);
  analysis::CorrelationAccumulator logb(times, k, log_opt);
  REQUIRE(exact.exact_lags());
  REQUIRE(!logb.exact_lags());
  REQUIRE(exact.origins().size() == static_cast<std::size_t>(origins));  // detected

  std::mt19937_64 rng(2024);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> box(0.0, 50.0);
  std::vector<Vec3> r(n);
  for (auto& x : r) x = Vec3(box(rng), box(rng), box(rng));
  const double step_sd = std::sqrt(2.0 * D * dt);  // variance 2 D dt per component per step
  std::size_t next = 0;
  for (int s = 0; s <= steps.back(); ++s) {
    if (s > 0)
      for (auto& x : r) x += step_sd * Vec3(gauss(rng), gauss(rng), gauss(rng));
    if (s == steps[next]) {
      exact.add_frame(next, r, std::vector<Vec3>{});
      logb.add_frame(next, r, std::vector<Vec3>{});
      ++next;
    }
  }
  const double gen_time = seconds_since(start);
  const auto re = exact.results();
  const auto rl = logb.results();
  CHECK(re.frames_missing == 0);
  CHECK(re.p1.mean.empty());
  // Exact lags: exactly the offsets (lag window = origin to the next origin included).
  REQUIRE(re.lag.size() == offsets.size());
  for (std::size_t b = 0; b < re.lag.size(); ++b) {
    const double lag = (b + 1 < offsets.size() ? offsets[b + 1] : window) * dt;
    CHECK(re.lag[b] == Approx(lag).epsilon(1e-12));
    CHECK(re.groups[b] == static_cast<std::size_t>(origins));
    CHECK(re.pairs[b] == static_cast<std::size_t>(origins));
  }
  int worst_bin = -1;
  double worst = 0.0;
  for (const auto* res : {&re, &rl}) {
    const bool is_exact = res == &re;
    for (std::size_t b = 0; b < res->lag.size(); ++b) {
      if (res->groups[b] < 10) continue;  // log bins at the window edge with few groups
      const double t = res->lag[b];
      const double msd = 6.0 * D * t;
      const double dev = (res->msd.mean[b] - msd) / res->msd.se[b];
      if (std::abs(dev) > worst) worst = std::abs(dev), worst_bin = static_cast<int>(b);
      INFO((is_exact ? "exact" : "log") << " bin " << b << " lag " << t << ": MSD " << res->msd.mean[b]
                                        << " +- " << res->msd.se[b] << " vs " << msd << "; alpha_2 "
                                        << res->alpha2.mean[b] << " +- " << res->alpha2.se[b]);
      CHECK(std::abs(res->msd.mean[b] - msd) < 3.0 * res->msd.se[b]);
      if (is_exact) {
        CHECK(std::abs(res->alpha2.mean[b]) < 3.0 * res->alpha2.se[b]);
        // The SE is sensible: independent windows, relative SE = sqrt(2/3 / (N origins)) (~0.4 %).
        const double ideal = std::sqrt(2.0 / 3.0 / (n * res->pairs[b])) * msd;
        CHECK(res->msd.se[b] < 1.5 * ideal);
        CHECK(res->msd.se[b] > 0.6 * ideal);
        CHECK(res->msd.particle_se[b] == Approx(ideal).epsilon(0.1));
      } else {
        // Log bins mix lags: the displacements are a Gaussian mixture, alpha_2 = var(t)/<t>^2 > 0,
        // at most ((t_high - t_low) / (2 t_low))^2 (documented bias of the log mode).
        const double mix = std::pow((res->lag_high[b] - res->lag_low[b]) / (2.0 * res->lag_low[b]), 2);
        CHECK(res->alpha2.mean[b] > -3.0 * res->alpha2.se[b]);
        CHECK(res->alpha2.mean[b] < mix + 3.0 * res->alpha2.se[b]);
      }
      for (std::size_t a = 0; a < k.size(); ++a) {
        // Gaussian displacement: F_s = exp(-k^2 MSD / 6) exactly in expectation (bin-averaged in
        // log mode: average of exp over the bin's lags, checked only in exact mode).
        if (!is_exact) continue;
        const double fs = std::exp(-k[a] * k[a] * D * t);
        CHECK(std::abs(res->fs[a].mean[b] - fs) < 3.0 * res->fs[a].se[b] + 1e-12);
      }
    }
  }
  WARN("random walk: worst MSD deviation " << worst << " SE (bin " << worst_bin << "); " << re.lag.size()
                                           << " exact lags, " << rl.lag.size() << " log bins; generation "
                                           << gen_time << " s");
  // D from the long-time fit (slope within 5 % of 1 everywhere here).
  const auto fe = analysis::fit_long_time_diffusion(re);
  const auto fl = analysis::fit_long_time_diffusion(rl);
  WARN("random walk D fit: exact lags " << fe.value << " +- " << fe.error << " over [" << fe.t_min << ", "
                                        << fe.t_max << "] (" << fe.points << " points, " << fe.rule
                                        << "); log bins " << fl.value << " +- " << fl.error << "; D = " << D);
  for (const auto* f : {&fe, &fl}) {
    CHECK(std::abs(f->value - D) < 0.02 * D);
    CHECK(std::abs(f->value - D) < 3.0 * f->error);
    CHECK(f->error < 0.01 * D);
  }
  WARN("random walk test: " << seconds_since(start) << " s");
}

TEST_CASE("analysis: synthetic rotational diffusion gives <P1> = exp(-2 D_r t), <P2> = exp(-6 D_r t) and D_r",
          "[analysis]") {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = 2000;
  const double D_r = 0.8;
  const double x = 0.01;             // variance of each rotation-vector component per step
  const double dt = x / (2.0 * D_r);  // = 2 D_r dt
  const int window = 160, origins = 40;  // 6 D_r (window dt) = 4.8
  const auto offsets = log_steps(window, 10.0);
  const auto steps = windowed_schedule(window, origins, offsets);
  std::vector<double> times;
  for (int s : steps) times.push_back(-3.0 + s * dt);
  analysis::LagOptions opt;
  opt.max_lag = window * dt * (1 + 1e-9);
  analysis::CorrelationAccumulator acc(times, {}, opt);
  REQUIRE(acc.exact_lags());

  std::mt19937_64 rng(78);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Quat> q(n);
  for (auto& qi : q) {
    qi = Quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
    qi.normalize();
  }
  const std::vector<Vec3> r(n, Vec3(1.0, 2.0, 3.0));
  const double sd = std::sqrt(x);
  std::size_t next = 0;
  for (int s = 0; s <= steps.back(); ++s) {
    if (s > 0)
      for (auto& qi : q) {
        const Vec3 th = sd * Vec3(gauss(rng), gauss(rng), gauss(rng));  // space-frame rotation vector
        const double a = th.norm();
        qi = (Quat(Eigen::AngleAxisd(a, th / a)) * qi).normalized();
      }
    if (s == steps[next]) acc.add_frame(next++, r, q);
  }
  const auto res = acc.results();
  REQUIRE(res.p1.mean.size() == res.lag.size());
  double worst = 0.0;
  for (std::size_t b = 0; b < res.lag.size(); ++b) {
    const double t = res.lag[b];
    const double nsteps = std::round(t / dt);
    // Exact per-step factor of a Gaussian rotation vector of variance x per component: the free
    // rotor factor f_l with kT s^2 / I = x; and the diffusion limit exp(-l(l+1) D_r t).
    const double f1 = std::pow(theory::free_rotor_factor(1, std::sqrt(x), 1.0, 1.0), nsteps);
    const double f2 = std::pow(theory::free_rotor_factor(2, std::sqrt(x), 1.0, 1.0), nsteps);
    const double e1 = std::exp(-2.0 * D_r * t), e2 = std::exp(-6.0 * D_r * t);
    INFO("lag " << t << ": <P1> " << res.p1.mean[b] << " +- " << res.p1.se[b] << " (exp " << e1 << ", exact "
                << f1 << "); <P2> " << res.p2.mean[b] << " +- " << res.p2.se[b] << " (exp " << e2
                << ", exact " << f2 << ")");
    CHECK(res.groups[b] == static_cast<std::size_t>(origins));
    CHECK(std::abs(res.p1.mean[b] - e1) < 3.0 * res.p1.se[b]);
    CHECK(std::abs(res.p2.mean[b] - e2) < 3.0 * res.p2.se[b]);
    CHECK(std::abs(res.p1.mean[b] - f1) < 3.0 * res.p1.se[b]);
    CHECK(std::abs(res.p2.mean[b] - f2) < 3.0 * res.p2.se[b]);
    CHECK(res.p2.se[b] < 0.004);
    worst = std::max({worst, std::abs(res.p1.mean[b] - e1) / res.p1.se[b], std::abs(res.p2.mean[b] - e2) / res.p2.se[b]});
  }
  const auto fit = analysis::fit_rotational_diffusion(res);
  const auto fit1 = analysis::fit_rotational_diffusion(res, {.l = 1, .lower = 0.05, .upper = 0.9});
  WARN("rotational diffusion: worst <P_l> deviation " << worst << " SE; D_r from P2 " << fit.value << " +- "
                                                      << fit.error << " (A = " << fit.second << ", " << fit.points
                                                      << " points over [" << fit.t_min << ", " << fit.t_max
                                                      << "]), from P1 " << fit1.value << " +- " << fit1.error
                                                      << "; D_r = " << D_r << "; " << seconds_since(start) << " s");
  CHECK(std::abs(fit.value - D_r) < 0.02 * D_r);
  CHECK(std::abs(fit.value - D_r) < 3.0 * fit.error);
  CHECK(fit.error < 0.01 * D_r);
  CHECK(std::abs(fit.second - 1.0) < 0.02);
  CHECK(std::abs(fit1.value - D_r) < 0.02 * D_r);
}

TEST_CASE("analysis: ballistic motion and uniform rotation are exact at every lag (lag bookkeeping)",
          "[analysis]") {
  // Equal speeds v, random directions: MSD = v^2 t^2, <dr^4> = v^4 t^4, alpha_2 = -2/5 exactly;
  // F_s = sinc(k v t); axes rotating at angular speed w_i about an axis normal to u: P_1 = cos(w t).
  // An awkward produce-like schedule: start 1234.5678, 5 origins 3.7 apart, log lags from 1e-3 up
  // to the end (windows overlap), plus regular frames every 0.9.
  const std::size_t n = 64;
  const double v = 0.83, start = 1234.5678, duration = 18.5;
  std::vector<double> times{start + duration};
  std::vector<double> origin_times;
  for (int o = 0; o < 5; ++o) {
    const double t0 = start + duration * o / 5.0;
    origin_times.push_back(t0);
    times.push_back(t0);
    for (int j = 0;; ++j) {
      const double lag = 1e-3 * std::pow(10.0, j / 7.0);
      if (t0 + lag > start + duration) break;
      times.push_back(t0 + lag);
    }
  }
  for (int m = 1; start + 0.9 * m < start + duration; ++m) times.push_back(start + 0.9 * m);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());

  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Vec3> r0(n), vel(n), u0(n), axis(n);
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) {
    r0[i] = Vec3(gauss(rng), gauss(rng), gauss(rng)) * 10.0;
    vel[i] = v * Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    u0[i] = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    axis[i] = u0[i].cross(Vec3(gauss(rng), gauss(rng), gauss(rng))).normalized();
    w[i] = 0.2 + 0.1 * static_cast<double>(i % 7);
  }
  auto frame = [&](double t, std::vector<Vec3>& pos, std::vector<Vec3>& ax) {
    pos.resize(n), ax.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      pos[i] = r0[i] + vel[i] * (t - start);
      ax[i] = Eigen::AngleAxisd(w[i] * (t - start), axis[i]) * u0[i];
    }
  };
  const std::vector<double> k = {2.2};
  analysis::LagOptions opt;
  opt.origin_times = origin_times;
  opt.k_directions = analysis::cubic_k_directions();
  analysis::CorrelationAccumulator acc(times, k, opt);
  REQUIRE(acc.exact_lags());
  // Detection finds the same origins.
  CHECK(analysis::detect_origins(times) == acc.origins());
  analysis::LagOptions lopt;
  lopt.binning = analysis::LagBinning::logarithmic;
  lopt.max_total_pairs = 0;
  analysis::CorrelationAccumulator logb(times, k, lopt);
  // Frames added in reverse order: the accumulator must not care.
  std::vector<Vec3> pos, ax;
  for (std::size_t f = times.size(); f-- > 0;) {
    frame(times[f], pos, ax);
    acc.add_frame(f, pos, ax);
    logb.add_frame(f, pos, ax);
  }
  const auto res = acc.results();
  // Independent bookkeeping: every (origin, later frame) pair, grouped by lag.
  std::vector<double> pair_lags;
  for (double t0 : origin_times)
    for (double t : times)
      if (t > t0) pair_lags.push_back(t - t0);
  std::size_t total = 0;
  for (std::size_t b = 0; b < res.lag.size(); ++b) total += res.pairs[b];
  CHECK(total == pair_lags.size());
  double worst_msd = 0.0, worst_p1 = 0.0;
  for (std::size_t b = 0; b < res.lag.size(); ++b) {
    const double t = res.lag[b];
    std::size_t expect_pairs = 0;
    for (double l : pair_lags)
      if (std::abs(l - t) <= 1e-9 * t + 1e-11) ++expect_pairs;
    CHECK(res.pairs[b] == expect_pairs);
    CHECK(res.lag_high[b] - res.lag_low[b] <= 1e-9 * t + 1e-11);
    const double msd = v * v * t * t;
    worst_msd = std::max(worst_msd, std::abs(res.msd.mean[b] / msd - 1.0));
    CHECK(res.msd.mean[b] == Approx(msd).epsilon(1e-8));
    CHECK(res.alpha2.mean[b] == Approx(-0.4).epsilon(1e-7));
    double p1 = 0.0, p2 = 0.0, fdir = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double c = std::cos(w[i] * t);
      p1 += c / n, p2 += 0.5 * (3 * c * c - 1) / n;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 d = vel[i] * t;
      double c = 0.0;
      for (const auto& dir : opt.k_directions) c += std::cos(k[0] * dir.normalized().dot(d));
      fdir += c / opt.k_directions.size() / n;
    }
    worst_p1 = std::max(worst_p1, std::abs(res.p1.mean[b] - p1));
    CHECK(res.p1.mean[b] == Approx(p1).margin(1e-9));
    CHECK(res.p2.mean[b] == Approx(p2).margin(1e-9));
    const double kvt = k[0] * v * t;
    CHECK(res.fs[0].mean[b] == Approx(std::sin(kvt) / kvt).margin(1e-9));
    CHECK(res.fs_directional[0].mean[b] == Approx(fdir).margin(1e-9));
  }
  WARN("ballistic: " << res.lag.size() << " exact lags from " << acc.origins().size() << " origins, worst MSD rel. error "
                     << worst_msd << ", worst P1 error " << worst_p1);
  // Log bins: every pair used once; bin lag inside its range; MSD = v^2 <t^2> within v^2 [lo^2, hi^2].
  const auto rl = logb.results();
  std::size_t lp = 0;
  for (std::size_t b = 0; b < rl.lag.size(); ++b) {
    lp += rl.pairs[b];
    CHECK(rl.lag[b] >= rl.lag_low[b]);
    CHECK(rl.lag[b] <= rl.lag_high[b]);
    CHECK(rl.lag_high[b] / rl.lag_low[b] <= std::pow(10.0, 0.1) * (1 + 1e-9));
    CHECK(rl.msd.mean[b] >= v * v * rl.lag_low[b] * rl.lag_low[b] * (1 - 1e-8));
    CHECK(rl.msd.mean[b] <= v * v * rl.lag_high[b] * rl.lag_high[b] * (1 + 1e-8));
  }
  CHECK(lp == times.size() * (times.size() - 1) / 2);
  // The cost cap: at most max_total_pairs pairs, every bin keeps at least one.
  lopt.max_total_pairs = 200;
  analysis::CorrelationAccumulator capped(times, k, lopt);
  CHECK(capped.planned_pairs() <= 200);
  CHECK(capped.bins() == logb.bins());
}
