#pragma once
// Small vector and quaternion types of the engine (Eigen fixed-size types).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>

namespace edbd {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;  // unit quaternion, (w, x, y, z)

inline constexpr double infinity = std::numeric_limits<double>::infinity();
inline constexpr double pi = 3.14159265358979323846;

}  // namespace edbd
