#include "analysis/fits.hpp"

#include "theory/free_brownian.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace edbd::analysis {

namespace {

// Turns GSL's abort-on-error handler off for the lifetime of the guard (errors are status codes).
struct GslErrorGuard {
  gsl_error_handler_t* old;
  GslErrorGuard() : old(gsl_set_error_handler_off()) {}
  ~GslErrorGuard() { gsl_set_error_handler(old); }
};

void check_sizes(std::size_t n, std::size_t a, std::size_t b, std::size_t c) {
  if (a != n || b != n || c != n) throw std::invalid_argument("fits: arrays of different lengths");
}

bool usable(double t, double y, double se, std::size_t groups, std::size_t min_groups) {
  return t > 0.0 && std::isfinite(t) && std::isfinite(y) && std::isfinite(se) && se > 0.0 &&
         groups >= min_groups;
}

// Weighted linear fit y = c0 + c1 x over the given points; fills value = c1, second = c0.
struct LinearFit {
  double c0, c1, cov00, cov01, cov11, chi2;
  bool ok;
};
LinearFit wlinear(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w) {
  LinearFit f{};
  GslErrorGuard guard;
  f.ok = gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &f.c0, &f.c1, &f.cov00,
                         &f.cov01, &f.cov11, &f.chi2) == GSL_SUCCESS &&
         std::isfinite(f.c1) && std::isfinite(f.cov11);
  return f;
}

double inflation(double chi2, int dof) {
  if (dof <= 0) return 1.0;
  return std::max(1.0, std::sqrt(chi2 / dof));
}

}  // namespace

// ------------------------------------------------------------------------------------------
// (a) long-time D_t
// ------------------------------------------------------------------------------------------

Estimate fit_long_time_diffusion(const std::vector<double>& lag, const std::vector<double>& msd,
                                 const std::vector<double>& se, const std::vector<std::size_t>& groups,
                                 const LongTimeFitOptions& o) {
  check_sizes(lag.size(), msd.size(), se.size(), groups.size());
  Estimate e;
  std::vector<std::size_t> u;  // usable indices, increasing lag
  for (std::size_t i = 0; i < lag.size(); ++i)
    if (usable(lag[i], msd[i], se[i], groups[i], o.min_groups) && msd[i] > 0.0 && lag[i] <= o.max_lag)
      u.push_back(i);
  std::sort(u.begin(), u.end(), [&](std::size_t a, std::size_t b) { return lag[a] < lag[b]; });
  if (u.size() < static_cast<std::size_t>(std::max(o.min_points, 2))) {
    e.rule = "failed: fewer than min_points usable lags";
    return e;
  }
  const std::size_t n = u.size();
  const double t_max = lag[u.back()];
  // Local slopes over a lag factor.
  std::vector<double> slope(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t a = 0; a < n; ++a) {
    const double ta = lag[u[a]];
    std::size_t j = n;
    for (std::size_t b = a + 1; b < n; ++b)
      if (lag[u[b]] >= o.slope_lag_factor * ta) {
        j = b;
        break;
      }
    if (j == n)
      for (std::size_t b = a; b-- > 0;)
        if (lag[u[b]] <= ta / o.slope_lag_factor) {
          j = b;
          break;
        }
    if (j == n) continue;
    slope[a] = std::log(msd[u[j]] / msd[u[a]]) / std::log(lag[u[j]] / ta);
  }
  // Smallest t_min with every slope in [t_min, t_max] within the tolerance.
  std::size_t first = n;
  for (std::size_t a = n; a-- > 0;) {
    if (std::isnan(slope[a])) {
      if (first == n && a + 1 == n) continue;  // the very last point may lack a slope
      break;
    }
    if (std::abs(slope[a] - 1.0) > o.slope_tolerance) break;
    first = a;
  }
  std::vector<std::size_t> sel;
  if (std::isfinite(o.fixed_min_lag)) {
    for (std::size_t i : u)
      if (lag[i] >= o.fixed_min_lag * (1.0 - 1e-12)) sel.push_back(i);
    e.rule = "fixed range";
    if (sel.size() < 2) {
      e.rule = "failed: fewer than 2 usable lags in the fixed range";
      return e;
    }
  } else if (first < n && static_cast<int>(n - first) >= o.min_points) {
    sel.assign(u.begin() + static_cast<std::ptrdiff_t>(first), u.end());
    e.rule = "slope within " + std::to_string(o.slope_tolerance) + " of 1";
  } else {
    for (std::size_t i : u)
      if (lag[i] >= t_max / 10.0 * (1.0 - 1e-12)) sel.push_back(i);
    e.rule = "fallback: last decade of lags";
    if (static_cast<int>(sel.size()) < std::max(o.min_points, 2)) {
      e.rule = "failed: no diffusive range and fewer than min_points in the last decade";
      return e;
    }
  }
  std::vector<double> x, y, w;
  for (std::size_t i : sel) x.push_back(lag[i]), y.push_back(msd[i]), w.push_back(1.0 / (se[i] * se[i]));
  const LinearFit f = wlinear(x, y, w);
  if (!f.ok) {
    e.rule = "failed: gsl_fit_wlinear";
    return e;
  }
  const int dof = static_cast<int>(x.size()) - 2;
  e.value = f.c1 / 6.0;
  e.second = f.c0;
  e.chi2_dof = dof > 0 ? f.chi2 / dof : std::numeric_limits<double>::quiet_NaN();
  e.error = std::sqrt(f.cov11) / 6.0 * inflation(f.chi2, dof);
  e.t_min = x.front();
  e.t_max = x.back();
  e.points = static_cast<int>(x.size());
  return e;
}

