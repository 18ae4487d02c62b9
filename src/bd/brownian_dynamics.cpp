#include "bd/brownian_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "bd/force_kernels.hpp"
#include "core/random.hpp"

namespace edbd::bd {

namespace {

// The noise of step `step`: for every particle i, the stream (seed, brownian_displacement, step),
// substream i, gives xi_i (its first three normals) and, with rotation, eta_i (the next three).
void draw_step_noise(uint64_t seed, uint64_t step, std::vector<Vec3>& xi, std::vector<Vec3>* eta) {
  const uint64_t stream = make_stream_id(RandomPurpose::brownian_displacement, step);
  for (uint32_t i = 0; i < xi.size(); ++i) {
    RandomStream rs(seed, stream, i);
    const double x = rs.normal(), y = rs.normal();
    xi[i] = Vec3(x, y, rs.normal());
    if (eta) {
      const double u = rs.normal(), v = rs.normal();
      (*eta)[i] = Vec3(u, v, rs.normal());
    }
  }
}

// Quaternions are renormalised every this many steps (rounding drift ~1e-16 per step).
constexpr uint64_t renormalise_interval = 256;

// exp(w/2) as a unit quaternion: rotation by the angle |w| about w/|w|. Below |w| = 0.1 the
// Taylor series of cos(|w|/2) and sin(|w|/2)/|w| (truncation < 1e-19) replaces libm.
Quat rotation_quaternion(const Vec3& w) {
  const double t2 = w.squaredNorm();
  double c, s;
  if (t2 < 0.01) {
    constexpr double c1 = 1.0 / 8, c2 = 1.0 / 48, c3 = 1.0 / 120, c4 = 1.0 / 224;
    constexpr double s1 = 1.0 / 24, s2 = 1.0 / 80, s3 = 1.0 / 168, s4 = 1.0 / 288;
    c = 1.0 - t2 * c1 * (1.0 - t2 * c2 * (1.0 - t2 * c3 * (1.0 - t2 * c4)));
    s = 0.5 * (1.0 - t2 * s1 * (1.0 - t2 * s2 * (1.0 - t2 * s3 * (1.0 - t2 * s4))));
  } else {
    const double t = std::sqrt(t2);
    c = std::cos(0.5 * t);
    s = std::sin(0.5 * t) / t;
  }
  return Quat(c, s * w.x(), s * w.y(), s * w.z());
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("brownian dynamics: " + what);
}

}  // namespace

std::vector<double> event_driven_translational_diffusion(const ParticleState& s, double kT, double dt_t) {
  require(kT > 0.0 && dt_t > 0.0 && std::isfinite(dt_t), "the bath needs kT > 0 and a finite dt_t > 0");
  std::vector<double> d(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) d[i] = kT * dt_t / (2.0 * s.mass[i]);
  return d;
}

std::vector<double> event_driven_rotational_diffusion(const ParticleState& s, double kT, double dt_r) {
  require(kT > 0.0 && dt_r > 0.0, "the rotational bath needs kT > 0 and dt_r > 0");
  if (!std::isfinite(dt_r)) return {};
  std::vector<double> d(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) d[i] = kT * dt_r / (2.0 * s.inertia[i]);
  return d;
}

BrownianDynamics::BrownianDynamics(ParticleState particles, Box box, BrownianOptions options, double start_time)
    : state_(std::move(particles)), box_(box), options_(std::move(options)), start_time_(start_time) {
  require(std::isfinite(start_time), "start time must be finite");
  state_.check_consistent();
  for (std::size_t i = 0; i < state_.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      double& x = state_.position[i][k];
      require(std::isfinite(x), "particle " + std::to_string(i) + " has a non-finite position");
      double shift = std::floor(x / box_.edge);
      x -= shift * box_.edge;
      if (x >= box_.edge) x = 0.0, shift += 1.0;  // x was just below a box face
      state_.image[i][k] += static_cast<int32_t>(shift);
    }
  }
  prepare();
}

BrownianDynamics::BrownianDynamics(ResumeTag, BrownianState state, BrownianOptions options)
    : state_(std::move(state.particles)),
      box_(state.box_edge),
      options_(std::move(options)),
      start_time_(state.start_time),
      step_(state.step),
      counters_(state.counters) {
  state_.check_consistent();
  for (const Vec3& r : state_.position)
    for (int k = 0; k < 3; ++k)
      require(r[k] >= 0.0 && r[k] < box_.edge, "checkpoint positions must lie in the box");
  prepare();
}

BrownianDynamics BrownianDynamics::resume(BrownianState state, BrownianOptions options) {
  return BrownianDynamics(ResumeTag{}, std::move(state), std::move(options));
}

