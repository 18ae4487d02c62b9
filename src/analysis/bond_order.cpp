#include "analysis/bond_order.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>

#include "core/cell_list.hpp"

namespace edbd::analysis {

namespace {

using Complex = std::complex<double>;
constexpr int l = 6;

// Y_6m(theta, phi) for m = -6..6 (std::sph_legendre gives the normalised Y_lm(theta, 0)).
void spherical_harmonics_6(const Vec3& d, Complex (&y)[2 * l + 1]) {
  const double r = d.norm();
  const double theta = std::acos(std::clamp(d.z() / r, -1.0, 1.0));
  const double phi = std::atan2(d.y(), d.x());
  for (int m = 0; m <= l; ++m) {
    const double p = std::sph_legendre(l, m, theta);
    const Complex ym = p * std::exp(Complex(0.0, m * phi));
    y[l + m] = ym;
    y[l - m] = (m % 2 ? -1.0 : 1.0) * std::conj(ym);  // Y_l,-m = (-1)^m conj(Y_lm)
  }
}

// Calls visit(i, j), i < j, for every pair that may lie within cutoff: through a cell list, or
// over all pairs when the box is too small for one (fewer than 4 cells of the cutoff per side).
template <class Visit>
void for_each_pair_candidate(const std::vector<Vec3>& positions, const Box& box, double cutoff, Visit visit) {
  const auto n = static_cast<uint32_t>(positions.size());
  if (box.edge < 4.0 * cutoff) {
    for (uint32_t i = 0; i < n; ++i)
      for (uint32_t j = i + 1; j < n; ++j) visit(i, j);
    return;
  }
  CellList cells(box, cutoff, n);
  for (uint32_t i = 0; i < n; ++i) cells.insert(i, cells.cell_at(box.wrap(positions[i])));
  for (uint32_t i = 0; i < n; ++i)
    cells.for_each_neighbour(cells.cell_at(box.wrap(positions[i])), [&](uint32_t j, const Vec3&) {
      if (j > i) visit(i, j);
    });
}

}  // namespace

BondOrder bond_order_q6(const std::vector<Vec3>& positions, const Box& box, double cutoff,
                        int min_solid_bonds) {
  const std::size_t n = positions.size();
  if (!(cutoff > 0.0)) throw std::invalid_argument("bond cutoff must be positive");
  if (!(2.0 * cutoff < box.edge))
    throw std::invalid_argument("bond cutoff must be below half the box edge (minimum image)");
  std::vector<std::array<Complex, 2 * l + 1>> q(n);  // sum over bonds of Y_6m
  std::vector<int> bonds(n, 0);
  std::vector<std::vector<uint32_t>> neighbours(n);
  std::array<Complex, 2 * l + 1> total{};
  long total_bonds = 0;
  for_each_pair_candidate(positions, box, cutoff, [&](uint32_t i, uint32_t j) {
      const Vec3 d = box.minimum_image(positions[i] - positions[j]);
      if (d.squaredNorm() >= cutoff * cutoff) return;
      Complex y[2 * l + 1];
      spherical_harmonics_6(d, y);
      for (int m = 0; m <= 2 * l; ++m) {
        q[i][m] += y[m];
        // the bond seen from j points the other way: Y_lm(-d) = (-1)^l Y_lm(d), l even
        q[j][m] += y[m];
        total[m] += 2.0 * y[m];
      }
      ++bonds[i], ++bonds[j];
      total_bonds += 2;
      neighbours[i].push_back(j);
      neighbours[j].push_back(i);
  });
  BondOrder result;
  result.local_q6.assign(n, 0.0);
  const double norm = 4.0 * pi / (2 * l + 1);
  std::vector<double> q_norm(n, 0.0);
  for (uint32_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (const Complex& c : q[i]) sum += std::norm(c);
    q_norm[i] = std::sqrt(sum);
    if (bonds[i] > 0) result.local_q6[i] = std::sqrt(norm * sum) / bonds[i];
    result.mean_local_q6 += result.local_q6[i] / static_cast<double>(n);
  }
  // Random directions: each unordered bond enters twice with the same Y_6m (l even), so
  // <|sum Y|^2> = 2 total_bonds (2l + 1) / (4 pi) and Q6 ~ sqrt(2 / total_bonds).
  if (total_bonds > 0) result.random_q6 = std::sqrt(2.0 / static_cast<double>(total_bonds));
  if (total_bonds > 0) {
    double sum = 0.0;
    for (const Complex& c : total) sum += std::norm(c);
    result.global_q6 = std::sqrt(norm * sum) / static_cast<double>(total_bonds);
  }
  // ten Wolde et al.: bond i-j is solid-like if the normalised q6(i).q6(j)* exceeds 0.7.
  long solid = 0;
  for (uint32_t i = 0; i < n; ++i) {
    int solid_bonds = 0;
    for (uint32_t j : neighbours[i]) {
      if (q_norm[i] == 0.0 || q_norm[j] == 0.0) continue;
      Complex dot = 0.0;
      for (int m = 0; m <= 2 * l; ++m) dot += q[i][m] * std::conj(q[j][m]);
      solid_bonds += dot.real() / (q_norm[i] * q_norm[j]) > 0.7;
    }
    solid += solid_bonds >= min_solid_bonds;
  }
  result.solid_fraction = static_cast<double>(solid) / static_cast<double>(n);
  return result;
}

}  // namespace edbd::analysis
