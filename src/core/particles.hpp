#pragma once
// Particle state as a structure of arrays. Translational data is valid at each particle's own
// local_time (lazy free flight); the Simulation owns a ParticleState and keeps it consistent.
#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "core/mechanics.hpp"
#include "core/vec.hpp"

namespace edbd {

struct ParticleState {
  std::vector<Vec3> position;     // valid at local_time; within a neighbour skin of the box
  std::vector<Vec3> velocity;
  std::vector<double> local_time;
  std::vector<std::array<int32_t, 3>> image;  // box crossings, for unwrapped positions
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<double> inertia;    // moment of inertia I = k m a^2
  std::vector<Vec3> spin;         // angular velocity, space frame
  std::vector<Quat> orientation;  // body -> space rotation

  std::size_t size() const { return position.size(); }

  // N particles at the origin, at rest, with the given radius, mass and inertia factor k.
  static ParticleState uniform(std::size_t n, double radius, double mass, double inertia_factor) {
    if (!(radius > 0.0) || !(mass > 0.0) || !(inertia_factor > 0.0))
      throw std::invalid_argument("radius, mass and inertia factor must be positive");
    ParticleState s;
    s.position.assign(n, Vec3::Zero());
    s.velocity.assign(n, Vec3::Zero());
    s.local_time.assign(n, 0.0);
    s.image.assign(n, {0, 0, 0});
    s.radius.assign(n, radius);
    s.mass.assign(n, mass);
    s.inertia.assign(n, moment_of_inertia(inertia_factor, mass, radius));
    s.spin.assign(n, Vec3::Zero());
    s.orientation.assign(n, Quat::Identity());
    return s;
  }

  // Throws unless every array has the same length and every parameter is physical.
  void check_consistent() const {
    const std::size_t n = size();
    if (velocity.size() != n || local_time.size() != n || image.size() != n ||
        radius.size() != n || mass.size() != n || inertia.size() != n || spin.size() != n ||
        orientation.size() != n)
      throw std::invalid_argument("particle arrays have different lengths");
    for (std::size_t i = 0; i < n; ++i)
      if (!(radius[i] > 0.0) || !(mass[i] > 0.0) || !(inertia[i] > 0.0))
        throw std::invalid_argument("particle " + std::to_string(i) +
                                    ": radius, mass and inertia must be positive");
  }

  double max_radius() const {
    double a = 0.0;
    for (double r : radius) a = r > a ? r : a;
    return a;
  }

  // Kinetic energies sum_i m_i v_i^2 / 2 and sum_i I_i w_i^2 / 2.
  double translational_kinetic_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < size(); ++i) e += 0.5 * mass[i] * velocity[i].squaredNorm();
    return e;
  }
  double rotational_kinetic_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < size(); ++i) e += 0.5 * inertia[i] * spin[i].squaredNorm();
    return e;
  }
};

}  // namespace edbd
