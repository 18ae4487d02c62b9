#pragma once
// Exact collision prediction for two hard spheres in free flight (physics.md section 2).
#include <algorithm>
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

// Growing spheres (Lubachevsky-Stillinger compression, physics.md sec. 5): the contact distance
// grows linearly, sigma(now + tau) = sigma + sigma_rate tau (sigma_rate >= 0). The gap
// f(tau) = |dr + dv tau|^2 - (sigma + sigma_rate tau)^2 = A tau^2 + 2 B tau + C with
// A = dv^2 - sigma_rate^2, B = dr.dv - sigma sigma_rate, C = dr^2 - sigma^2; the earliest tau >= 0
// with f(tau) = 0 and f decreasing, or infinity. Pairs at or (by rounding) inside contact with
// B < 0 collide at once; with B >= 0 they separate, and meet again only when A < 0 (relative speed
// below the growth speed). Each root is written without cancellation. sigma_rate = 0 gives
// predict_collision's result.
inline double predict_growing_collision(const Vec3& dr, const Vec3& dv, double sigma, double sigma_rate) {
  const double a = dv.squaredNorm() - sigma_rate * sigma_rate;
  const double b = dr.dot(dv) - sigma * sigma_rate;
  const double c = dr.squaredNorm() - sigma * sigma;
  if (b >= 0.0) {
    if (!(a < 0.0)) return infinity;  // receding at least as fast as the growth, for ever
    // f rises, then falls through zero at the larger root (B + sqrt(B^2 - AC)) / (-A).
    return (b + std::sqrt(std::max(0.0, b * b - a * c))) / -a;
  }
  if (c <= 0.0) return 0.0;
  const double disc = b * b - a * c;  // > B^2 > 0 when A < 0
  if (disc < 0.0) return infinity;
  return c / (-b + std::sqrt(disc));
}

// As predict_growing_collision, but returns infinity early (without the square root) when the
// contact cannot come before `deadline`: for A >= 0 and B < 0 the root is never below C/(-2B).
inline double predict_growing_collision_before(const Vec3& dr, const Vec3& dv, double sigma,
                                               double sigma_rate, double deadline) {
  const double a = dv.squaredNorm() - sigma_rate * sigma_rate;
  const double b = dr.dot(dv) - sigma * sigma_rate;
  const double c = dr.squaredNorm() - sigma * sigma;
  if (b >= 0.0) {
    if (!(a < 0.0)) return infinity;
    return (b + std::sqrt(std::max(0.0, b * b - a * c))) / -a;
  }
  if (c <= 0.0) return 0.0;
  if (a >= 0.0 && c >= -2.0 * b * deadline) return infinity;
  const double disc = b * b - a * c;
  if (disc < 0.0) return infinity;
  return c / (-b + std::sqrt(disc));
}

// Neighbour-list exit: the smallest tau > 0 with |d + v tau| = radius for a particle at d from its
// list centre (|d| <= radius), moving with v: the positive root of A tau^2 + 2 B tau + C = 0 with
// C <= 0, written without cancellation. Infinity if v = 0, or (cheap bound, no square root) if it
// stays inside for the next `horizon`: (|d| + |v| h)^2 <= 2 (d^2 + v^2 h^2) < radius^2.
inline double list_exit_time(const Vec3& d, const Vec3& v, double radius, double horizon) {
  const double a = v.squaredNorm();
  if (a == 0.0) return infinity;
  if (2.0 * (d.squaredNorm() + a * horizon * horizon) < radius * radius) return infinity;
  const double b = d.dot(v);
  const double c = std::min(0.0, d.squaredNorm() - radius * radius);
  const double root = std::sqrt(b * b - a * c);
  return b > 0.0 ? -c / (b + root) : (root - b) / a;
}

}  // namespace edbd
