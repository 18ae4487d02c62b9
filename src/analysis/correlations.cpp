#include "analysis/correlations.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace edbd::analysis {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double absolute_tolerance(const std::vector<double>& t) {
  double m = 0.0;
  for (double x : t) m = std::max(m, std::abs(x));
  return 16.0 * std::numeric_limits<double>::epsilon() * m;
}

bool same_lag(double a, double b, double rtol, double atol) {
  return std::abs(a - b) <= rtol * std::max(std::abs(a), std::abs(b)) + atol;
}

// Index of the frame at time t (within the tolerance), or SIZE_MAX.
std::size_t find_time(const std::vector<double>& times, double t, double rtol, double atol) {
  auto it = std::lower_bound(times.begin(), times.end(), t - rtol * std::abs(t) - atol);
  if (it != times.end() && same_lag(*it, t, rtol, atol)) return static_cast<std::size_t>(it - times.begin());
  return SIZE_MAX;
}

// Largest per-bin cap c >= 1 with sum_b min(count_b, c) <= budget (budget 0 = unlimited).
std::size_t per_bin_cap(const std::vector<std::size_t>& counts, std::size_t budget) {
  std::size_t hi = 0, total = 0;
  for (std::size_t c : counts) hi = std::max(hi, c), total += c;
  if (budget == 0 || total <= budget) return hi;
  std::size_t lo = 1;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo + 1) / 2;
    std::size_t s = 0;
    for (std::size_t c : counts) s += std::min(c, mid);
    if (s <= budget) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

// Evenly spaced selection: keep the j-th of `count` items when it starts a new 1/cap stretch.
bool keep_item(std::size_t j, std::size_t count, std::size_t cap) {
  if (count <= cap) return true;
  return (j + 1) * cap / count > j * cap / count;
}

inline double legendre2(double x) { return 0.5 * (3.0 * x * x - 1.0); }

inline double sinc(double x) { return std::abs(x) < 1e-4 ? 1.0 - x * x / 6.0 : std::sin(x) / x; }

}  // namespace

std::vector<Vec3> axis_k_directions() { return {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()}; }

std::vector<Vec3> cubic_k_directions() {
  std::vector<Vec3> d = {{1, 0, 0},  {0, 1, 0},  {0, 0, 1},  {1, 1, 0},  {1, -1, 0},
                         {1, 0, 1},  {1, 0, -1}, {0, 1, 1},  {0, 1, -1}, {1, 1, 1},
                         {1, 1, -1}, {1, -1, 1}, {-1, 1, 1}};
  for (auto& v : d) v.normalize();
  return d;
}

std::vector<std::size_t> detect_origins(const std::vector<double>& times, std::size_t probe_lags,
                                        double rtol) {
  std::vector<std::size_t> origins;
  if (times.size() < probe_lags + 2 || probe_lags == 0) return origins;
  const double atol = absolute_tolerance(times);
  // Probe: the first probe_lags lags of frame 0 that are at most 1 % of the span (so that late
  // origins, whose windows are cut by the end of the run, still have them).
  std::vector<double> probe;
  const double span = times.back() - times.front();
  for (std::size_t j = 1; j < times.size() && probe.size() < probe_lags; ++j)
    if (times[j] - times[0] <= 0.01 * span) probe.push_back(times[j] - times[0]);
  if (probe.size() < 2) return origins;
  for (std::size_t f = 0; f < times.size(); ++f) {
    bool all = true;
    for (double l : probe)
      if (find_time(times, times[f] + l, rtol, atol) == SIZE_MAX) {
        all = false;
        break;
      }
    if (all) origins.push_back(f);
  }
  if (origins.size() < 2) origins.clear();
  return origins;
}

