#pragma once
// The static structure factor (physics.md sec. 6) S(k) = |rho(k)|^2 / N, rho(k) = sum_j
// exp(-i k.r_j), k = 2 pi n / L, spherically averaged, both from a direct sum (the reference) and
// from FFTW on a grid (the fast estimator).
//
// FFT estimator (Hockney & Eastwood 1988; Jing 2005; Sefusatti et al. 2016):
//  * each particle is assigned to a grid of M^3 points (spacing h = L/M) with the centred cardinal
//    B-spline window of order p (p = 1 NGP, 2 CIC, 3 TSC, 4 PCS, ...), whose Fourier transform is
//    W(k) = prod_a sinc^p(k_a h/2), sinc x = sin x / x;
//  * the grid is Fourier transformed (FFTW r2c, planned once, reused for every frame); the grid
//    transform equals sum_m W(k + 2 k_N m) rho(k + 2 k_N m), k_N = pi M / L the Nyquist wave number,
//    m over integer vectors: the m = 0 term is the wanted W(k) rho(k), the others are aliases;
//  * interlacing (default): a second grid of the positions shifted by -h/2 (1,1,1), multiplied by
//    exp(-i k.h(1,1,1)/2) and averaged with the first, cancels every alias with odd m_x + m_y + m_z;
//  * deconvolution: rho(k) = rho_grid(k) / W(k);
//  * alias (shot-noise) correction (Jing 2005, for S(k + 2 k_N m) = 1 at the aliased wave vectors,
//    which holds for a fluid there): the power |rho_grid|^2/N carries sum_{m != 0} W^2(k + 2 k_N m)
//    (over the aliases not cancelled by interlacing), subtracted before dividing by W^2(k). The sums
//    factorise over the three axes and are evaluated from 1D sums (including a (-1)^m-weighted sum
//    for the interlaced parity selection).
// What remains per configuration is the cross term 2 Re(rho* sum_m alpha_m rho_m)/N with
// alpha_m = W(k + 2 k_N m)/W(k). Interlaced, the largest |alpha| at |k| <= k_N/2 is along an axis,
// m = (-2, 0, 0): (sinc(7 pi/4)/sinc(pi/4))^p = 0.143^p (p = 4: 4e-4, p = 5: 6e-5, p = 6: 9e-6).
// VALID RANGE: |k| below half the Nyquist wave number, k < pi M / (2 L) (valid_k_max()). Measured
// worst |S_fft - S_direct| / max(1, S) over all vectors of one phi = 0.3 configuration (M = 32):
//            |k| < 0.5 k_N   0.625 k_N   0.75 k_N   0.875 k_N
//   p=3 il     5e-3          1.5e-2      3e-2       7e-2
//   p=4 il     6e-4          1.9e-3      6.5e-3     2e-2
//   p=5 il     6e-5          3.6e-4      1.3e-3     4.5e-3     (default)
//   p=6 il     9e-6          5e-5        3e-4       1.2e-3
//   p=5 no il  3.7e-3        3.6e-2      1.2e-1     0.7
// (the worst case grows slowly with the number of vectors: 2e-4 at M = 64, p = 5). With the
// default, use k < k_N/2 for the 1e-3 guarantee (p = 6 extends it to ~0.75 k_N); k >= k_N is
// refused (the mode index would be ambiguous).
//
// Cost per frame: assignment 2 N p^3, two r2c FFTs of M^3 points, one pass over the modes with |n| <= n_max.
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/box.hpp"
#include "core/vec.hpp"

namespace edbd::analysis {

// Spherical |k| bins [b dk, (b+1) dk), b = 0 .. floor(k_max/dk) - 1, over k = 2 pi n / L with
// n != 0. The bin of a vector depends only on n^2 (the same arithmetic for every estimator).
class KBinning {
 public:
  KBinning(double box_edge, double k_max, double bin_width);
  int bins() const { return bins_; }
  int n_max() const { return n_max_; }          // largest |n_a| that can fall in a bin
  double unit() const { return unit_; }         // 2 pi / L
  double bin_width() const { return width_; }
  double k_max() const { return width_ * bins_; }
  int bin_of(long n2) const;                    // -1 for n = 0 or |k| >= k_max()
  double box_edge() const { return edge_; }

