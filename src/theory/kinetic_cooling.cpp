// Homogeneous cooling under any collision rule in the molecular-chaos approximation; see
// kinetic_cooling.hpp for the method.
#include "theory/kinetic_cooling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <variant>

#include "core/random.hpp"
#include "theory/hard_sphere_theory.hpp"

namespace edbd::theory {

namespace {

void require_species(const SphereSpecies& s) {
  if (!(s.mass > 0.0) || !std::isfinite(s.mass) || !(s.radius > 0.0) || !std::isfinite(s.radius) ||
      !(s.inertia > 0.0) || !std::isfinite(s.inertia))
    throw std::invalid_argument("kinetic cooling: mass, radius and inertia must be finite and > 0");
}

// Running mean and sum of squared deviations (Welford).
struct Moments {
  double n = 0.0, mean = 0.0, m2 = 0.0;
  void add(double v) {
    n += 1.0;
    const double d = v - mean;
    mean += d / n;
    m2 += d * (v - mean);
  }
  double se() const { return n > 1.0 ? std::sqrt(m2 / (n - 1.0) / n) : 0.0; }
};

// (m/2) [(v_i' - v_i).(v_i' + v_i) + (v_j' - v_j).(v_j' + v_j)]: the change of m (|v_i|^2 + |v_j|^2)/2.
double energy_change(double m, const Vec3& a, const Vec3& a2, const Vec3& b, const Vec3& b2) {
  return 0.5 * m * ((a2 - a).dot(a2 + a) + (b2 - b).dot(b2 + b));
}

}  // namespace

CollisionSamples draw_collision_samples(std::size_t count, std::uint64_t seed) {
  CollisionSamples s;
  s.rayleigh.resize(count);
  s.normals.resize(count);
  RandomStream rng(seed, make_stream_id(RandomPurpose::analysis, 0), 0);
  for (std::size_t k = 0; k < count; ++k) {
    s.rayleigh[k] = std::sqrt(-2.0 * std::log(rng.uniform()));  // uniform() is in (0, 1)
    for (double& z : s.normals[k]) z = rng.normal();
  }
  return s;
}

CollisionAverages collision_averages(const CollisionRule& rule, const SphereSpecies& species, double T_tr,
                                     double T_rot, const CollisionSamples& samples) {
  require_species(species);
  if (!(T_tr >= 0.0) || !(T_rot >= 0.0) || !std::isfinite(T_tr) || !std::isfinite(T_rot))
    throw std::invalid_argument("kinetic cooling: temperatures must be finite and >= 0");
  if (samples.size() < 2) throw std::invalid_argument("kinetic cooling: needs at least 2 samples");
  const double m = species.mass, a = species.radius, I = species.inertia;
  ContactPair pair{Vec3(0, 0, 1), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), m, m, a, a, I, I};
  edbd::validate(rule, pair);
  const double sg = std::sqrt(2.0 * T_tr / m);  // relative-velocity scale
  const double sw = std::sqrt(T_rot / I);       // spin scale
  Moments tr, rot;
  std::visit(
      [&](const auto& r) {
        for (std::size_t k = 0; k < samples.size(); ++k) {
          const auto& z = samples.normals[k];
          const Vec3 g(sg * z[0], sg * z[1], -sg * samples.rayleigh[k]);
          pair.velocity_i = 0.5 * g;
          pair.velocity_j = -pair.velocity_i;
          pair.spin_i = Vec3(sw * z[2], sw * z[3], sw * z[4]);
          pair.spin_j = Vec3(sw * z[5], sw * z[6], sw * z[7]);
          const PostCollision after = apply_impulse(pair, collision_impulse(r, pair));
          tr.add(energy_change(m, pair.velocity_i, after.velocity_i, pair.velocity_j, after.velocity_j));
          rot.add(energy_change(I, pair.spin_i, after.spin_i, pair.spin_j, after.spin_j));
        }
      },
      rule);
  return CollisionAverages{tr.mean, tr.se(), rot.mean, rot.se()};
}

std::array<double, 2> CollisionTable::operator()(double xq) const {
  const std::size_t n = x.size();
  if (n < 2) throw std::logic_error("kinetic cooling: empty collision table");
  const double u = std::clamp(xq, 0.0, 1.0) * static_cast<double>(n - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(u), n - 2);
  const double f = u - static_cast<double>(i);
  return {h_tr[i] + f * (h_tr[i + 1] - h_tr[i]), h_rot[i] + f * (h_rot[i + 1] - h_rot[i])};
}

CollisionTable tabulate_collision_averages(const CollisionRule& rule, const SphereSpecies& species, double T_ref,
                                           std::size_t points, const CollisionSamples& samples) {
  if (!(T_ref > 0.0) || !std::isfinite(T_ref))
    throw std::invalid_argument("kinetic cooling: reference temperature must be finite and > 0");
  if (points < 2) throw std::invalid_argument("kinetic cooling: a table needs at least 2 points");
  CollisionTable t;
  for (std::size_t k = 0; k < points; ++k) {
    const double x = static_cast<double>(k) / static_cast<double>(points - 1);
    const CollisionAverages c = collision_averages(rule, species, (1.0 - x) * T_ref, x * T_ref, samples);
    t.x.push_back(x);
    t.h_tr.push_back(c.dE_tr / T_ref);
    t.h_tr_se.push_back(c.dE_tr_se / T_ref);
    t.h_rot.push_back(c.dE_rot / T_ref);
    t.h_rot_se.push_back(c.dE_rot_se / T_ref);
  }
  return t;
}

std::vector<theory::CoolingState> integrate_kinetic_cooling(const CollisionTable& table, const CoolingGas& gas,
                                                            double T_tr0, double T_rot0,
                                                            const std::vector<double>& times,
                                                            double steps_per_collision) {
  require_species(gas.species);
  if (!(gas.number_density > 0.0) || !(gas.contact_value > 0.0))
    throw std::invalid_argument("kinetic cooling: number density and contact value must be > 0");
  if (!(steps_per_collision > 0.0))
    throw std::invalid_argument("kinetic cooling: steps per collision time must be > 0");
  const double sigma = 2.0 * gas.species.radius;
  // Enskog rate at T_tr (0 for T_tr <= 0: no relative motion, no collisions).
  const auto rate = [&](double T_tr) {
    return T_tr > 0.0 ? theory::enskog_collision_frequency(gas.number_density, sigma, gas.contact_value, T_tr,
                                                           gas.species.mass)
                      : 0.0;
  };
  const auto rhs = [&](double T_tr, double T_rot) -> std::array<double, 2> {
    T_tr = std::max(T_tr, 0.0);
    T_rot = std::max(T_rot, 0.0);
    const double e = T_tr + T_rot;
    if (!(e > 0.0)) return {0.0, 0.0};
    const auto h = table(T_rot / e);
    const double c = rate(T_tr) / 3.0 * e;
    return {c * h[0], c * h[1]};
  };
  const auto max_step = [&](double T_tr, double) {
    const double w = rate(T_tr);
    return w > 0.0 ? 1.0 / (steps_per_collision * w) : std::numeric_limits<double>::infinity();
  };
  return theory::integrate_two_temperatures(rhs, T_tr0, T_rot0, times, max_step);
}

}  // namespace edbd::theory