BrownianState BrownianDynamics::checkpoint() const { return {state_, box_.edge, start_time_, step_, counters_}; }

void BrownianDynamics::check_options() const {
  const std::size_t n = state_.size();
  validate(options_.potential);
  require(options_.kT > 0.0 && std::isfinite(options_.kT), "kT must be positive and finite");
  require(options_.time_step > 0.0 && std::isfinite(options_.time_step), "the time step must be positive and finite");
  require(options_.neighbour_skin > 0.0 && std::isfinite(options_.neighbour_skin), "the neighbour skin must be > 0");
  require(options_.translational_diffusion.size() == n, "one translational diffusion coefficient per particle");
  for (double d : options_.translational_diffusion)
    require(d > 0.0 && std::isfinite(d), "translational diffusion coefficients must be positive and finite");
  require(options_.rotational_diffusion.empty() || options_.rotational_diffusion.size() == n,
          "rotational diffusion coefficients: none or one per particle");
  for (double d : options_.rotational_diffusion)
    require(d >= 0.0 && std::isfinite(d), "rotational diffusion coefficients must be >= 0 and finite");
}

void BrownianDynamics::prepare() {
  check_options();
  const std::size_t n = state_.size();
  const double dt = options_.time_step;
  drift_.resize(n), kick_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = options_.translational_diffusion[i];
    drift_[i] = d * dt / options_.kT;
    kick_[i] = std::sqrt(2.0 * d * dt);
  }
  rotation_ = !options_.rotational_diffusion.empty();
  turn_.clear();
  for (double d : options_.rotational_diffusion) turn_.push_back(std::sqrt(2.0 * d * dt));
  for (std::size_t i = 0; i < n; ++i) state_.local_time[i] = time();

  interacting_ = options_.potential.epsilon > 0.0;
  max_sigma_ = 2.0 * state_.max_radius() * options_.potential.sigma_per_contact;
  list_radius_ = (options_.potential.cutoff() + options_.neighbour_skin) * max_sigma_;
  require(!interacting_ || 2.0 * list_radius_ < box_.edge,
          "box edge " + std::to_string(box_.edge) + " must exceed twice the interaction range plus skin (" +
              std::to_string(2.0 * list_radius_) + ")");
  uniform_ = std::all_of(state_.radius.begin(), state_.radius.end(),
                         [&](double a) { return a == state_.radius.front(); });
  cells_.reset();
  if (interacting_ && box_.edge >= 4.0 * list_radius_ && n >= 64) cells_.emplace(box_, list_radius_, n);
  cell_.assign(cells_ ? n : 0, 0);
  for (uint32_t i = 0; i < cell_.size(); ++i) cells_->insert(i, cell_[i] = cells_->cell_at(state_.position[i]));
  build_list();
  compute_forces();
  xi_.resize(n), next_xi_.resize(n), eta_.resize(rotation_ ? n : 0), next_eta_.resize(rotation_ ? n : 0);
  if (options_.integrator == Integrator::leimkuhler_matthews)
    draw_step_noise(options_.seed, step_, xi_, rotation_ ? &eta_ : nullptr);
}

void BrownianDynamics::build_list() {
  const auto n = static_cast<uint32_t>(state_.size());
  list_start_.assign(n + 1, 0);
  list_ids_.clear();
  list_origin_ = state_.position;
  ++counters_.list_rebuilds;
  if (!interacting_) return;  // an ideal gas needs no list
  const double reach2 = list_radius_ * list_radius_;
  std::vector<uint32_t> partners;
  const auto consider = [&](uint32_t i, uint32_t j) {
    if (j > i && box_.nearby_image(state_.position[i] - state_.position[j]).squaredNorm() < reach2)
      partners.push_back(j);
  };
  const auto append = [&](uint32_t i) {
    std::sort(partners.begin(), partners.end());
    list_ids_.insert(list_ids_.end(), partners.begin(), partners.end());
    list_start_[i + 1] = static_cast<uint32_t>(list_ids_.size());
    partners.clear();
  };
  if (cells_) {
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t c = cells_->cell_at(state_.position[i]);
      if (c != cell_[i]) cells_->move(i, cell_[i], c), cell_[i] = c;
    }
    for (uint32_t i = 0; i < n; ++i) {
      cells_->for_each_neighbour(cell_[i], [&](uint32_t j, const Vec3&) { consider(i, j); });
      append(i);
    }
  } else {  // boxes too small for a cell list of this reach: all pairs
    for (uint32_t i = 0; i < n; ++i) {
      for (uint32_t j = i + 1; j < n; ++j) consider(i, j);
      append(i);
    }
  }
}