 private:
  double edge_, unit_, width_;
  int bins_, n_max_;
};

struct StructureFactorResult {
  std::vector<double> k_lo, k_hi;
  std::vector<double> k_mean;            // mean |k| of the vectors in the bin
  std::vector<double> S;                 // mean over the vectors of the bin and over frames
  std::vector<double> S_error;           // standard error over frames of the bin means (0 for 1)
  std::vector<std::size_t> count;        // wave vectors per bin (n and -n both counted)
  std::size_t frames = 0;
};

// Common frame bookkeeping of the two estimators: fixed box (throws if a frame's edge differs by
// more than 1e-12 relative from the first), per-bin sums over frames.
class StructureFactorBins {
 public:
  StructureFactorBins(double k_max, double bin_width) : k_max_(k_max), width_(bin_width) {}
  StructureFactorResult result() const;
  const KBinning* binning() const { return binning_.get(); }

 protected:
  const KBinning& begin_frame(const Box& box);
  // Adds `weight` copies of S to bin b of the current frame (and |k| = unit sqrt(n2)).
  void add(int b, double weight, double S, long n2) {
    frame_sum_[static_cast<std::size_t>(b)] += weight * S;
    if (frames_ == 0) {
      count_[static_cast<std::size_t>(b)] += static_cast<std::size_t>(weight);
      k_sum_[static_cast<std::size_t>(b)] += weight * std::sqrt(static_cast<double>(n2));
    }
  }
  void end_frame();

 private:
  double k_max_, width_;
  std::unique_ptr<KBinning> binning_;
  std::vector<double> frame_sum_, sum_, sum2_, k_sum_;
  std::vector<std::size_t> count_;
  std::size_t frames_ = 0;
};

// Direct sum over every k = 2 pi n / L with |k| < k_max: O(N n_max^3) per frame, exact to rounding.
// Uses S(-k) = S(k): the half space of n is summed and counted twice.
class DirectStructureFactor : public StructureFactorBins {
 public:
  DirectStructureFactor(double k_max, double bin_width) : StructureFactorBins(k_max, bin_width) {}
  void add_frame(const std::vector<Vec3>& positions, const Box& box);

 private:
  std::vector<double> cx_, sx_, cy_, sy_, cz_, sz_, pre_, pim_;
};

// S(k) of one configuration at the given integer vectors n (k = 2 pi n / L), plainly summed.
std::vector<double> structure_factor_at(const std::vector<Vec3>& positions, const Box& box,
                                        const std::vector<std::array<int, 3>>& n);

struct FftOptions {
  int grid = 64;               // M points per side (FFTW is fastest for 2^a 3^b 5^c)
  int window_order = 5;        // p: 1 NGP, 2 CIC, 3 TSC, 4 PCS, ... up to 7
  bool interlace = true;       // second, half-cell-shifted grid (cancels the odd aliases)
  bool alias_correction = true;  // subtract the aliased shot noise (Jing 2005), see above
  bool measure = false;        // FFTW_MEASURE instead of FFTW_ESTIMATE (planned once)
};

// FFT estimator of S(k), accumulated over frames into the same bins as DirectStructureFactor.
// add_frame throws if k_max is not below the Nyquist wave number pi M / L of the frame's box (bins
// beyond valid_k_max() are filled but carry larger alias errors, see the header comment).
// Not copyable (owns the FFTW plan and arrays); plan creation is not thread-safe (FFTW).
class FftStructureFactor : public StructureFactorBins {
 public:
  FftStructureFactor(double k_max, double bin_width, FftOptions options = {});
  ~FftStructureFactor();
  FftStructureFactor(const FftStructureFactor&) = delete;
  FftStructureFactor& operator=(const FftStructureFactor&) = delete;

  void add_frame(const std::vector<Vec3>& positions, const Box& box);
  // S at k = 2 pi n / L for the last frame (|n_a| < M/2), with deconvolution and correction.
  double last_frame_value(int nx, int ny, int nz) const;

  const FftOptions& options() const { return options_; }
  static double valid_k_max(int grid, const Box& box) { return pi * grid / (2.0 * box.edge); }

 private:
  void assign(const std::vector<Vec3>& positions, const Box& box, double shift, double* grid);
  double mode_value(std::size_t a, std::size_t b, std::size_t c) const;

  FftOptions options_;
  std::size_t m_ = 0, mc_ = 0;  // M, M/2 + 1
  double* real_[2] = {nullptr, nullptr};
  void* modes_[2] = {nullptr, nullptr};  // fftw_complex arrays
  void* plan_ = nullptr;                 // fftw_plan
  std::size_t n_particles_ = 0;
  // 1D tables over the signed index n = -M/2 .. M/2 - 1 (stored at n mod M).
  std::vector<double> inv_w2_;            // 1 / sinc^{2p}(pi n / M)
  std::vector<double> alias_all_, alias_alt_;  // sum_m W^2(n + m M), sum_m (-1)^m W^2(n + m M)
  std::vector<std::complex<double>> shift_phase_;  // exp(-i pi n / M)
};


}  // namespace edbd::analysis
