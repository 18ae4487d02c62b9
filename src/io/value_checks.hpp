#pragma once
// Values a reader rejects although HDF5 read them (issue 11, item 5): non-finite numbers and
// physically impossible ones, which a damaged file (or a bug) produces and no run can. Each check
// returns "" or what is wrong, for an IoError naming file, dataset, frame and particle.
#include <cmath>
#include <string>

#include "base/number_text.hpp"
#include "core/vec.hpp"

namespace edbd::io {

// Positions are stored folded into the box [0, L)^3 (state files: at the particles' local times,
// so a little outside): anything beyond one box edge outside it is impossible.
inline std::string implausible_position(const Vec3& r, double box_edge) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(r[k])) return "position component " + format_real(r[k]) + " is not finite";
    if (r[k] < -box_edge || r[k] > 2.0 * box_edge)
      return "position component " + format_real(r[k]) + " is far outside the box [0, " + format_real(box_edge) + ")";
  }
  return {};
}

inline std::string implausible_vector(const Vec3& v, const char* what) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(v[k])) return std::string(what) + " component " + format_real(v[k]) + " is not finite";
  return {};
}

// An orientation is a unit quaternion (the engines keep |q| = 1 to rounding).
inline std::string implausible_orientation(const Quat& q) {
  const double n2 = q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z();
  if (!std::isfinite(n2)) return "orientation is not finite";
  if (std::abs(n2 - 1.0) > 1e-4) return "orientation is not a unit quaternion (|q|^2 = " + format_real(n2) + ")";
  return {};
}

}  // namespace edbd::io
