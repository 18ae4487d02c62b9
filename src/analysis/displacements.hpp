#pragma once
// Single-particle dynamics between two frames of unwrapped positions (physics.md sec. 6).
#include <vector>

#include "core/vec.hpp"

namespace edbd::analysis {

// <|r_i(t) - r_i(0)|^2> over particles.
double mean_squared_displacement(const std::vector<Vec3>& from, const std::vector<Vec3>& to);

// Isotropic self-intermediate scattering function <sin(k dr)/(k dr)> over particles.
double self_intermediate_scattering(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                                    double k);

}  // namespace edbd::analysis