Estimate fit_long_time_diffusion(const CorrelationResults& r, const LongTimeFitOptions& o) {
  return fit_long_time_diffusion(r.lag, r.msd.mean, r.msd.se, r.groups, o);
}

// ------------------------------------------------------------------------------------------
// (b) short-time D_t
// ------------------------------------------------------------------------------------------

Estimate fit_short_time_diffusion(const std::vector<double>& lag, const std::vector<double>& msd,
                                  const std::vector<double>& se, const std::vector<std::size_t>& groups,
                                  double dt, const ShortTimeFitOptions& o) {
  check_sizes(lag.size(), msd.size(), se.size(), groups.size());
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("fits: dt_t must be > 0");
  Estimate e;
  std::vector<std::size_t> u;
  for (std::size_t i = 0; i < lag.size(); ++i)
    if (usable(lag[i], msd[i], se[i], groups[i], o.min_groups) && lag[i] >= o.low_factor * dt * (1.0 - 1e-9))
      u.push_back(i);
  std::sort(u.begin(), u.end(), [&](std::size_t a, std::size_t b) { return lag[a] < lag[b]; });
  std::vector<std::size_t> sel;
  for (std::size_t i : u)
    if (lag[i] <= o.high_factor * dt * (1.0 + 1e-9)) sel.push_back(i);
  // Model MSD = 6 D_s x(t): x = t - dt/3 for phase-averaged origins, and for origins on
  // redraws the exact free EDBD shape x = (n dt^2 + s^2) / dt (physics.md sec. 7), which is
  // free_msd_from_redraw with kT/m = 1 divided by 3 dt.
  const auto shape = [&](double t) {
    return o.origins_at_redraws ? theory::free_msd_from_redraw(t, 1.0, 1.0, dt) / (3.0 * dt)
                                : t - dt / 3.0;
  };
  e.rule = std::string(o.origins_at_redraws ? "6 D_s (n dt^2 + s^2) / dt" : "6 D_s (t - dt/3)") + " over [" +
           std::to_string(o.low_factor) + ", " + std::to_string(o.high_factor) + "] dt";
  if (sel.size() < 2) {
    if (u.size() < 2) {
      e.rule = "failed: fewer than 2 usable lags >= dt";
      return e;
    }
    sel.assign(u.begin(), u.begin() + 2);
    e.rule = "widened: the 2 smallest usable lags >= dt";
  }
  std::vector<double> x, y, w;
  for (std::size_t i : sel)
    x.push_back(shape(lag[i])), y.push_back(msd[i]), w.push_back(1.0 / (se[i] * se[i]));
  double c1, cov11, chi2;
  GslErrorGuard guard;
  if (gsl_fit_wmul(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &c1, &cov11, &chi2) != GSL_SUCCESS) {
    e.rule = "failed: gsl_fit_wmul";
    return e;
  }
  const int dof = static_cast<int>(x.size()) - 1;
  e.value = c1 / 6.0;
  e.error = std::sqrt(cov11) / 6.0 * inflation(chi2, dof);
  e.chi2_dof = chi2 / dof;
  e.t_min = lag[sel.front()];
  e.t_max = lag[sel.back()];
  e.points = static_cast<int>(sel.size());
  return e;
}

Estimate fit_short_time_diffusion(const CorrelationResults& r, double dt, const ShortTimeFitOptions& o) {
  return fit_short_time_diffusion(r.lag, r.msd.mean, r.msd.se, r.groups, dt, o);
}

