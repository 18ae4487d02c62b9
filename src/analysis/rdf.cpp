#include "analysis/rdf.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "analysis/folded_positions.hpp"

namespace edbd::analysis {

RdfAccumulator::RdfAccumulator(double r_max, double bin_width) : width_(bin_width) {
  if (!(bin_width > 0.0) || !std::isfinite(bin_width) || !(r_max > 0.0) || !std::isfinite(r_max))
    throw std::invalid_argument("rdf: r_max and bin width must be positive and finite");
  const auto bins = static_cast<std::size_t>(std::floor(r_max / bin_width * (1.0 + 1e-9)));
  if (bins < 1) throw std::invalid_argument("rdf: r_max must hold at least one bin");
  count_.assign(bins, 0);
  g_sum_.assign(bins, 0.0);
  g_sum2_.assign(bins, 0.0);
  neighbour_sum_.assign(bins, 0.0);
}

void RdfAccumulator::add_frame(const std::vector<Vec3>& positions, const Box& box) {
  const std::size_t n = positions.size();
  if (n < 2) throw std::invalid_argument("rdf: a frame needs at least two particles");
  const double L = box.edge, half = 0.5 * L, invL = 1.0 / L;
  const double rmax = r_max();
  if (rmax > half * (1.0 + 1e-12))
    throw std::invalid_argument("rdf: r_max = " + std::to_string(rmax) + " exceeds L/2 = " +
                                std::to_string(half));
  const std::size_t nb = count_.size();
  const double inv_w = 1.0 / width_;
  hist_.assign(2 * (nb + 1), 0);  // two copies of nb bins + 1 beyond r_max
  fold(positions, box, xs_, ys_, zs_);

  // Distances from particle i to the contiguous range [jb, je) of the (sorted) arrays: a
  // vectorised pass computing bin indices (nb = beyond r_max), then the histogram scatter.
  const double nb_d = static_cast<double>(nb);
  auto pairs = [&](double xi, double yi, double zi, std::size_t jb, std::size_t je) {
    if (je <= jb) return;
    const std::size_t m = je - jb;
    if (bin_.size() < m) bin_.resize(m);
    const double* X = xs_.data() + jb;
    const double* Y = ys_.data() + jb;
    const double* Z = zs_.data() + jb;
    int32_t* B = bin_.data();
    // Minimum image of |d| < L (folded coordinates): d - L round(d/L), round(s) for s in (-1, 1)
    // as trunc(s + 1.5) - 1; branch-free so that the loop vectorises.
    for (std::size_t k = 0; k < m; ++k) {
      double dx = X[k] - xi, dy = Y[k] - yi, dz = Z[k] - zi;
      dx -= L * static_cast<double>(static_cast<int32_t>(dx * invL + 1.5) - 1);
      dy -= L * static_cast<double>(static_cast<int32_t>(dy * invL + 1.5) - 1);
      dz -= L * static_cast<double>(static_cast<int32_t>(dz * invL + 1.5) - 1);
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double t = std::sqrt(r2) * inv_w;
      B[k] = static_cast<int32_t>(t < nb_d ? t : nb_d);
    }
    uint32_t* H0 = hist_.data();  // two interleaved histograms: fewer store-to-load stalls
    uint32_t* H1 = hist_.data() + (nb + 1);
    std::size_t k = 0;
    for (; k + 2 <= m; k += 2) ++H0[B[k]], ++H1[B[k + 1]];
    if (k < m) ++H0[B[k]];
  };

  const int nc_fit = static_cast<int>(L / rmax);
  if (nc_fit < 3) {
    for (std::size_t i = 0; i + 1 < n; ++i) pairs(xs_[i], ys_[i], zs_[i], i + 1, n);
  } else {
    // Cell grid of side >= r_max (at most ~ 2 particles per cell on average), counting sort.
    const int cap = std::max(3, static_cast<int>(std::cbrt(0.5 * static_cast<double>(n))));
    const int nc = std::min(nc_fit, cap);
    const double inv_h = nc / L;
    const std::size_t ncell = static_cast<std::size_t>(nc) * nc * nc;
    cell_start_.assign(ncell + 1, 0);
    order_.resize(n);
    std::vector<uint32_t> cell(n);
    auto cid = [&](double v) {
      int c = static_cast<int>(v * inv_h);
      return c < 0 ? 0 : (c >= nc ? nc - 1 : c);
    };
    for (std::size_t i = 0; i < n; ++i) {
      cell[i] = static_cast<uint32_t>((cid(zs_[i]) * nc + cid(ys_[i])) * nc + cid(xs_[i]));
      ++cell_start_[cell[i] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
    {
      std::vector<uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
      for (std::size_t i = 0; i < n; ++i) order_[fill[cell[i]]++] = static_cast<uint32_t>(i);
      std::vector<double> t(n);
      for (auto* v : {&xs_, &ys_, &zs_}) {
        for (std::size_t k = 0; k < n; ++k) t[k] = (*v)[order_[k]];
        v->swap(t);
      }
    }
    for (int cz = 0; cz < nc; ++cz)
      for (int cy = 0; cy < nc; ++cy)
        for (int cx = 0; cx < nc; ++cx) {
          const std::size_t c = static_cast<std::size_t>((cz * nc + cy) * nc + cx);
          const std::size_t ib = cell_start_[c], ie = cell_start_[c + 1];
          if (ib == ie) continue;
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                const int x = (cx + dx + nc) % nc, y = (cy + dy + nc) % nc, z = (cz + dz + nc) % nc;
                const std::size_t d = static_cast<std::size_t>((z * nc + y) * nc + x);
                if (d < c) continue;  // each unordered cell pair once (nc >= 3: all distinct)
                const std::size_t jb = cell_start_[d], je = cell_start_[d + 1];
                for (std::size_t i = ib; i < ie; ++i)
                  pairs(xs_[i], ys_[i], zs_[i], d == c ? i + 1 : jb, je);
              }
        }
  }

  const double N = static_cast<double>(n);
  const double norm = box.volume() / (N * (N - 1.0));
  for (std::size_t b = 0; b < nb; ++b) {
    const double lo = width_ * static_cast<double>(b), hi = width_ * static_cast<double>(b + 1);
    const double shell = (4.0 / 3.0) * pi * (hi * hi * hi - lo * lo * lo);
    const uint64_t cb = static_cast<uint64_t>(hist_[b]) + hist_[nb + 1 + b];
    const double c = static_cast<double>(cb);
    count_[b] += cb;
    const double g = norm * 2.0 * c / shell;
    g_sum_[b] += g;
    g_sum2_[b] += g * g;
    neighbour_sum_[b] += 2.0 * c / N;
  }
  ++frames_;
}

std::vector<double> RdfAccumulator::r() const {
  std::vector<double> v(bins());
  for (std::size_t b = 0; b < v.size(); ++b) v[b] = width_ * (static_cast<double>(b) + 0.5);
  return v;
}
std::vector<double> RdfAccumulator::r_lo() const {
  std::vector<double> v(bins());
  for (std::size_t b = 0; b < v.size(); ++b) v[b] = width_ * static_cast<double>(b);
  return v;
}
std::vector<double> RdfAccumulator::r_hi() const {
  std::vector<double> v(bins());
  for (std::size_t b = 0; b < v.size(); ++b) v[b] = width_ * static_cast<double>(b + 1);
  return v;
}
std::vector<double> RdfAccumulator::g() const {
  std::vector<double> v(bins(), 0.0);
  if (frames_ == 0) return v;
  for (std::size_t b = 0; b < v.size(); ++b) v[b] = g_sum_[b] / static_cast<double>(frames_);
  return v;
}
std::vector<double> RdfAccumulator::g_error() const {
  std::vector<double> v(bins(), 0.0);
  if (frames_ < 2) return v;
  const double F = static_cast<double>(frames_);
  for (std::size_t b = 0; b < v.size(); ++b) {
    const double m = g_sum_[b] / F;
    v[b] = std::sqrt(std::max(0.0, g_sum2_[b] / F - m * m) / (F - 1.0));
  }
  return v;
}

double RdfAccumulator::coordination_number(double r_from, double r_to) const {
  if (frames_ == 0) return 0.0;
  const double slack = 1e-9 * width_;
  double s = 0.0;
  for (std::size_t b = 0; b < bins(); ++b) {
    const double lo = width_ * static_cast<double>(b), hi = width_ * static_cast<double>(b + 1);
    if (lo >= r_from - slack && hi <= r_to + slack) s += neighbour_sum_[b];
  }
  return s / static_cast<double>(frames_);
}

ContactEstimate RdfAccumulator::contact_value(double sigma, double fit_range, int order) const {
  const auto gv = g();
  std::vector<double> var(bins(), 0.0);
  for (std::size_t b = 0; b < bins(); ++b)
    if (count_[b] > 0) var[b] = gv[b] * gv[b] / static_cast<double>(count_[b]);  // Poisson counts
  return fit_contact_value(r_lo(), r_hi(), gv, var, sigma, fit_range, order);
}

ContactEstimate fit_contact_value(const std::vector<double>& r_lo, const std::vector<double>& r_hi,
                                  const std::vector<double>& g, const std::vector<double>& variance,
                                  double sigma, double fit_range, int order) {
  if (order < 1 || order > 2) throw std::invalid_argument("rdf: contact fit order must be 1 or 2");
  if (!(sigma > 0.0) || !(fit_range > 0.0)) throw std::invalid_argument("rdf: bad contact fit range");
  if (r_hi.size() != r_lo.size() || g.size() != r_lo.size() || variance.size() != r_lo.size())
    throw std::invalid_argument("rdf: contact fit arrays differ in length");
  const int np = order + 1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(np, np);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(np);
  struct Row { double f[3]; double g, w; };
  std::vector<Row> rows;
  const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  for (std::size_t b = 0; b < r_lo.size(); ++b) {
    const double lo = r_lo[b], hi = r_hi[b];
    const double slack = 1e-9 * (hi - lo);
    if (lo < sigma - slack || hi > sigma + fit_range + slack) continue;
    if (!(variance[b] > 0.0) || !std::isfinite(variance[b])) continue;
    Row row{};
    // Shell-volume average over the bin of (r - sigma)^p: 3-point Gauss-Legendre, exact to degree 5.
    const double mid = 0.5 * (lo + hi), hw = 0.5 * (hi - lo);
    const double den = (hi * hi * hi - lo * lo * lo) / 3.0;
    for (int p = 0; p < np; ++p) {
      double s = 0.0;
      for (int q = 0; q < 3; ++q) {
        const double r = mid + hw * gx[q];
        s += gw[q] * hw * std::pow(r - sigma, p) * r * r;
      }
      row.f[p] = s / den;
    }
    row.g = g[b];
    row.w = 1.0 / variance[b];
    rows.push_back(row);
    for (int p = 0; p < np; ++p) {
      rhs[p] += row.w * row.f[p] * row.g;
      for (int q = 0; q < np; ++q) A(p, q) += row.w * row.f[p] * row.f[q];
    }
  }
  if (static_cast<int>(rows.size()) < np)
    throw std::invalid_argument("rdf: too few populated bins in the contact fit range");
  const Eigen::MatrixXd cov = A.inverse();
  const Eigen::VectorXd c = cov * rhs;
  double chi2 = 0.0;
  for (const auto& row : rows) {
    double model = 0.0;
    for (int p = 0; p < np; ++p) model += c[p] * row.f[p];
    chi2 += row.w * (row.g - model) * (row.g - model);
  }
  ContactEstimate e;
  e.value = c[0];
  e.order = order;
  e.bins_used = static_cast<int>(rows.size());
  const int dof = e.bins_used - np;
  e.chi2_per_dof = dof > 0 ? chi2 / dof : 0.0;
  e.error = std::sqrt(cov(0, 0)) * std::sqrt(std::max(1.0, e.chi2_per_dof));
  return e;
}

}  // namespace edbd::analysis