CorrelationAccumulator::CorrelationAccumulator(std::vector<double> frame_times,
                                               std::vector<double> k_values, LagOptions options)
    : times_(std::move(frame_times)), k_(std::move(k_values)), opt_(std::move(options)) {
  const std::size_t F = times_.size();
  if (F < 2) throw std::invalid_argument("correlations: need at least two frame times");
  for (std::size_t f = 1; f < F; ++f)
    if (!(times_[f] > times_[f - 1]) || !std::isfinite(times_[f]))
      throw std::invalid_argument("correlations: frame times must be finite and strictly increasing");
  for (double k : k_)
    if (!(k > 0.0) || !std::isfinite(k)) throw std::invalid_argument("correlations: k values must be > 0");
  for (auto& n : opt_.k_directions) {
    if (!(n.norm() > 0.0)) throw std::invalid_argument("correlations: zero k direction");
    n.normalize();
  }
  if (!(opt_.relative_tolerance >= 0.0) || !(opt_.bins_per_decade > 0.0) || !(opt_.max_lag > 0.0))
    throw std::invalid_argument("correlations: bad lag options");
  const double rtol = opt_.relative_tolerance;
  const double atol = absolute_tolerance(times_);
  const double lag_min = std::max(opt_.min_lag, 0.0);
  auto lag_ok = [&](double l) { return l > 0.0 && l >= lag_min * (1.0 - rtol) - atol && l <= opt_.max_lag * (1.0 + rtol) + atol; };

  // ---- choose the mode
  if (opt_.binning != LagBinning::logarithmic) {
    if (!opt_.origin_times.empty()) {
      for (double t : opt_.origin_times) {
        const std::size_t f = find_time(times_, t, rtol, atol);
        if (f == SIZE_MAX) throw std::invalid_argument("correlations: an origin time is not a frame time");
        origins_.push_back(f);
      }
      std::sort(origins_.begin(), origins_.end());
      origins_.erase(std::unique(origins_.begin(), origins_.end()), origins_.end());
    } else {
      origins_ = detect_origins(times_, opt_.probe_lags, rtol);
    }
    exact_ = !origins_.empty();
    if (opt_.binning == LagBinning::exact && !exact_)
      throw std::invalid_argument("correlations: exact lags requested but no repeating origins found");
  }

  struct Candidate {
    double lag;
    uint32_t f0, f1, group, bin;
  };
  std::vector<Candidate> chosen;
  std::vector<std::size_t> counts;
  if (exact_) {
    std::vector<Candidate> c;
    for (std::size_t io = 0; io < origins_.size(); ++io) {
      const std::size_t o = origins_[io];
      for (std::size_t f = o + 1; f < F; ++f) {
        const double l = times_[f] - times_[o];
        if (lag_ok(l)) c.push_back({l, uint32_t(o), uint32_t(f), uint32_t(io), 0});
      }
    }
    std::sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) { return a.lag < b.lag; });
    double first = 0.0;
    uint32_t bin = 0;
    for (std::size_t j = 0; j < c.size(); ++j) {
      if (j == 0) first = c[j].lag;
      else if (c[j].lag > first * (1.0 + rtol) + atol) first = c[j].lag, ++bin;
      c[j].bin = bin;
    }
    std::stable_sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) {
      return a.bin != b.bin ? a.bin < b.bin : a.f0 < b.f0;
    });
    counts.assign(c.empty() ? 0 : bin + 1, 0);
    for (const auto& x : c) ++counts[x.bin];
    const std::size_t cap = per_bin_cap(counts, opt_.max_total_pairs);
    std::vector<std::size_t> seen(counts.size(), 0);
    for (const auto& x : c)
      if (keep_item(seen[x.bin]++, counts[x.bin], cap)) chosen.push_back(x);
  } else {
    double lag0 = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < F; ++a)
      for (std::size_t b = a + 1; b < F; ++b) {
        const double l = times_[b] - times_[a];
        if (lag_ok(l)) lag0 = std::min(lag0, l);
      }
    if (!std::isfinite(lag0)) throw std::invalid_argument("correlations: no frame pair in the lag range");
    const double bpd = opt_.bins_per_decade;
    auto bin_of = [&](double l) {
      return static_cast<std::size_t>(std::floor(bpd * std::log10(l / lag0) + 1e-9));
    };
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::size_t> seen(counts.size(), 0);
      const std::size_t cap = pass == 1 ? per_bin_cap(counts, opt_.max_total_pairs) : 0;
      for (std::size_t a = 0; a < F; ++a)
        for (std::size_t b = a + 1; b < F; ++b) {
          const double l = times_[b] - times_[a];
          if (!lag_ok(l)) continue;
          const std::size_t bin = bin_of(l);
          if (pass == 0) {
            if (bin >= counts.size()) counts.resize(bin + 1, 0);
            ++counts[bin];
            continue;
          }
          if (!keep_item(seen[bin]++, counts[bin], cap)) continue;
          const double width = lag0 * std::pow(10.0, static_cast<double>(bin + 1) / bpd);
          const auto g = static_cast<uint32_t>(std::floor((times_[a] - times_[0]) / width));
          chosen.push_back({l, uint32_t(a), uint32_t(b), g, uint32_t(bin)});
        }
    }
    // Pairs of one bin in origin order (they were generated with f0 ascending).
    std::stable_sort(chosen.begin(), chosen.end(),
                     [](const Candidate& a, const Candidate& b) { return a.bin < b.bin; });
  }

  // ---- bins (dropping empty ones) and (bin, group) slots
  std::size_t out_bin = SIZE_MAX, last_in_bin = SIZE_MAX, last_group = SIZE_MAX;
  for (const auto& x : chosen) {
    if (x.bin != last_in_bin) {
      last_in_bin = x.bin;
      last_group = SIZE_MAX;
      out_bin = bin_lo_.size();
      bin_lo_.push_back(x.lag);
      bin_hi_.push_back(x.lag);
      bin_lag_sum_.push_back(0.0);
      bin_pairs_.push_back(0);
    }
    if (x.group != last_group) {
      last_group = x.group;
      slot_bin_.push_back(out_bin);
      slot_pairs_.push_back(0);
    }
    bin_lo_[out_bin] = std::min(bin_lo_[out_bin], x.lag);
    bin_hi_[out_bin] = std::max(bin_hi_[out_bin], x.lag);
    bin_lag_sum_[out_bin] += x.lag;
    ++bin_pairs_[out_bin];
    ++slot_pairs_.back();
    pairs_.push_back({x.f0, x.f1, slot_bin_.size() - 1});
  }
  pairs_of_frame_.resize(F);
  pending_.assign(F, 0);
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    pairs_of_frame_[pairs_[p].f0].push_back(p);
    pairs_of_frame_[pairs_[p].f1].push_back(p);
    ++pending_[pairs_[p].f0];
    ++pending_[pairs_[p].f1];
  }
  added_.assign(F, false);
  pos_.resize(F);
  axis_.resize(F);
  sums_.assign(slot_bin_.size() * 2 * observables(), 0.0);
}