// ------------------------------------------------------------------------------------------
// (c) D_r from <P_l>
// ------------------------------------------------------------------------------------------

namespace {

struct ExpData {
  const double* t;
  const double* y;
  double rate_factor;  // l(l+1)
};

// Residuals f_i = A exp(-c D t_i) - y_i (GSL applies the weights), parameters (A, D).
int exp_f(const gsl_vector* p, void* data, gsl_vector* f) {
  const auto* d = static_cast<const ExpData*>(data);
  const double A = gsl_vector_get(p, 0), D = gsl_vector_get(p, 1);
  for (std::size_t i = 0; i < f->size; ++i)
    gsl_vector_set(f, i, A * std::exp(-d->rate_factor * D * d->t[i]) - d->y[i]);
  return GSL_SUCCESS;
}

int exp_df(const gsl_vector* p, void* data, gsl_matrix* J) {
  const auto* d = static_cast<const ExpData*>(data);
  const double A = gsl_vector_get(p, 0), D = gsl_vector_get(p, 1);
  for (std::size_t i = 0; i < J->size1; ++i) {
    const double e = std::exp(-d->rate_factor * D * d->t[i]);
    gsl_matrix_set(J, i, 0, e);
    gsl_matrix_set(J, i, 1, -A * d->rate_factor * d->t[i] * e);
  }
  return GSL_SUCCESS;
}

}  // namespace

Estimate fit_rotational_diffusion(const std::vector<double>& lag, const std::vector<double>& pl,
                                  const std::vector<double>& se, const std::vector<std::size_t>& groups,
                                  const RotationalFitOptions& o) {
  check_sizes(lag.size(), pl.size(), se.size(), groups.size());
  if (o.l < 1) throw std::invalid_argument("fits: l must be >= 1");
  Estimate e;
  std::vector<std::size_t> sel;
  for (std::size_t i = 0; i < lag.size(); ++i)
    if (usable(lag[i], pl[i], se[i], groups[i], o.min_groups) && pl[i] > o.lower && pl[i] < o.upper &&
        lag[i] >= o.min_lag * (1.0 - 1e-12) && lag[i] <= o.max_lag * (1.0 + 1e-12))
      sel.push_back(i);
  std::sort(sel.begin(), sel.end(), [&](std::size_t a, std::size_t b) { return lag[a] < lag[b]; });
  e.rule = "A exp(-l(l+1) D t) over " + std::to_string(o.lower) + " < P_l < " + std::to_string(o.upper);
  if (sel.size() < 3) {
    e.rule = "failed: fewer than 3 usable lags in the P_l window";
    return e;
  }
  const std::size_t n = sel.size();
  std::vector<double> t(n), y(n), w(n);
  for (std::size_t a = 0; a < n; ++a) {
    t[a] = lag[sel[a]], y[a] = pl[sel[a]], w[a] = 1.0 / (se[sel[a]] * se[sel[a]]);
  }
  const double c = static_cast<double>(o.l * (o.l + 1));
  // Start: ln y = ln A - c D t, weights y^2 / se^2.
  std::vector<double> ly(n), lw(n);
  for (std::size_t a = 0; a < n; ++a) ly[a] = std::log(y[a]), lw[a] = w[a] * y[a] * y[a];
  const LinearFit start = wlinear(t, ly, lw);
  double A0 = 1.0, D0 = 1.0 / (c * t[n / 2]);
  if (start.ok && start.c1 < 0.0) A0 = std::exp(start.c0), D0 = -start.c1 / c;

  GslErrorGuard guard;
  ExpData data{t.data(), y.data(), c};
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = exp_f;
  fdf.df = exp_df;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = 2;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  params.trs = gsl_multifit_nlinear_trs_lm;
  gsl_multifit_nlinear_workspace* ws =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, 2);
  double x0[2] = {A0, D0};
  gsl_vector_view xv = gsl_vector_view_array(x0, 2);
  gsl_vector_view wv = gsl_vector_view_array(w.data(), n);
  int info = 0;
  int status = gsl_multifit_nlinear_winit(&xv.vector, &wv.vector, &fdf, ws);
  if (status == GSL_SUCCESS)
    status = gsl_multifit_nlinear_driver(200, 1e-12, 1e-12, 1e-12, nullptr, nullptr, &info, ws);
  if (status != GSL_SUCCESS) {
    gsl_multifit_nlinear_free(ws);
    e.rule = std::string("failed: gsl_multifit_nlinear: ") + gsl_strerror(status);
    return e;
  }
  gsl_matrix* cov = gsl_matrix_alloc(2, 2);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(ws), 0.0, cov);
  const gsl_vector* res = gsl_multifit_nlinear_residual(ws);  // weighted residuals
  double chi2 = 0.0;
  gsl_blas_ddot(res, res, &chi2);
  const gsl_vector* p = gsl_multifit_nlinear_position(ws);
  const int dof = static_cast<int>(n) - 2;
  e.second = gsl_vector_get(p, 0);
  e.value = gsl_vector_get(p, 1);
  e.error = std::sqrt(gsl_matrix_get(cov, 1, 1)) * inflation(chi2, dof);
  e.chi2_dof = dof > 0 ? chi2 / dof : std::numeric_limits<double>::quiet_NaN();
  e.t_min = t.front();
  e.t_max = t.back();
  e.points = static_cast<int>(n);
  gsl_matrix_free(cov);
  gsl_multifit_nlinear_free(ws);
  return e;
}

