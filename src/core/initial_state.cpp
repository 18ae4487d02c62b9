#include "core/initial_state.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/cell_list.hpp"
#include "core/random.hpp"

namespace edbd {

namespace {

// Uniform point in the ball of radius rho (rejection from the cube).
Vec3 uniform_in_ball(RandomStream& rng, double rho) {
  for (;;) {
    const Vec3 u(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
    if (u.squaredNorm() <= 1.0) return rho * u;
  }
}

}  // namespace

double sphere_volume(const ParticleState& s) {
  double v = 0.0;
  for (double a : s.radius) v += 4.0 / 3.0 * pi * a * a * a;
  return v;
}

Box place_on_fcc_lattice(ParticleState& s, double phi, uint64_t seed, double displacement_fraction) {
  if (!(displacement_fraction >= 0.0) || !(displacement_fraction <= 1.0))
    throw std::invalid_argument("FCC displacement fraction must lie in [0, 1]");
  const std::size_t n_particles = s.size();
  const auto cells = static_cast<std::size_t>(std::llround(std::cbrt(n_particles / 4.0)));
  if (n_particles == 0 || 4 * cells * cells * cells != n_particles)
    throw std::invalid_argument("FCC start needs N = 4 n^3 particles (32, 108, 256, 500, 864, 1372, ...), got N = " +
                                std::to_string(n_particles));
  const Box box = box_for_packing_fraction(sphere_volume(s), phi);
  const double lattice = box.edge / static_cast<double>(cells);
  const double r_max = std::sqrt(2.0) * lattice / 4.0;  // half the nearest-neighbour distance
  const double displacement = displacement_fraction * (r_max - s.max_radius());
  if (r_max < s.max_radius())
    throw std::invalid_argument("phi = " + std::to_string(phi) +
                                " is above FCC close packing for these radii");
  static const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  // Unit cells in Morton (Z-curve) order, so that neighbouring particles have nearby ids and
  // their data share cache lines and pages throughout the run.
  std::vector<std::array<uint32_t, 3>> unit_cells;
  for (uint32_t z = 0; z < cells; ++z)
    for (uint32_t y = 0; y < cells; ++y)
      for (uint32_t x = 0; x < cells; ++x) unit_cells.push_back({x, y, z});
  std::sort(unit_cells.begin(), unit_cells.end(),
            [](const auto& a, const auto& b) { return morton_code(a) < morton_code(b); });
  RandomStream rng(seed, make_stream_id(RandomPurpose::initial_positions, 0), 0);
  std::size_t i = 0;
  for (const auto& [x, y, z] : unit_cells)
    for (const auto& b : basis) {
      const Vec3 site = lattice * Vec3(x + b[0] + 0.25, y + b[1] + 0.25, z + b[2] + 0.25);
      s.position[i++] = box.wrap(site + uniform_in_ball(rng, displacement));
    }
  return box;
}

void sort_along_z_curve(ParticleState& s, const Box& box) {
  const auto n = static_cast<uint32_t>(s.size());
  const CellList cells(box, std::min(2.0 * s.max_radius(), box.edge / 4.0), n);
  renumber_particles(s, cells.z_curve_order(n, [&](uint32_t i) { return cells.cell_at(box.wrap(s.position[i])); }));
}

void renumber_particles(ParticleState& s, const std::vector<uint32_t>& order) {
  const auto refuse = [] { throw std::invalid_argument("renumbering particles: the order is not a permutation of the state's particles"); };
  if (order.size() != s.size()) refuse();
  std::vector<bool> seen(s.size(), false);
  for (const uint32_t i : order) {
    if (i >= s.size() || seen[i]) refuse();
    seen[i] = true;
  }
  const auto renumber = [&](auto& values) {
    auto sorted = values;
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = values[order[k]];
    values = std::move(sorted);
  };
  renumber(s.position), renumber(s.velocity), renumber(s.local_time), renumber(s.image), renumber(s.radius);
  renumber(s.mass), renumber(s.inertia), renumber(s.spin), renumber(s.orientation);
  static_assert(sizeof(ParticleState) == 9 * sizeof(std::vector<double>), "every array of ParticleState is renumbered");
}

Box place_randomly(ParticleState& s, double phi, uint64_t seed, uint64_t max_attempts) {
  const Box box = box_for_packing_fraction(sphere_volume(s), phi);
  const double contact = 2.0 * s.max_radius();
  const int per_side = std::max(1, static_cast<int>(box.edge / contact));
  const double side = box.edge / per_side;
  std::vector<std::vector<uint32_t>> grid(static_cast<std::size_t>(per_side) * per_side * per_side);
  const auto cell_coord = [&](double x) { return std::min(per_side - 1, static_cast<int>(x / side)); };
  RandomStream rng(seed, make_stream_id(RandomPurpose::insertion, 0), 0);
  uint64_t attempts = 0;
  for (uint32_t i = 0; i < s.size(); ++i) {
    for (;;) {
      if (++attempts > max_attempts)
        throw std::invalid_argument("random insertion failed at phi = " + std::to_string(phi) +
                                    " after " + std::to_string(max_attempts) +
                                    " attempts (placed " + std::to_string(i) +
                                    " particles); use the FCC or compression start");
      const Vec3 r(box.edge * rng.uniform(), box.edge * rng.uniform(), box.edge * rng.uniform());
      const int cx = cell_coord(r.x()), cy = cell_coord(r.y()), cz = cell_coord(r.z());
      bool overlap = false;
      // 27 neighbouring cells (with fewer than 3 per side some are visited twice: harmless).
      for (int dz = -1; dz <= 1 && !overlap; ++dz)
        for (int dy = -1; dy <= 1 && !overlap; ++dy)
          for (int dx = -1; dx <= 1 && !overlap; ++dx) {
            const auto wrap = [&](int c) { return (c + per_side) % per_side; };
            const auto& cell = grid[(wrap(cz + dz) * per_side + wrap(cy + dy)) * per_side + wrap(cx + dx)];
            for (uint32_t j : cell) {
              const double sigma = s.radius[i] + s.radius[j];
              if (box.minimum_image(r - s.position[j]).squaredNorm() < sigma * sigma) {
                overlap = true;
                break;
              }
            }
          }
      if (overlap) continue;
      s.position[i] = r;
      grid[(cz * per_side + cy) * per_side + cx].push_back(i);
      break;
    }
  }
  return box;
}

void assign_maxwell_boltzmann(ParticleState& s, double kT, uint64_t seed) {
  if (!(kT > 0.0)) throw std::invalid_argument("kT must be positive");
  const std::size_t n = s.size();
  Vec3 momentum = Vec3::Zero();
  double total_mass = 0.0;
  for (uint32_t i = 0; i < n; ++i) {
    RandomStream rng(seed, make_stream_id(RandomPurpose::initial_velocities, 0), i);
    const double v_width = std::sqrt(kT / s.mass[i]);
    const double w_width = std::sqrt(kT / s.inertia[i]);
    for (int k = 0; k < 3; ++k) s.velocity[i][k] = v_width * rng.normal();
    for (int k = 0; k < 3; ++k) s.spin[i][k] = w_width * rng.normal();
    momentum += s.mass[i] * s.velocity[i];
    total_mass += s.mass[i];
  }
  const Vec3 drift = momentum / total_mass;
  double energy = 0.0;
  for (uint32_t i = 0; i < n; ++i) {
    s.velocity[i] -= drift;
    energy += 0.5 * s.mass[i] * s.velocity[i].squaredNorm();
  }
  if (n > 1) {
    const double scale = std::sqrt(1.5 * (n - 1) * kT / energy);
    for (auto& v : s.velocity) v *= scale;
  }
  // Spins: no conserved total to remove, so 3 N rotational degrees of freedom.
  if (n > 0) {
    const double scale = std::sqrt(1.5 * n * kT / s.rotational_kinetic_energy());
    for (auto& w : s.spin) w *= scale;
  }
}

void assign_random_orientations(ParticleState& s, uint64_t seed) {
  for (uint32_t i = 0; i < s.size(); ++i) {
    RandomStream rng(seed, make_stream_id(RandomPurpose::initial_orientations, 0), i);
    // A normalised 4D Gaussian vector is uniform on S^3, i.e. a uniform rotation.
    Quat q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    s.orientation[i] = q.normalized();
  }
}

}  // namespace edbd
