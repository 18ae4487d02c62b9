#pragma once
// Diffusion coefficients from time correlation functions (GSL fits; physics.md sections 4, 6, 7).
//
// All fits take per-lag arrays (lag t, value y, standard error se, number of independent origin
// groups) as produced by CorrelationAccumulator (correlations.hpp); overloads take its results.
// A point is USABLE when t > 0, y and se are finite, se > 0 and groups >= min_groups (default 2,
// i.e. the across-origin error exists). Weights are 1/se^2.
//
// ERRORS. The fit error is the GSL parameter standard error from the weights (covariance of the
// weighted fit), multiplied by sqrt(chi^2/dof) when that exceeds 1. Caveat: the points of one
// trajectory share origins and are correlated across lags, which this error ignores (it usually
// underestimates the true uncertainty); in ensemble mode combine_systems takes the spread across
// independent systems into account, which is the robust error.
//
// (a) fit_long_time_diffusion: MSD = 6 D t + c by gsl_fit_wlinear (the intercept c absorbs the
//     EDBD offset MSD = 6 D_t (t - dt_t/3) and any short-time regime; D comes from the slope only).
//     Range rule: t_max = the largest usable lag <= max_lag. Local slope at a usable lag t_i:
//       s_i = ln(MSD_j / MSD_i) / ln(t_j / t_i), j = the first usable lag >= slope_lag_factor * t_i
//       (default 2), or, if there is none, backwards from the last usable lag <= t_i / factor.
//     t_min = the smallest usable lag such that every usable lag in [t_min, t_max] has
//     |s - 1| <= slope_tolerance (default 0.05). Fallback when that leaves fewer than min_points
//     (3) points: the last decade [t_max / 10, t_max] (Estimate::rule says which was used).
// (b) fit_short_time_diffusion (Brownian, redraw interval dt_t): MSD = 6 D_s (t - dt_t/3) through
//     the origin in x = t - dt_t/3 (gsl_fit_wmul), over the usable lags dt_t <= t <= 3 dt_t
//     (factors configurable; at least 2 points, else the range is widened to the 2 smallest usable
//     lags >= dt_t). For a free EDBD particle this form is exact for t >= dt_t (phase-averaged
//     origins); in a dense system it measures the short-time diffusion before cages act.
// (c) fit_rotational_diffusion: <P_l>(t) = A exp(-l(l+1) D t) (default l = 2) by
//     gsl_multifit_nlinear (trust region, Levenberg-Marquardt, parameters A and D, weights 1/se^2),
//     started from a weighted linear fit of ln P_l. Range: usable lags with lower < P_l < upper
//     (default 0.05 < P_2 < 0.9), at least 3 points. The amplitude A absorbs the short-time
//     (ballistic, t < dt_r) regime. NOTE: for EDBD the fitted rate is the exact long-time rate
//     l(l+1) D_r (1 + x_r/12 + ...), x_r = kT dt_r^2 / I (theory::brownian_rotor_long_time_rate);
//     the value returned is the apparent D = rate / (l(l+1)), NOT corrected. Divide by
//     (1 + x_r/12) (or choose x_r small) to compare with kT dt_r / (2 I).
// (d) combine_systems: mean of the systems' values; error = max(SE_spread, SE_fit) with
//     SE_spread = sd(values) / sqrt(M) (M >= 2) and SE_fit = sqrt(sum e_i^2) / M (the fit errors
//     propagated through the mean). The spread already contains the fit noise, so the two are not
//     added; the max guards against a spread that is accidentally small for few systems. M = 1:
//     the system's own fit error.
//
// (f) Scalars without meaning (edbd-analyse, pipeline/analyse_stage.cpp): a scalar whose
//     preconditions fail is written as NaN (value and error) with the reason beside it (attribute
//     "reason" of /scalars/<name>, printed once in the log), never as a number:
//     - a fit that fails (no usable range, fewer than 2 origin groups, ...): its Estimate::rule;
//     - D_t_long, D_r of one system with produce.n_origins < 2: no error across time origins;
//     - D_r without anything that randomises spins (no rotational bath: Newtonian, or Brownian
//       with dt_r infinite, and a rule that never changes spins, e.g. smooth): free rotation;
//     - q6 with fewer than 1 bond per particle within the Q6 cutoff (a dilute gas: Q6 of a few
//       bonds is noise, e.g. the FCC-like 0.57 at phi = 0.001);
//     - contact_value with too few pairs near contact, or an error above half its value;
//     - collision_rate, mean_free_time of time-stepping Brownian dynamics: no collisions.
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "analysis/correlations.hpp"

namespace edbd::analysis {

struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double error = std::numeric_limits<double>::quiet_NaN();
  double t_min = std::numeric_limits<double>::quiet_NaN();  // fit range used
  double t_max = std::numeric_limits<double>::quiet_NaN();
  int points = 0;
  // Further fit information.
  double second = std::numeric_limits<double>::quiet_NaN();  // intercept c (a) or amplitude A (c)
  double chi2_dof = std::numeric_limits<double>::quiet_NaN();
  std::string rule;  // which range rule was used, or why the fit failed (value NaN)
};

