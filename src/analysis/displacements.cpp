#include "analysis/displacements.hpp"

#include <cmath>
#include <stdexcept>

namespace edbd::analysis {

namespace {
void check_sizes(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size() || a.empty())
    throw std::invalid_argument("displacements need two non-empty frames of equal size");
}
}  // namespace

double mean_squared_displacement(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  check_sizes(from, to);
  double sum = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i) sum += (to[i] - from[i]).squaredNorm();
  return sum / static_cast<double>(from.size());
}

double self_intermediate_scattering(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                                    double k) {
  check_sizes(from, to);
  double sum = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const double x = k * (to[i] - from[i]).norm();
    sum += x < 1e-4 ? 1.0 - x * x / 6.0 : std::sin(x) / x;
  }
  return sum / static_cast<double>(from.size());
}

}  // namespace edbd::analysis
