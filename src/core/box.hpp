#pragma once
// Cubic periodic box with the minimum-image convention.
#include <cmath>
#include <stdexcept>

#include "core/vec.hpp"

namespace edbd {

struct Box {
  double edge = 1.0;  // L, in length units

  explicit Box(double edge_length) : edge(edge_length) {
    if (!(edge_length > 0.0) || !std::isfinite(edge_length))
      throw std::invalid_argument("box edge must be positive and finite");
  }
  double volume() const { return edge * edge * edge; }

  // Shortest periodic image of a separation vector (exact for |d_k| < L/2 + L*n).
  Vec3 minimum_image(Vec3 d) const {
    const double inv = 1.0 / edge;
    for (int k = 0; k < 3; ++k) d[k] -= edge * std::nearbyint(d[k] * inv);
    return d;
  }
  // Minimum image of a separation known to be shorter than L/2 in truth and off by at most one
  // box edge per component (particles near their folded list centres): one compare per side.
  Vec3 nearby_image(Vec3 d) const {
    const double half = 0.5 * edge;
    for (int k = 0; k < 3; ++k) {
      if (d[k] > half) d[k] -= edge;
      if (d[k] < -half) d[k] += edge;
    }
    return d;
  }
  // Position folded into [0, L)^3.
  Vec3 wrap(Vec3 r) const {
    for (int k = 0; k < 3; ++k) {
      r[k] -= edge * std::floor(r[k] / edge);
      if (r[k] >= edge) r[k] = 0.0;  // rounding of values just below 0
    }
    return r;
  }
};

// Box edge of a cubic box holding spheres of total volume v_spheres at packing fraction phi.
inline Box box_for_packing_fraction(double sphere_volume_sum, double phi) {
  if (!(phi > 0.0) || !(phi < 1.0))
    throw std::invalid_argument("packing fraction must lie in (0, 1)");
  return Box(std::cbrt(sphere_volume_sum / phi));
}

}  // namespace edbd
