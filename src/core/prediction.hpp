#pragma once
// Exact collision prediction for two hard spheres in free flight (physics.md section 2).
#include <cmath>

#include "core/vec.hpp"

namespace edbd {

// Time until spheres at separation dr = r_i - r_j with relative velocity dv = v_i - v_j reach
// contact distance sigma; infinity if they never do. Touching or rounded-into-overlap pairs that
// approach collide at once (tau = 0); receding pairs never do. Cancellation-free root.
inline double predict_collision(const Vec3& dr, const Vec3& dv, double sigma) {
  const double b = dr.dot(dv);
  if (b >= 0.0) return infinity;
  const double c = dr.squaredNorm() - sigma * sigma;
  if (c <= 0.0) return 0.0;
  const double disc = b * b - dv.squaredNorm() * c;
  if (disc < 0.0) return infinity;
  return c / (-b + std::sqrt(disc));
}

// As predict_collision, but returns infinity early (without the square root) when the contact
// cannot come before `deadline`: the root c/(-b + sqrt(disc)) is never below c/(-2b).
inline double predict_collision_before(const Vec3& dr, const Vec3& dv, double sigma,
                                       double deadline) {
  const double b = dr.dot(dv);
  if (b >= 0.0) return infinity;
  const double c = dr.squaredNorm() - sigma * sigma;
  if (c <= 0.0) return 0.0;
  if (c >= -2.0 * b * deadline) return infinity;
  const double disc = b * b - dv.squaredNorm() * c;
  if (disc < 0.0) return infinity;
  return c / (-b + std::sqrt(disc));
}

}  // namespace edbd
