#pragma once
// Positions folded into the periodic box as three coordinate arrays (inside the analysis
// library: the pair search of g(r) and the grid assignment of S(k) both start from them).
#include <stdexcept>
#include <vector>

#include "core/box.hpp"
#include "core/vec.hpp"

namespace edbd::analysis {

// Folded coordinates in [0, L)^3 as three arrays.
inline void fold(const std::vector<Vec3>& r, const Box& box, std::vector<double>& x, std::vector<double>& y,
                 std::vector<double>& z) {
  const std::size_t n = r.size();
  x.resize(n), y.resize(n), z.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!r[i].allFinite()) throw std::invalid_argument("structure: non-finite position");
    const Vec3 w = box.wrap(r[i]);
    x[i] = w[0], y[i] = w[1], z[i] = w[2];
  }
}

}  // namespace edbd::analysis