template <bool uniform, class Kernel>
void BrownianDynamics::accumulate_forces(const Kernel& kernel) {
  // Plain arrays and a branch-free minimum image (the same arithmetic as Box::nearby_image):
  // this loop is half of a step's cost.
  const double lambda = options_.potential.sigma_per_contact;
  const double cut2 = options_.potential.cutoff() * options_.potential.cutoff();
  const auto n = static_cast<uint32_t>(state_.size());
  const double* radius = state_.radius.data();
  const double* position = state_.position.data()->data();
  double* force = force_.data()->data();
  const double edge = box_.edge, half = 0.5 * edge;
  const double s_uniform = lambda * 2.0 * radius[0], s2_uniform = s_uniform * s_uniform;
  const double reach2_uniform = cut2 * s2_uniform;
  const auto image = [&](double d) {
    d = d > half ? d - edge : d;
    return d < -half ? d + edge : d;
  };
  double virial = 0.0;
  for (uint32_t i = 0; i < n; ++i) {
    const double xi = position[3 * i], yi = position[3 * i + 1], zi = position[3 * i + 2];
    const double ai = radius[i];
    // The contributions of partners k < i are already in force[i], added in increasing k.
    double fx = force[3 * i], fy = force[3 * i + 1], fz = force[3 * i + 2];
    for (uint32_t p = list_start_[i]; p < list_start_[i + 1]; ++p) {
      const uint32_t j = list_ids_[p];
      const double dx = image(xi - position[3 * j]), dy = image(yi - position[3 * j + 1]),
                   dz = image(zi - position[3 * j + 2]);
      const double r2 = dx * dx + dy * dy + dz * dz;
      double s2 = s2_uniform;
      if constexpr (uniform) {
        if (r2 >= reach2_uniform) continue;
      } else {
        const double s = lambda * (ai + radius[j]);
        s2 = s * s;
        if (r2 >= cut2 * s2) continue;
      }
      const double f_over_r = kernel(r2, s2);
      const double gx = f_over_r * dx, gy = f_over_r * dy, gz = f_over_r * dz;
      fx += gx, fy += gy, fz += gz;
      force[3 * j] -= gx, force[3 * j + 1] -= gy, force[3 * j + 2] -= gz;
      virial += f_over_r * r2;  // r_ij . F_ij
    }
    force[3 * i] = fx, force[3 * i + 1] = fy, force[3 * i + 2] = fz;
  }
  virial_ = virial;
}

void BrownianDynamics::compute_forces() {
  force_.assign(state_.size(), Vec3::Zero());
  virial_ = 0.0;
  if (!interacting_) return;
  std::visit(
      [&](const auto& shape) {
        const auto kernel = make_force_kernel(shape, options_.potential.epsilon);
        uniform_ ? accumulate_forces<true>(kernel) : accumulate_forces<false>(kernel);
      },
      options_.potential.shape);
  if (!std::isfinite(virial_))
    throw std::runtime_error("brownian dynamics: non-finite forces at step " + std::to_string(step_) +
                             " (overlapping cores; use a smaller time step)");
}

template <class F>
void BrownianDynamics::for_each_interacting_pair(F&& f) const {
  const double lambda = options_.potential.sigma_per_contact;
  const double cut = options_.potential.cutoff();
  for (uint32_t i = 0; i < state_.size(); ++i)
    for (uint32_t p = list_start_[i]; p < list_start_[i + 1]; ++p) {
      const uint32_t j = list_ids_[p];
      const Vec3 d = box_.nearby_image(state_.position[i] - state_.position[j]);
      const double r = d.norm();
      if (r < cut * lambda * (state_.radius[i] + state_.radius[j])) f(i, j, d, r);
    }
}