std::size_t CorrelationAccumulator::observables() const {
  return 4 + k_.size() * (opt_.k_directions.empty() ? 1 : 2);
}

void CorrelationAccumulator::add_frame(std::size_t f, const std::vector<Vec3>& unwrapped,
                                       const std::vector<Quat>& orientations) {
  std::vector<Vec3> axes(orientations.size());
  for (std::size_t i = 0; i < axes.size(); ++i) axes[i] = orientations[i] * Vec3::UnitZ();
  add_frame(f, unwrapped, axes);
}

void CorrelationAccumulator::add_frame(std::size_t f, const std::vector<Vec3>& unwrapped,
                                       const std::vector<Vec3>& axes) {
  if (f >= times_.size()) throw std::out_of_range("correlations: frame index out of range");
  if (added_[f]) throw std::invalid_argument("correlations: frame added twice");
  const bool first = std::none_of(added_.begin(), added_.end(), [](bool b) { return b; });
  if (first) {
    if (unwrapped.empty()) throw std::invalid_argument("correlations: empty frame");
    n_ = unwrapped.size();
    have_axes_ = !axes.empty();
  }
  if (unwrapped.size() != n_ || axes.size() != (have_axes_ ? n_ : 0))
    throw std::invalid_argument("correlations: frame size differs from the first frame's");
  added_[f] = true;
  if (pending_[f] == 0) return;  // no pair needs this frame
  pos_[f] = unwrapped;
  if (have_axes_) axis_[f] = axes;
  for (std::size_t p : pairs_of_frame_[f]) {
    const Pair& pr = pairs_[p];
    const std::size_t other = pr.f0 == f ? pr.f1 : pr.f0;
    if (!added_[other]) continue;
    process(pr);
    for (std::size_t g : {pr.f0, pr.f1})
      if (--pending_[g] == 0) {
        std::vector<Vec3>().swap(pos_[g]);
        std::vector<Vec3>().swap(axis_[g]);
      }
  }
}