Estimate fit_rotational_diffusion(const CorrelationResults& r, const RotationalFitOptions& o) {
  if (o.l != 1 && o.l != 2) throw std::invalid_argument("fits: results carry P_1 and P_2 only");
  const CorrelationSeries& s = o.l == 1 ? r.p1 : r.p2;
  if (s.mean.empty()) throw std::invalid_argument("fits: the results have no orientational correlation");
  return fit_rotational_diffusion(r.lag, s.mean, s.se, r.groups, o);
}

// ------------------------------------------------------------------------------------------
// (d) ensemble
// ------------------------------------------------------------------------------------------

CombinedEstimate combine_systems(const std::vector<Estimate>& systems) {
  CombinedEstimate c;
  std::vector<const Estimate*> ok;
  for (const auto& s : systems)
    if (std::isfinite(s.value)) ok.push_back(&s);
  c.systems = static_cast<int>(ok.size());
  if (ok.empty()) return c;
  const double M = static_cast<double>(ok.size());
  double sum = 0.0, e2 = 0.0;
  bool all_errors = true;
  c.t_min = ok.front()->t_min, c.t_max = ok.front()->t_max;
  for (const auto* s : ok) {
    sum += s->value;
    if (std::isfinite(s->error)) e2 += s->error * s->error;
    else all_errors = false;
    c.t_min = std::min(c.t_min, s->t_min);
    c.t_max = std::max(c.t_max, s->t_max);
  }
  c.mean = sum / M;
  if (all_errors) c.fit_error = std::sqrt(e2) / M;
  if (ok.size() >= 2) {
    double ss = 0.0;
    for (const auto* s : ok) ss += (s->value - c.mean) * (s->value - c.mean);
    c.spread_error = std::sqrt(ss / (M - 1.0) / M);
  }
  if (std::isfinite(c.spread_error) && std::isfinite(c.fit_error)) c.error = std::max(c.spread_error, c.fit_error);
  else if (std::isfinite(c.spread_error)) c.error = c.spread_error;
  else c.error = c.fit_error;
  return c;
}

namespace {

void require_same_lags(const CorrelationResults& a, const CorrelationResults& b) {
  bool same = a.lag.size() == b.lag.size() && a.msd.mean.size() == b.msd.mean.size() &&
              a.p2.mean.size() == b.p2.mean.size() && a.fs.size() == b.fs.size();
  for (std::size_t i = 0; same && i < a.lag.size(); ++i)
    same = std::abs(a.lag[i] - b.lag[i]) <= 1e-9 * std::max(std::abs(a.lag[i]), std::abs(b.lag[i]));
  if (!same) throw std::invalid_argument("ensemble: systems have different lag bins (not the same production schedule)");
}

// Mean over the included systems, error max(spread / sqrt(M), sqrt(sum se^2) / M).
CorrelationSeries mean_series(const std::vector<const CorrelationSeries*>& series) {
  CorrelationSeries out;
  if (series.empty() || series.front()->mean.empty()) return out;
  const std::size_t n = series.front()->mean.size();
  const double m = static_cast<double>(series.size());
  out.mean.assign(n, 0.0), out.se.assign(n, 0.0), out.particle_se.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double propagated = 0.0, particle = 0.0;
    for (const auto* s : series) {
      out.mean[i] += s->mean[i] / m;
      propagated += s->se[i] * s->se[i];
      particle += s->particle_se[i] * s->particle_se[i];
    }
    double var = 0.0;
    for (const auto* s : series) var += (s->mean[i] - out.mean[i]) * (s->mean[i] - out.mean[i]);
    // A lag where a system has no error of its own (fewer than 2 origin groups) gets none either:
    // the spread of a few systems alone would give accidental, far too large weights there.
    const double spread = series.size() > 1 ? std::sqrt(var / (m - 1.0) / m) : std::nan("");
    const double own = std::sqrt(propagated) / m;
    out.se[i] = std::isfinite(own) && std::isfinite(spread) ? std::max(spread, own) : std::nan("");
    out.particle_se[i] = std::sqrt(particle) / m;
  }
  return out;
}

}  // namespace