void BrownianDynamics::step_once() {
  const auto n = static_cast<uint32_t>(state_.size());
  const bool lm = options_.integrator == Integrator::leimkuhler_matthews;
  const double max_drift = options_.potential.cutoff() * max_sigma_;  // one interaction range
  const bool renormalise = (step_ + 1) % renormalise_interval == 0;
  counters_.virial_sum += virial_;
  // xi^n, eta^n (Euler-Maruyama) or xi^(n+1), eta^(n+1) (Leimkuhler-Matthews, with xi^n, eta^n
  // kept from the last step).
  if (lm)
    draw_step_noise(options_.seed, step_ + 1, next_xi_, rotation_ ? &next_eta_ : nullptr);
  else
    draw_step_noise(options_.seed, step_, xi_, rotation_ ? &eta_ : nullptr);
  // Translation (plain arrays: with the force loop the bulk of a step).
  const double edge = box_.edge, half = 0.5 * edge;
  const double* force = force_.data()->data();
  const double* xi = xi_.data()->data();
  const double* xi_next = next_xi_.data()->data();
  const double* origin = list_origin_.data()->data();
  double* position = state_.position.data()->data();
  double max_moved2 = 0.0;  // largest squared displacement since the list was built
  for (uint32_t i = 0; i < n; ++i) {
    double moved2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t m = 3 * std::size_t{i} + k;
      const double noise = lm ? 0.5 * (xi[m] + xi_next[m]) : xi[m];
      const double drift = drift_[i] * force[m];
      if (!(std::abs(drift) < max_drift)) [[unlikely]]  // an overshoot of a steep force (or NaN)
        throw std::runtime_error("brownian dynamics: particle " + std::to_string(i) + " drifted " +
                                 std::to_string(std::abs(drift)) + " in one step at step " + std::to_string(step_) +
                                 ", more than the interaction range (the time step is too large)");
      double x = position[m] + (drift + kick_[i] * noise);
      int32_t& image = state_.image[i][k];
      while (x >= edge) x -= edge, ++image;  // (more than once only in a dilute gas)
      while (x < 0.0) x += edge, --image;
      if (x >= edge) x = 0.0, ++image;  // x was just below 0: x + L rounded to L
      position[m] = x;
      double d = x - origin[m];  // minimum image, as Box::nearby_image
      d = d > half ? d - edge : d;
      d = d < -half ? d + edge : d;
      moved2 += d * d;
    }
    max_moved2 = std::max(max_moved2, moved2);
  }
  if (rotation_) {
    for (uint32_t i = 0; i < n; ++i) {
      const Quat dq = rotation_quaternion(turn_[i] * eta_[i]);
      Quat& q = state_.orientation[i];
      q = dq * q;
      if (renormalise) q.normalize();
    }
  }
  if (lm) xi_.swap(next_xi_), eta_.swap(next_eta_);
  ++step_;
  ++counters_.steps;
  // Two particles approach each other by at most twice the largest displacement.
  const double half_skin = 0.5 * options_.neighbour_skin * max_sigma_;
  if (interacting_ && max_moved2 > half_skin * half_skin) build_list();
  compute_forces();
}

void BrownianDynamics::run_steps(uint64_t n) {
  for (uint64_t k = 0; k < n; ++k) step_once();
  for (double& t : state_.local_time) t = time();
}

uint64_t BrownianDynamics::step_at(double t) const {
  const double steps = (t - start_time_) / options_.time_step;
  if (!(steps > -1e-9)) return 0;
  return static_cast<uint64_t>(std::floor(steps + 1e-9));
}

void BrownianDynamics::run_until(double t_end) {
  const uint64_t target = step_at(t_end);
  if (target > step_) run_steps(target - step_);
}

Vec3 BrownianDynamics::unwrapped_position(uint32_t i) const {
  const auto& m = state_.image[i];
  return state_.position[i] + box_.edge * Vec3(m[0], m[1], m[2]);
}

double BrownianDynamics::potential_energy() const {
  double u = 0.0;
  for_each_interacting_pair([&](uint32_t i, uint32_t j, const Vec3&, double r) {
    u += pair_energy(options_.potential, r, state_.radius[i] + state_.radius[j]);
  });
  return u;
}

ConfigurationalTerms BrownianDynamics::configurational_terms() const {
  ConfigurationalTerms c;
  for (const Vec3& f : force_) c.force_squared += f.squaredNorm();
  for_each_interacting_pair([&](uint32_t i, uint32_t j, const Vec3&, double r) {
    const double contact = state_.radius[i] + state_.radius[j];
    // laplacian_i + laplacian_j of V(r_ij): 2 (V'' + 2 V'/r), V' = -force
    c.laplacian += 2.0 * (pair_curvature(options_.potential, r, contact) -
                          2.0 * pair_force(options_.potential, r, contact) / r);
  });
  return c;
}

double BrownianDynamics::min_separation_ratio() const {
  double m = infinity;
  for_each_interacting_pair([&](uint32_t i, uint32_t j, const Vec3&, double r) {
    m = std::min(m, r / (state_.radius[i] + state_.radius[j]));
  });
  return m;
}

ParticleState BrownianDynamics::snapshot() const {
  ParticleState s = state_;
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.local_time[i] = time();
    s.velocity[i] = Vec3::Zero();
    s.spin[i] = Vec3::Zero();
  }
  return s;
}

}  // namespace edbd::bd