void CorrelationAccumulator::process(const Pair& pr) {
  const std::size_t M = observables();
  const std::size_t nk = k_.size();
  const std::size_t nd = opt_.k_directions.size();
  thread_local std::vector<double> s;
  s.assign(2 * M, 0.0);
  const auto& r0 = pos_[pr.f0];
  const auto& r1 = pos_[pr.f1];
  double s_r2 = 0, s_r4 = 0, s_r8 = 0, s_p1 = 0, s_p1q = 0, s_p2 = 0, s_p2q = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    const Vec3 d = r1[i] - r0[i];
    const double r2 = d.squaredNorm();
    const double r4 = r2 * r2;
    s_r2 += r2;
    s_r4 += r4;
    s_r8 += r4 * r4;
    if (have_axes_) {
      const double x = axis_[pr.f0][i].dot(axis_[pr.f1][i]);
      const double p2 = legendre2(x);
      s_p1 += x, s_p1q += x * x, s_p2 += p2, s_p2q += p2 * p2;
    }
    if (nk) {
      const double r = std::sqrt(r2);
      for (std::size_t a = 0; a < nk; ++a) {
        const double v = sinc(k_[a] * r);
        s[4 + a] += v;
        s[M + 4 + a] += v * v;
      }
      if (nd) {
        for (std::size_t a = 0; a < nk; ++a) {
          double c = 0.0;
          for (const auto& n : opt_.k_directions) c += std::cos(k_[a] * n.dot(d));
          c /= static_cast<double>(nd);
          s[4 + nk + a] += c;
          s[M + 4 + nk + a] += c * c;
        }
      }
    }
  }
  s[0] = s_r2, s[M + 0] = s_r4;
  s[1] = s_r4, s[M + 1] = s_r8;
  s[2] = s_p1, s[M + 2] = s_p1q;
  s[3] = s_p2, s[M + 3] = s_p2q;
  double* out = &sums_[pr.slot * 2 * M];
  for (std::size_t j = 0; j < 2 * M; ++j) out[j] += s[j];
}