CorrelationResults ensemble_correlations(const std::vector<CorrelationResults>& systems, std::size_t skip) {
  std::vector<const CorrelationResults*> used;
  for (std::size_t s = 0; s < systems.size(); ++s)
    if (s != skip) used.push_back(&systems[s]);
  if (used.empty()) throw std::invalid_argument("ensemble of no systems");
  for (const auto& s : systems) require_same_lags(systems.front(), s);
  if (used.size() == 1) return *used.front();  // one system: its own origin groups and errors
  CorrelationResults out = *used.front();
  out.binning = "ensemble of " + std::to_string(used.size()) + " systems (" + used.front()->binning + ")";
  const auto gather = [&](auto member) {
    std::vector<const CorrelationSeries*> v;
    for (const auto* s : used) v.push_back(&member(*s));
    return mean_series(v);
  };
  out.msd = gather([](const CorrelationResults& r) -> const CorrelationSeries& { return r.msd; });
  out.alpha2 = gather([](const CorrelationResults& r) -> const CorrelationSeries& { return r.alpha2; });
  out.p1 = gather([](const CorrelationResults& r) -> const CorrelationSeries& { return r.p1; });
  out.p2 = gather([](const CorrelationResults& r) -> const CorrelationSeries& { return r.p2; });
  for (std::size_t k = 0; k < out.fs.size(); ++k)
    out.fs[k] = gather([k](const CorrelationResults& r) -> const CorrelationSeries& { return r.fs[k]; });
  out.fs_directional.clear();
  out.particles = 0;
  for (std::size_t i = 0; i < out.groups.size(); ++i) {
    out.groups[i] = 0;
    for (const auto* s : used) out.groups[i] += s->groups[i];  // origin groups of independent systems
  }
  for (const auto* s : used) out.particles += s->particles;
  return out;
}

RangeFit long_time_diffusion_fit(LongTimeFitOptions options) {
  return [options](const CorrelationResults& r, const Estimate* range) {
    LongTimeFitOptions o = options;
    if (range) o.fixed_min_lag = range->t_min, o.max_lag = range->t_max * (1.0 + 1e-12);
    return fit_long_time_diffusion(r, o);
  };
}

RangeFit rotational_diffusion_fit(RotationalFitOptions options) {
  return [options](const CorrelationResults& r, const Estimate* range) {
    RotationalFitOptions o = options;
    if (range) o.lower = -2.0, o.upper = 2.0, o.min_lag = range->t_min, o.max_lag = range->t_max;
    return fit_rotational_diffusion(r, o);
  };
}

RangeFit short_time_diffusion_fit(double dt_t, ShortTimeFitOptions options) {
  // Its range [low, high] dt_t does not depend on the data.
  return [dt_t, options](const CorrelationResults& r, const Estimate*) { return fit_short_time_diffusion(r, dt_t, options); };
}

Estimate fit_ensemble(const std::vector<CorrelationResults>& systems, const RangeFit& fit) {
  if (systems.empty()) throw std::invalid_argument("ensemble of no systems");
  if (systems.size() == 1) return fit(systems.front(), nullptr);
  Estimate e = fit(ensemble_correlations(systems), nullptr);
  if (!std::isfinite(e.value)) return e;
  const double m = static_cast<double>(systems.size());
  std::vector<double> replicas;
  for (std::size_t s = 0; s < systems.size(); ++s) {
    const Estimate r = fit(ensemble_correlations(systems, s), &e);
    if (!std::isfinite(r.value)) {
      e.error = std::numeric_limits<double>::quiet_NaN();
      e.rule += "; jackknife failed: a refit without one system failed (" + r.rule + ")";
      return e;
    }
    replicas.push_back(r.value);
  }
  double mean = 0.0, ss = 0.0;
  for (const double v : replicas) mean += v / m;
  for (const double v : replicas) ss += (v - mean) * (v - mean);
  const double jackknife = std::sqrt((m - 1.0) / m * ss);
  e.error = std::isfinite(e.error) ? std::max(e.error, jackknife) : jackknife;
  e.rule += "; error: delete-one-system jackknife over " + std::to_string(systems.size()) + " systems";
  return e;
}

}  // namespace edbd::analysis