struct LongTimeFitOptions {
  double slope_tolerance = 0.05;
  double slope_lag_factor = 2.0;
  std::size_t min_groups = 2;
  int min_points = 3;
  double max_lag = std::numeric_limits<double>::infinity();
  // If finite: fit every usable lag in [fixed_min_lag, max_lag], no slope rule.
  double fixed_min_lag = std::numeric_limits<double>::quiet_NaN();
};

struct ShortTimeFitOptions {
  double low_factor = 1.0;   // t >= low_factor * dt_t
  double high_factor = 3.0;  // t <= high_factor * dt_t
  // Time origins on redraw times (the production schedule's): the free MSD at multiples of dt_t
  // is then exactly 6 D t (physics.md sec. 7), not the phase-averaged 6 D (t - dt/3).
  bool origins_at_redraws = false;
  std::size_t min_groups = 2;
};

struct RotationalFitOptions {
  int l = 2;
  double lower = 0.05;  // lower < P_l < upper
  double upper = 0.9;
  std::size_t min_groups = 2;
  double min_lag = 0.0;  // and min_lag <= t <= max_lag
  double max_lag = std::numeric_limits<double>::infinity();
};

Estimate fit_long_time_diffusion(const std::vector<double>& lag, const std::vector<double>& msd,
                                 const std::vector<double>& se, const std::vector<std::size_t>& groups,
                                 const LongTimeFitOptions& options = {});
Estimate fit_long_time_diffusion(const CorrelationResults& r, const LongTimeFitOptions& options = {});

Estimate fit_short_time_diffusion(const std::vector<double>& lag, const std::vector<double>& msd,
                                  const std::vector<double>& se, const std::vector<std::size_t>& groups,
                                  double dt_t, const ShortTimeFitOptions& options = {});
Estimate fit_short_time_diffusion(const CorrelationResults& r, double dt_t,
                                  const ShortTimeFitOptions& options = {});

Estimate fit_rotational_diffusion(const std::vector<double>& lag, const std::vector<double>& pl,
                                  const std::vector<double>& se, const std::vector<std::size_t>& groups,
                                  const RotationalFitOptions& options = {});
// Uses r.p1 for options.l == 1, r.p2 for l == 2.
Estimate fit_rotational_diffusion(const CorrelationResults& r, const RotationalFitOptions& options = {});

struct CombinedEstimate {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double error = std::numeric_limits<double>::quiet_NaN();         // max(spread, fit)
  double spread_error = std::numeric_limits<double>::quiet_NaN();  // sd / sqrt(M), M >= 2
  double fit_error = std::numeric_limits<double>::quiet_NaN();     // sqrt(sum e_i^2) / M
  int systems = 0;                                                 // finite values used
  double t_min = std::numeric_limits<double>::quiet_NaN();         // min / max over systems
  double t_max = std::numeric_limits<double>::quiet_NaN();
};

// Systems whose value is NaN (failed fits) are skipped.
CombinedEstimate combine_systems(const std::vector<Estimate>& systems);

// (e) Ensemble of M independent systems of one state point (same lag bins, checked up to
// rounding): the correlation functions averaged over the systems, each lag's standard error the
// larger of the spread across the systems, sd / sqrt(M), and the systems' own errors propagated
// through the mean (NaN where a system has none: fewer than 2 origin groups there); the groups
// add up over the systems. `skip` leaves one system out.
CorrelationResults ensemble_correlations(const std::vector<CorrelationResults>& systems,
                                         std::size_t skip = static_cast<std::size_t>(-1));

// fit(r, range): the fit of r with its own range rule (range == nullptr), or over the lags
// [range->t_min, range->t_max] only.
using RangeFit = std::function<Estimate(const CorrelationResults&, const Estimate* range)>;

// A fit of the ensemble-mean correlations (M >= 2), with the delete-one-system jackknife error
// sqrt((M-1)/M sum (v_i - v_mean)^2) over the M refits without system i, on the range the full
// ensemble's fit chose (a range rule re-run per replica adds its own discrete jumps): it contains
// every correlation between lags, origins and particles, which the per-curve fit error ignores.
// Error = max(jackknife, fit error of the mean curve); NaN if a refit fails. M = 1: the
// system's own fit.
Estimate fit_ensemble(const std::vector<CorrelationResults>& systems, const RangeFit& fit);

// The three fits as RangeFits (the range overrides the options' range rules).
RangeFit long_time_diffusion_fit(LongTimeFitOptions options = {});
RangeFit rotational_diffusion_fit(RotationalFitOptions options = {});
RangeFit short_time_diffusion_fit(double dt_t, ShortTimeFitOptions options = {});

}  // namespace edbd::analysis
