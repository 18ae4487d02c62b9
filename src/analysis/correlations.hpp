#pragma once
// Single-particle time correlation functions over the frames of a trajectory (physics.md sec. 6):
// MSD(t), <P_1(u(0).u(t))>, <P_2(u(0).u(t))>, F_s(k, t) and the non-Gaussian parameter
// alpha_2(t) = 3 <dr^4> / (5 <dr^2>^2) - 1, averaged over particles and time origins, on lag bins.
//
// Frames come at arbitrary times t_f (strictly increasing), e.g. the production schedule of
// edbd-produce: from each of several origins t_k, frames at t_k + lag_j with log-spaced lag_j,
// plus regularly spaced frames. Each frame carries the unwrapped positions and the body axes
// u_i = q_i e_z (unit vectors; may be omitted, then <P_l> is not computed).
//
// LAG BINNING (chosen once, in the constructor, from the frame times alone):
//  * exact mode (used when the schedule repeats the same lags from several origins): the pairs are
//    (origin frame o, later frame f) and a bin is a set of pairs with equal lag t_f - t_o, equal
//    meaning |lag - lag_first| <= relative_tolerance * lag_first + 16 eps max|t| (the absolute term
//    absorbs the rounding of t_k + lag - t_k at large t_k). The reported lag is the mean lag of
//    the bin's pairs. Origins are LagOptions::origin_times if given, else detected: frame 0 is an
//    origin, its first `probe_lags` (default 8) lags l_1..l_p (t_1 - t_0, ...) that are at most 1 %
//    of the run's span are the probe (at least 2 needed), and every frame f for which t_f + l_1,
//    ..., t_f + l_p are all frame times (within the tolerance) is an origin.
//    Exact mode is used when at least two origins are found (or origin_times is given).
//  * log mode (otherwise, or when forced): every pair f0 < f1 whose lag lies in [min_lag, max_lag]
//    falls into the bin b = floor(bins_per_decade * log10(lag / lag_0)) with lag_0 = the smallest
//    pair lag; the reported lag is the mean lag of the bin's pairs (exact for observables linear in
//    t, e.g. a diffusive MSD; for a curved observable the bin average carries a bias of order
//    (curvature) * var(lag within the bin); alpha_2 of a bin mixes displacement distributions of
//    different lags and is biased up by ~ var(lag)/<lag>^2 (<= 0.4 % at 10 bins per decade)).
//  * cost cap: if the plan has more than max_total_pairs frame pairs, every bin keeps at most c
//    pairs, c the largest cap that fits the budget, chosen evenly spaced in origin time
//    (deterministic). Cost is ~ pairs * N * (1 + n_k (1 + n_directions)) transcendental calls:
//    measured for N = 1372, 784 frames (12 origins of a produce schedule), 3 k values: exact mode
//    (5212 pairs) 0.5-0.7 s isotropic only, ~3 s with the 3 axis directions; log mode at the
//    default cap (15000 pairs) ~1.6 s isotropic,
//    ~3-6 s with the 3 axis directions (single core, Release).
//
// AVERAGES AND ERRORS. Each pair contributes all N particles with equal weight; a bin's mean is
// the plain mean over its pairs and particles. Every pair belongs to an ORIGIN GROUP: in exact mode
// the group is the origin; in log mode the group is floor((t_f0 - t_first) / W_b), W_b = the upper
// lag edge of the bin, so that windows [t_f0, t_f1] of non-adjacent groups do not overlap. The
// standard error `se` is the delete-one-group jackknife over the bin's groups (G >= 2; for equal
// groups it is the across-origin spread sd / sqrt(G); it also covers the ratio alpha_2). It counts
// groups as independent: exactly true when origins are further apart than the lag, an underestimate
// otherwise (long lags, overlapping windows); the robust error is the spread over independent
// systems (fits.hpp combine_systems). With G < 2, se = NaN. `particle_se` is the particle-to-
// particle spread sd / sqrt(N * pairs): it treats all samples as independent (it ignores the
// correlation of particles within a frame pair, of overlapping origins and across lags) and is
// given only as a lower bound / diagnostic.
//
// Memory: a frame is kept (copied) only while pairs that need it are still pending; frames may be
// added in any order. All work is done in add_frame; results() only assembles.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace edbd::analysis {

enum class LagBinning { automatic, exact, logarithmic };