CorrelationResults CorrelationAccumulator::results() const {
  const std::size_t M = observables();
  const std::size_t nk = k_.size();
  const std::size_t B = bins();
  CorrelationResults r;
  r.binning = exact_ ? "exact lags from " + std::to_string(origins_.size()) + " origins"
                     : "logarithmic, " + std::to_string(opt_.bins_per_decade) + " bins per decade";
  r.particles = n_;
  r.k_values = k_;
  r.frames_missing = static_cast<std::size_t>(std::count(added_.begin(), added_.end(), false));
  const bool dirs = !opt_.k_directions.empty();
  auto make = [&]() {
    CorrelationSeries c;
    c.mean.assign(B, nan), c.se.assign(B, nan), c.particle_se.assign(B, nan);
    return c;
  };
  r.msd = make(), r.alpha2 = make();
  if (have_axes_) r.p1 = make(), r.p2 = make();
  r.fs.assign(nk, make());
  if (dirs) r.fs_directional.assign(nk, make());
  r.lag.resize(B), r.lag_low = bin_lo_, r.lag_high = bin_hi_;
  r.pairs.assign(B, 0), r.groups.assign(B, 0);

  // Slots of each bin (slots are contiguous per bin) and their completed pair counts.
  std::vector<std::size_t> first_slot(B + 1, slot_bin_.size());
  for (std::size_t s = slot_bin_.size(); s-- > 0;) first_slot[slot_bin_[s]] = s;
  std::vector<std::size_t> done(slot_bin_.size(), 0);
  for (const auto& p : pairs_)
    if (added_[p.f0] && added_[p.f1]) ++done[p.slot];

  auto series_of = [&](std::size_t j) -> CorrelationSeries* {
    if (j == 0) return &r.msd;
    if (j == 2) return have_axes_ ? &r.p1 : nullptr;
    if (j == 3) return have_axes_ ? &r.p2 : nullptr;
    if (j >= 4 && j < 4 + nk) return &r.fs[j - 4];
    if (j >= 4 + nk && dirs) return &r.fs_directional[j - 4 - nk];
    return nullptr;
  };
  const double N = static_cast<double>(n_);
  std::vector<double> tot(2 * M), rep;
  for (std::size_t b = 0; b < B; ++b) {
    const std::size_t s0 = first_slot[b], s1 = first_slot[b + 1];
    std::fill(tot.begin(), tot.end(), 0.0);
    std::size_t npairs = 0, G = 0;
    double lag_sum = 0.0;
    for (std::size_t s = s0; s < s1; ++s) {
      if (done[s] == 0) continue;
      ++G;
      npairs += done[s];
      for (std::size_t j = 0; j < 2 * M; ++j) tot[j] += sums_[s * 2 * M + j];
    }
    // Mean lag over all planned pairs of the bin (equal lags in exact mode).
    lag_sum = bin_lag_sum_[b] / static_cast<double>(bin_pairs_[b]);
    r.lag[b] = lag_sum;
    r.pairs[b] = npairs, r.groups[b] = G;
    if (npairs == 0) continue;
    const double cnt = N * static_cast<double>(npairs);
    for (std::size_t j = 0; j < M; ++j) {
      CorrelationSeries* c = series_of(j);
      if (!c) continue;
      const double m = tot[j] / cnt;
      c->mean[b] = m;
      const double var = (tot[M + j] / cnt - m * m) * cnt / std::max(cnt - 1.0, 1.0);
      c->particle_se[b] = std::sqrt(std::max(var, 0.0) / cnt);
    }
    const double m2 = tot[0] / cnt, m4 = tot[1] / cnt;
    r.alpha2.mean[b] = 3.0 * m4 / (5.0 * m2 * m2) - 1.0;
    if (G < 2) continue;
    // Delete-one-group jackknife for every mean and for alpha_2.
    for (std::size_t j = 0; j <= M; ++j) {  // j == M: alpha_2
      CorrelationSeries* c = j == M ? &r.alpha2 : series_of(j);
      if (!c || (j == 1)) continue;
      rep.clear();
      for (std::size_t s = s0; s < s1; ++s) {
        if (done[s] == 0) continue;
        const double cm = N * static_cast<double>(npairs - done[s]);
        const double* x = &sums_[s * 2 * M];
        if (j == M) {
          const double a2 = (tot[0] - x[0]) / cm, a4 = (tot[1] - x[1]) / cm;
          rep.push_back(3.0 * a4 / (5.0 * a2 * a2) - 1.0);
        } else {
          rep.push_back((tot[j] - x[j]) / cm);
        }
      }
      double mean = 0.0;
      for (double v : rep) mean += v;
      mean /= static_cast<double>(rep.size());
      double ss = 0.0;
      for (double v : rep) ss += (v - mean) * (v - mean);
      c->se[b] = std::sqrt(ss * static_cast<double>(G - 1) / static_cast<double>(G));
    }
  }
  return r;
}

}  // namespace edbd::analysis
