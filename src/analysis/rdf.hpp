#pragma once
// The radial distribution function g(r) of configurations (physics.md sec. 6), with the exact
// shell normalisation, and its contact value g(sigma+) by a weighted polynomial fit.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/vec.hpp"

namespace edbd::analysis {

struct ContactEstimate {
  double value = 0.0;         // g(sigma+) extrapolated
  double error = 0.0;         // one standard error (fit covariance, Poisson counts, inflated by
                              // sqrt(chi2/dof) when that exceeds 1); frames assumed independent
  double chi2_per_dof = 0.0;  // of the fit with the Poisson weights
  int bins_used = 0;
  int order = 0;              // polynomial degree of the fit
};

// g(r) for r < r_max, bins [b w, (b+1) w), b = 0 .. floor(r_max/w) - 1 (r_max is rounded down to a
// whole number of bins, allowing 1e-9 relative slack). For each frame
//   g_b = V / (N (N - 1)) * 2 C_b / ((4/3) pi (r_hi^3 - r_lo^3)),
// C_b the number of unordered pairs with minimum-image distance in bin b (the exact shell volume,
// not 4 pi r^2 dr), averaged over frames. With this normalisation ((N - 1)/V) sum_b g_b V_b is the
// exact mean number of neighbours in the bins (coordination_number()); with N/V instead of
// (N - 1)/V it would be off by the factor N/(N - 1).
// Pair search: all pairs when r_max > L/3, else a cell grid of side >= r_max (27 cells, each cell
// pair once). Positions are folded into the box first (any input is accepted).
class RdfAccumulator {
 public:
  RdfAccumulator(double r_max, double bin_width);

  // Throws std::invalid_argument if r_max > L/2 (in the box of this frame) or N < 2.
  void add_frame(const std::vector<Vec3>& positions, const Box& box);

  std::size_t frames() const { return frames_; }
  std::size_t bins() const { return count_.size(); }
  double bin_width() const { return width_; }
  double r_max() const { return width_ * static_cast<double>(count_.size()); }
  std::vector<double> r() const;         // bin centres (r_lo + r_hi)/2
  std::vector<double> r_lo() const;
  std::vector<double> r_hi() const;
  std::vector<double> g() const;         // mean over frames
  std::vector<double> g_error() const;   // standard error of the mean over frames (0 for 1 frame)
  const std::vector<uint64_t>& pair_counts() const { return count_; }  // C_b summed over frames
  // Mean number of neighbours per particle with r_from <= r < r_to, from the whole bins that lie
  // inside [r_from, r_to) (up to 1e-9 bin widths of slack).
  double coordination_number(double r_from, double r_to) const;

  // g(sigma+) by a weighted least-squares polynomial fit of degree `order` (1 or 2; default 2) in
  // (r - sigma) to the bins with sigma <= r_lo and r_hi <= sigma + fit_range. The model is compared
  // with each bin's value as a shell-volume average over the bin (3-point Gauss-Legendre, exact for
  // the polynomial times r^2), so no bin-centre error arises; weights 1/var, var = g_b^2 / C_b
  // (Poisson counts). Choose the bin width so that sigma is a bin edge, otherwise the bin that
  // straddles sigma is skipped. Default fit range 0.1 sigma: the bias of a quadratic over it, for the
  // curvature of the Verlet-Weis g(r) at phi = 0.3, is ~0.1 % (see the test). Needs order + 1 bins.
  ContactEstimate contact_value(double sigma, double fit_range, int order = 2) const;

 private:
  double width_;
  std::vector<uint64_t> count_;
  std::vector<double> g_sum_, g_sum2_, neighbour_sum_;
  std::size_t frames_ = 0;
  std::vector<uint32_t> hist_;     // per-frame scratch
  std::vector<double> xs_, ys_, zs_;
  std::vector<int32_t> bin_;
  std::vector<uint32_t> cell_start_, order_;
};

// The fit behind RdfAccumulator::contact_value on given bins [r_lo, r_hi) with values g and
// variances (variance <= 0 or non-finite: the bin is skipped); exposed to test the method itself.
ContactEstimate fit_contact_value(const std::vector<double>& r_lo, const std::vector<double>& r_hi,
                                  const std::vector<double>& g, const std::vector<double>& variance,
                                  double sigma, double fit_range, int order = 2);

}  // namespace edbd::analysis