struct LagOptions {
  LagBinning binning = LagBinning::automatic;
  std::vector<double> origin_times;       // exact mode with these origins (must be frame times)
  double relative_tolerance = 1e-9;       // exact mode: equal lags
  std::size_t probe_lags = 8;             // exact mode: origin detection
  double bins_per_decade = 10.0;          // log mode
  double min_lag = 0.0;                   // only lags in [min_lag, max_lag] (> 0) are used
  double max_lag = std::numeric_limits<double>::infinity();
  std::size_t max_total_pairs = 15000;    // cost cap (see above); 0 = unlimited
  // Unit vectors n for the directional F_s(k, t) = < mean_n cos(k n.dr) > (empty = none).
  std::vector<Vec3> k_directions;
};

// k directions for the directional F_s. Cost per particle pair: n_k * n_directions cosines
// (~20 ns each): the 3 axes are the cheap choice; the 13 directions of the {100}, {110}, {111}
// families (up to sign, cos is even) cost 4 times more.
std::vector<Vec3> axis_k_directions();
std::vector<Vec3> cubic_k_directions();

// Origins of a repeating schedule (the rule of the exact mode above); empty if fewer than two.
std::vector<std::size_t> detect_origins(const std::vector<double>& frame_times,
                                        std::size_t probe_lags = 8, double relative_tolerance = 1e-9);

struct CorrelationSeries {
  std::vector<double> mean;         // per lag bin
  std::vector<double> se;           // jackknife over origin groups (NaN if < 2 groups)
  std::vector<double> particle_se;  // sd / sqrt(N pairs) (NaN for alpha_2)
};

struct CorrelationResults {
  std::string binning;                // "exact" or "logarithmic", with the origin count
  std::vector<double> lag;            // mean lag of the bin's pairs
  std::vector<double> lag_low, lag_high;  // smallest / largest pair lag in the bin
  std::vector<std::size_t> pairs;     // frame pairs (origin samples) used
  std::vector<std::size_t> groups;    // independent origin groups among them
  std::size_t particles = 0;
  CorrelationSeries msd, alpha2, p1, p2;  // p1, p2 empty without axes
  std::vector<double> k_values;
  std::vector<CorrelationSeries> fs;              // isotropic <sin(k dr)/(k dr)>, per k
  std::vector<CorrelationSeries> fs_directional;  // per k, if k_directions was given
  std::size_t frames_missing = 0;     // frames never added (their pairs are absent)
};

class CorrelationAccumulator {
 public:
  CorrelationAccumulator(std::vector<double> frame_times, std::vector<double> k_values,
                         LagOptions options = {});

  // Frame f (index into frame_times) with unwrapped positions and body axes (both N entries, N
  // fixed by the first frame; axes may be empty for every frame). Each frame at most once.
  void add_frame(std::size_t f, const std::vector<Vec3>& unwrapped, const std::vector<Vec3>& axes);
  // The same with orientations: u_i = q_i * e_z.
  void add_frame(std::size_t f, const std::vector<Vec3>& unwrapped, const std::vector<Quat>& orientations);

  CorrelationResults results() const;

  std::size_t bins() const { return bin_lo_.size(); }
  std::size_t planned_pairs() const { return pairs_.size(); }
  bool exact_lags() const { return exact_; }
  const std::vector<std::size_t>& origins() const { return origins_; }  // exact mode

 private:
  struct Pair {
    std::size_t f0, f1;
    std::size_t slot;  // accumulator slot (bin, group)
  };
  void process(const Pair& p);
  std::size_t observables() const;

  std::vector<double> times_;
  std::vector<double> k_;
  LagOptions opt_;
  bool exact_ = false;
  std::vector<std::size_t> origins_;
  std::vector<Pair> pairs_;
  std::vector<std::vector<std::size_t>> pairs_of_frame_;  // indices into pairs_
  std::vector<std::size_t> pending_;                      // pending pairs per frame
  std::vector<bool> added_;
  std::vector<std::vector<Vec3>> pos_, axis_;
  std::size_t n_ = 0;
  bool have_axes_ = false;
  // Bins and (bin, group) slots.
  std::vector<double> bin_lo_, bin_hi_, bin_lag_sum_;
  std::vector<std::size_t> bin_pairs_;
  std::vector<std::size_t> slot_bin_;
  std::vector<std::size_t> slot_pairs_;
  std::vector<double> sums_;  // per slot: observables() sums, then their squares
};

}  // namespace edbd::analysis
