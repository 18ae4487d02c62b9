#include "core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/prediction.hpp"
#include "core/random.hpp"

namespace edbd {

namespace {

void check_options(const SimulationOptions& o) {
  validate(o.rule);
  if (!(o.kT > 0.0) || !std::isfinite(o.kT)) throw std::invalid_argument("kT must be positive");
  if (!(o.translational_redraw_interval > 0.0))
    throw std::invalid_argument("translational redraw interval dt_t must be positive");
  if (!(o.rotational_redraw_interval > 0.0))
    throw std::invalid_argument("rotational redraw interval dt_r must be positive");
  if (!(o.tc_time >= 0.0) || !std::isfinite(o.tc_time))
    throw std::invalid_argument("TC time t_c must be zero or positive");
}

double max_contact_distance(const ParticleState& s) { return 2.0 * s.max_radius(); }

// Skin of the near-neighbour lists: skin_fraction contact distances, widened in dilute systems
// so that a list holds about 8 particles (lists are then rebuilt rarely), and narrowed where
// the box is too small for the cell list of the list centres (4 cells of contact + skin).
double choose_neighbour_skin(const ParticleState& s, const Box& box, double skin_fraction) {
  if (!(skin_fraction > 0.0) || !(skin_fraction <= 1.0))
    throw std::invalid_argument("neighbour skin must lie in (0, 1] contact distances");
  const double contact = max_contact_distance(s);
  const double density = static_cast<double>(s.size()) / box.volume();
  const double reach_for_8 = std::cbrt(8.0 * 3.0 / (4.0 * pi * density));
  const double skin = std::min(std::max(skin_fraction * contact, reach_for_8 - contact),
                               box.edge / 4.0 * (1.0 - 1e-9) - contact);
  if (!(skin > 0.02 * contact))
    throw std::invalid_argument("box too small: edge L = " + std::to_string(box.edge) +
                                " must exceed 4 contact distances (" +
                                std::to_string(4 * contact) + "); use more particles");
  return skin;
}

}  // namespace

Simulation::Simulation(ParticleState particles, Box box, SimulationOptions options)
    : state_(std::move(particles)),
      box_(box),
      options_(std::move(options)),
      skin_(choose_neighbour_skin(state_, box_, options_.neighbour_skin)),
      cells_(box_, max_contact_distance(state_) + skin_, state_.size()),
      neighbours_(state_.size(), 16),
      queue_(&event_time_) {
  state_.check_consistent();
  check_options(options_);
  const std::size_t n = state_.size();
  if (n < 2) throw std::invalid_argument("a simulation needs at least two particles");
  if (n >= no_event / 2) throw std::invalid_argument("too many particles");
  now_ = state_.local_time[0];
  for (double t : state_.local_time)
    if (t != now_) throw std::invalid_argument("all particles must start at the same time");
  orientation_reference_ = now_;
  initialise_flags();
  list_centre_.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    state_.position[i] = box_.wrap(state_.position[i]);
    list_centre_[i] = state_.position[i];
    cells_.insert(i, cells_.cell_at(list_centre_[i]));
  }
  check_no_overlaps();
  build_all_lists();
  event_time_.assign(n, infinity);
  event_partner_.assign(n, no_event);
  partner_count_.assign(n, 0);
  collision_count_.assign(n, 0);
  if (options_.tc_time > 0.0) last_collision_.assign(n, -infinity);
  if (std::isfinite(options_.rotational_redraw_interval))
    spin_epoch_.assign(n, static_cast<uint64_t>(std::floor(now_ / options_.rotational_redraw_interval)));
  if (std::isfinite(options_.translational_redraw_interval)) {
    next_redraw_index_ =
        static_cast<uint64_t>(std::floor(now_ / options_.translational_redraw_interval)) + 1;
    horizon_ = static_cast<double>(next_redraw_index_) * options_.translational_redraw_interval;
  }
  predict_all();
}

void Simulation::initialise_flags() {
  rule_changes_spins_ = changes_spins(options_.rule);
  spins_change_ = rule_changes_spins_ || std::isfinite(options_.rotational_redraw_interval);
}

EngineState Simulation::checkpoint() const {
  EngineState e;
  e.particles = state_;
  e.box_edge = box_.edge;
  e.time = now_;
  e.horizon = horizon_;
  e.next_redraw_index = next_redraw_index_;
  e.orientation_reference = orientation_reference_;
  e.skin = skin_;
  e.list_centre = list_centre_;
  for (uint32_t i = 0; i < size(); ++i) {
    e.neighbour_count.push_back(neighbours_.count(i));
    e.neighbour_ids.insert(e.neighbour_ids.end(), neighbours_.begin(i), neighbours_.end(i));
  }
  e.event_time = event_time_;
  e.event_partner = event_partner_;
  e.partner_count = partner_count_;
  e.collision_count = collision_count_;
  e.last_collision = last_collision_;
  e.spin_epoch = spin_epoch_;
  e.counters = counters_;
  return e;
}

Simulation Simulation::resume(EngineState state, SimulationOptions options) {
  return Simulation(ResumeTag{}, std::move(state), std::move(options));
}

Simulation::Simulation(ResumeTag, EngineState e, SimulationOptions options)
    : state_(std::move(e.particles)),
      box_(e.box_edge),
      options_(std::move(options)),
      skin_(e.skin),
      cells_(box_, max_contact_distance(state_) + skin_, state_.size()),
      neighbours_(state_.size(), 16),
      queue_(&event_time_) {
  state_.check_consistent();
  check_options(options_);
  const std::size_t n = state_.size();
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("inconsistent checkpoint: " + what);
  };
  if (n < 2) bad("fewer than two particles");
  if (e.list_centre.size() != n || e.neighbour_count.size() != n || e.event_time.size() != n ||
      e.event_partner.size() != n || e.partner_count.size() != n || e.collision_count.size() != n)
    bad("per-particle arrays of different lengths");
  if (!(e.skin > 0.0)) bad("neighbour skin not positive");
  if (e.last_collision.size() != (options_.tc_time > 0.0 ? n : 0))
    bad("TC-model data do not match the TC time of the options");
  if (e.spin_epoch.size() != (std::isfinite(options_.rotational_redraw_interval) ? n : 0))
    bad("rotational redraw data do not match dt_r of the options");
  if (std::isfinite(options_.translational_redraw_interval) != std::isfinite(e.horizon))
    bad("Brownian horizon does not match dt_t of the options");
  now_ = e.time;
  horizon_ = e.horizon;
  next_redraw_index_ = e.next_redraw_index;
  orientation_reference_ = e.orientation_reference;
  list_centre_ = std::move(e.list_centre);
  std::size_t offset = 0;
  for (uint32_t i = 0; i < n; ++i) {
    if (!(state_.local_time[i] <= now_)) bad("a particle's local time lies after the current time");
    if (!(box_.wrap(list_centre_[i]) == list_centre_[i])) bad("list centre outside the box");
    cells_.insert(i, cells_.cell_at(list_centre_[i]));
    if (offset + e.neighbour_count[i] > e.neighbour_ids.size()) bad("neighbour lists truncated");
    for (uint32_t k = 0; k < e.neighbour_count[i]; ++k) {
      const uint32_t j = e.neighbour_ids[offset++];
      if (j >= n || j == i) bad("neighbour id out of range");
      neighbours_.append(i, j);
    }
    const uint32_t partner = e.event_partner[i];
    if (partner > n && partner != no_event) bad("event partner out of range");
  }
  if (offset != e.neighbour_ids.size()) bad("neighbour lists longer than their counts");
  event_time_ = std::move(e.event_time);
  event_partner_ = std::move(e.event_partner);
  partner_count_ = std::move(e.partner_count);
  collision_count_ = std::move(e.collision_count);
  last_collision_ = std::move(e.last_collision);
  spin_epoch_ = std::move(e.spin_epoch);
  counters_ = e.counters;
  initialise_flags();
  check_no_overlaps();
  queue_.rebuild();
}

void Simulation::check_no_overlaps() const {
  for (uint32_t i = 0; i < size(); ++i)
    cells_.for_each_neighbour(cells_.cell_of(i), [&](uint32_t j, const Vec3&) {
      if (j <= i) return;
      const Vec3 dr = separation(i, j);
      const double sigma = state_.radius[i] + state_.radius[j];
      if (dr.norm() < sigma * (1.0 - 1e-9))  // touching pairs (rounding) are valid
        throw std::invalid_argument("overlapping particles " + std::to_string(i) + " and " +
                                    std::to_string(j) + ": distance " +
                                    std::to_string(dr.norm()) + " < contact distance " +
                                    std::to_string(sigma));
    });
}

// ---------------------------------------------------------------- free flight and rotation

void Simulation::rotate_free(Quat& q, const Vec3& w, double dt) const {
  // physics.md sec. 1: q <- exp(w dt/2) (x) q with the space-frame angular velocity w.
  const double x2 = 0.25 * w.squaredNorm() * dt * dt;  // (half the rotation angle)^2
  if (x2 == 0.0) return;
  double cos_x, sin_x_over_speed;
  if (x2 < 9e-4) {
    // Taylor series in x^2, truncation error below x^8/8! < 2e-17: exact to rounding.
    cos_x = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0));
    sin_x_over_speed = 0.5 * dt * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0)));
  } else {
    const double x = std::sqrt(x2);
    cos_x = std::cos(x);
    sin_x_over_speed = 0.5 * dt * std::sin(x) / x;
  }
  const Quat dq(cos_x, sin_x_over_speed * w.x(), sin_x_over_speed * w.y(), sin_x_over_speed * w.z());
  q = dq * q;
  // Renormalise with one Newton step for 1/|q| (|q| stays 1 to rounding, so this is exact to
  // O(eps^2) and needs no square root or division).
  q.coeffs() *= 1.5 - 0.5 * q.squaredNorm();
}

void Simulation::advance_rotation(uint32_t i, Quat& q, Vec3& w, uint64_t& epoch, double from,
                                  double to) const {
  const double dt_r = options_.rotational_redraw_interval;
  if (std::isfinite(dt_r)) {
    // Lazy rotational redraws at k dt_r, k > epoch (physics.md sec. 4): w ~ N(0, kT/I).
    const double width = std::sqrt(options_.kT / state_.inertia[i]);
    for (double boundary = static_cast<double>(epoch + 1) * dt_r; boundary <= to;
         boundary = static_cast<double>(epoch + 1) * dt_r) {
      rotate_free(q, w, boundary - from);
      ++epoch;
      RandomStream rng(options_.seed, make_stream_id(RandomPurpose::rotational_redraw, epoch), i);
      for (int k = 0; k < 3; ++k) w[k] = width * rng.normal();
      from = boundary;
    }
  }
  rotate_free(q, w, to - from);
}

void Simulation::advance(uint32_t i, double t) {
  const double from = state_.local_time[i];
  if (t == from) return;
  state_.position[i] += state_.velocity[i] * (t - from);
  if (spins_change_) {
    uint64_t dummy = 0;
    uint64_t& epoch = spin_epoch_.empty() ? dummy : spin_epoch_[i];
    advance_rotation(i, state_.orientation[i], state_.spin[i], epoch, from, t);
  }
  state_.local_time[i] = t;
}

// ---------------------------------------------------------------- neighbour lists

Vec3 Simulation::separation(uint32_t i, uint32_t j) const {
  // Positions stay within skin/2 of folded centres and listed pairs are far closer than L/2.
  return box_.nearby_image(state_.position[i] + state_.velocity[i] * (now_ - state_.local_time[i]) -
                           (state_.position[j] + state_.velocity[j] * (now_ - state_.local_time[j])));
}

bool Simulation::centres_within_reach(uint32_t i, uint32_t j, const Vec3& shift) const {
  const double reach = state_.radius[i] + state_.radius[j] + skin_;
  return (list_centre_[i] - (list_centre_[j] + shift)).squaredNorm() < reach * reach;
}

void Simulation::build_all_lists() {
  for (uint32_t i = 0; i < size(); ++i)
    cells_.for_each_neighbour(cells_.cell_of(i), [&](uint32_t j, const Vec3& shift) {
      if (j > i && centres_within_reach(i, j, shift)) neighbours_.link(i, j);
    });
}

void Simulation::rebuild_list(uint32_t i) {
  // i is at now_; fold it into the box (its centre must be folded for the cell list).
  Vec3& r = state_.position[i];
  for (int k = 0; k < 3; ++k) {
    if (r[k] >= box_.edge) r[k] -= box_.edge, ++state_.image[i][k];
    if (r[k] < 0.0) r[k] += box_.edge, --state_.image[i][k];
    if (r[k] >= box_.edge) r[k] = 0.0, ++state_.image[i][k];  // -ulp + L rounded up to L
  }
  list_centre_[i] = r;
  neighbours_.unlink_all(i);
  cells_.move(i, cells_.cell_at(list_centre_[i]));
  cells_.for_each_neighbour(cells_.cell_of(i), [&](uint32_t j, const Vec3& shift) {
    if (j != i && centres_within_reach(i, j, shift)) neighbours_.link(i, j);
  });
  ++counters_.list_rebuilds;
}

// ---------------------------------------------------------------- prediction

double Simulation::list_exit_time(uint32_t i) const {
  // Smallest tau > 0 with |d + v tau| = skin/2, d = r_i - c_i (|d| <= skin/2): the positive
  // root of A tau^2 + 2 B tau + C = 0 with C <= 0, written without cancellation.
  const Vec3 d = state_.position[i] - list_centre_[i];
  const Vec3& v = state_.velocity[i];
  const double a = v.squaredNorm();
  if (a == 0.0) return infinity;
  // Cheap exit before the horizon: (|d| + |v| h)^2 <= 2 (d^2 + v^2 h^2) < (skin/2)^2.
  const double h = horizon_ - now_;
  if (2.0 * (d.squaredNorm() + a * h * h) < 0.25 * skin_ * skin_) return infinity;
  const double b = d.dot(v);
  const double c = std::min(0.0, d.squaredNorm() - 0.25 * skin_ * skin_);
  const double root = std::sqrt(b * b - a * c);
  return b > 0.0 ? -c / (b + root) : (root - b) / a;
}

void Simulation::predict(uint32_t i) {
  ++counters_.predictions;
  const uint32_t n = static_cast<uint32_t>(size());
  double best = list_exit_time(i);  // relative to now_
  uint32_t partner = n;
  if (!(now_ + best < horizon_)) best = horizon_ - now_, partner = no_event;
  const Vec3 ri = state_.position[i];
  const Vec3 vi = state_.velocity[i];
  const double ai = state_.radius[i];
  for (const uint32_t* p = neighbours_.begin(i); p != neighbours_.end(i); ++p) {
    const uint32_t j = *p;
    const Vec3 dr = box_.nearby_image(ri - (state_.position[j] + state_.velocity[j] * (now_ - state_.local_time[j])));
    const double tau = predict_collision_before(dr, vi - state_.velocity[j], ai + state_.radius[j], best);
    if (tau < best) best = tau, partner = j;
  }
  counters_.pair_checks += neighbours_.count(i);
  event_partner_[i] = partner;
  event_time_[i] = partner == no_event ? infinity : now_ + best;
  if (partner < n) partner_count_[i] = collision_count_[partner];
}

void Simulation::predict_all() {
  // Bulk re-prediction with every particle at now_: each listed pair is predicted once and
  // updates both partners (half the work of N separate predict() calls).
  const uint32_t n = static_cast<uint32_t>(size());
  for (uint32_t i = 0; i < n; ++i) {
    advance(i, now_);
    event_time_[i] = list_exit_time(i);  // relative to now_ until the end
    event_partner_[i] = n;
    if (!(now_ + event_time_[i] < horizon_)) event_time_[i] = horizon_ - now_, event_partner_[i] = no_event;
  }
  counters_.predictions += n;
  for (uint32_t i = 0; i < n; ++i) {
    const Vec3 ri = state_.position[i];
    const Vec3 vi = state_.velocity[i];
    const double ai = state_.radius[i];
    for (const uint32_t* p = neighbours_.begin(i); p != neighbours_.end(i); ++p) {
      const uint32_t j = *p;
      if (j < i) continue;
      ++counters_.pair_checks;
      const Vec3 dr = box_.nearby_image(ri - state_.position[j]);  // all particles are at now_
      const double deadline = std::max(event_time_[i], event_time_[j]);
      const double tau = predict_collision_before(dr, vi - state_.velocity[j], ai + state_.radius[j], deadline);
      if (tau < event_time_[i]) event_time_[i] = tau, event_partner_[i] = j;
      if (tau < event_time_[j]) event_time_[j] = tau, event_partner_[j] = i;
    }
  }
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t partner = event_partner_[i];
    event_time_[i] = partner == no_event ? infinity : now_ + event_time_[i];
    if (partner < n) partner_count_[i] = collision_count_[partner];
  }
  queue_.rebuild();
}

// ---------------------------------------------------------------- events

void Simulation::execute_collision(uint32_t i, uint32_t j) {
  advance(i, now_);
  advance(j, now_);
  const Vec3 dr = separation(i, j);
  ContactPair pair{dr.normalized(),       state_.velocity[i], state_.velocity[j],
                   state_.spin[i],        state_.spin[j],     state_.mass[i],
                   state_.mass[j],        state_.radius[i],   state_.radius[j],
                   state_.inertia[i],     state_.inertia[j]};
  bool elastic = false;
  if (!last_collision_.empty()) {
    elastic = now_ - last_collision_[i] < options_.tc_time || now_ - last_collision_[j] < options_.tc_time;
    last_collision_[i] = last_collision_[j] = now_;
  }
  const Vec3 dp = collision_impulse(elastic ? elastic_limit() : options_.rule, pair);
  const PostCollision after = apply_impulse(pair, dp);
  state_.velocity[i] = after.velocity_i;
  state_.velocity[j] = after.velocity_j;
  if (rule_changes_spins_ && !elastic) {  // otherwise only rounding would change the spins
    state_.spin[i] = after.spin_i;
    state_.spin[j] = after.spin_j;
  }
  const auto kinetic_energy = [&](const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj) {
    return 0.5 * (pair.mass_i * vi.squaredNorm() + pair.mass_j * vj.squaredNorm() +
                  pair.inertia_i * wi.squaredNorm() + pair.inertia_j * wj.squaredNorm());
  };
  const double energy_before = kinetic_energy(pair.velocity_i, pair.velocity_j, pair.spin_i, pair.spin_j);
  const double energy_after =
      kinetic_energy(after.velocity_i, after.velocity_j, state_.spin[i], state_.spin[j]);
  counters_.energy_change += energy_after - energy_before;
  counters_.virial += dr.dot(dp);
  counters_.elastic_tc_collisions += elastic;
  ++counters_.collisions;
  ++collision_count_[i];
  ++collision_count_[j];
  predict(i);
  queue_.update(i);
  predict(j);
  queue_.update(j);
}

bool Simulation::execute_next_event_before(double t_limit) {
  const uint32_t i = queue_.top();
  const double t = event_time_[i];
  if (!(t < t_limit)) return false;
  now_ = t;
  const uint32_t partner = event_partner_[i];
  const uint32_t n = static_cast<uint32_t>(size());
  if (partner < n) {
    if (collision_count_[partner] == partner_count_[i]) {
      execute_collision(i, partner);
      return true;
    }
    ++counters_.stale_events;
    advance(i, now_);
    predict(i);
    queue_.update(i);
    return true;
  }
  advance(i, now_);
  rebuild_list(i);
  predict(i);
  queue_.update(i);
  return true;
}

void Simulation::translational_redraw() {
  // physics.md sec. 4: at t_k every velocity component is redrawn from N(0, kT/m_i).
  const uint64_t index = next_redraw_index_++;
  for (uint32_t i = 0; i < size(); ++i) {
    advance(i, now_);
    RandomStream rng(options_.seed, make_stream_id(RandomPurpose::translational_redraw, index), i);
    const double width = std::sqrt(options_.kT / state_.mass[i]);
    for (int k = 0; k < 3; ++k) state_.velocity[i][k] = width * rng.normal();
  }
  ++counters_.translational_redraws;
  horizon_ = static_cast<double>(next_redraw_index_) * options_.translational_redraw_interval;
  predict_all();
}

void Simulation::run_until(double t_end) { run_until(t_end, UINT64_MAX); }

bool Simulation::run_until(double t_end, uint64_t max_collisions) {
  if (!(t_end >= now_) || std::isnan(t_end))
    throw std::invalid_argument("run_until: target time " + std::to_string(t_end) +
                                " lies before the current time " + std::to_string(now_));
  const uint64_t limit = UINT64_MAX - counters_.collisions < max_collisions
                             ? UINT64_MAX
                             : counters_.collisions + max_collisions;
  for (;;) {
    const double stop = std::min(t_end, horizon_);
    while (counters_.collisions < limit && execute_next_event_before(stop)) {
    }
    if (counters_.collisions >= limit) return false;
    if (horizon_ > t_end) break;
    now_ = horizon_;
    translational_redraw();
  }
  now_ = t_end;
  return true;
}

void Simulation::run_collisions(uint64_t count) {
  const uint64_t target = counters_.collisions + count;
  // A system that has stopped colliding (e.g. cooled to rest) would otherwise loop forever.
  const uint64_t patience = 1000 * size() + 100000;
  uint64_t events_since_collision = 0, last = counters_.collisions;
  while (counters_.collisions < target) {
    if (!execute_next_event_before(horizon_)) {
      if (!std::isfinite(horizon_))
        throw std::runtime_error("run_collisions: no further event (all particles at rest?)");
      now_ = horizon_;
      translational_redraw();
    }
    if (counters_.collisions != last) {
      last = counters_.collisions, events_since_collision = 0;
    } else if (++events_since_collision > patience) {
      throw std::runtime_error("run_collisions: no collision in " + std::to_string(patience) +
                               " events; the system has stopped colliding (kinetic energy " +
                               std::to_string(translational_kinetic_energy()) + ")");
    }
  }
}

// ---------------------------------------------------------------- observation

Vec3 Simulation::position(uint32_t i) const {
  return box_.wrap(state_.position[i] + state_.velocity[i] * (now_ - state_.local_time[i]));
}

Vec3 Simulation::unwrapped_position(uint32_t i) const {
  const auto& img = state_.image[i];
  return state_.position[i] + state_.velocity[i] * (now_ - state_.local_time[i]) +
         box_.edge * Vec3(img[0], img[1], img[2]);
}

Vec3 Simulation::spin(uint32_t i) const {
  Quat q = state_.orientation[i];
  Vec3 w = state_.spin[i];
  if (spin_epoch_.empty()) return w;
  uint64_t epoch = spin_epoch_[i];
  advance_rotation(i, q, w, epoch, state_.local_time[i], now_);
  return w;
}

Quat Simulation::orientation(uint32_t i) const {
  Quat q = state_.orientation[i];
  Vec3 w = state_.spin[i];
  if (!spins_change_) {
    rotate_free(q, w, now_ - orientation_reference_);
    return q;
  }
  uint64_t epoch = spin_epoch_.empty() ? 0 : spin_epoch_[i];
  advance_rotation(i, q, w, epoch, state_.local_time[i], now_);
  return q;
}

ParticleState Simulation::snapshot() const {
  ParticleState s = state_;
  for (uint32_t i = 0; i < size(); ++i) {
    const Vec3 r = unwrapped_position(i);
    s.position[i] = box_.wrap(r);
    for (int k = 0; k < 3; ++k)
      s.image[i][k] = static_cast<int32_t>(std::llround((r[k] - s.position[i][k]) / box_.edge));
    s.spin[i] = spin(i);
    s.orientation[i] = orientation(i);
    s.local_time[i] = now_;
  }
  return s;
}

double Simulation::translational_kinetic_energy() const {
  double e = 0.0;
  for (uint32_t i = 0; i < size(); ++i) e += 0.5 * state_.mass[i] * state_.velocity[i].squaredNorm();
  return e;
}

double Simulation::rotational_kinetic_energy() const {
  double e = 0.0;
  for (uint32_t i = 0; i < size(); ++i) e += 0.5 * state_.inertia[i] * spin(i).squaredNorm();
  return e;
}

Vec3 Simulation::total_momentum() const {
  Vec3 p = Vec3::Zero();
  for (uint32_t i = 0; i < size(); ++i) p += state_.mass[i] * state_.velocity[i];
  return p;
}

double Simulation::min_separation_ratio() const {
  double ratio = infinity;
  for (uint32_t i = 0; i < size(); ++i) {
      cells_.for_each_neighbour(cells_.cell_of(i), [&](uint32_t j, const Vec3&) {
      if (j <= i) return;
      ratio = std::min(ratio, separation(i, j).norm() / (state_.radius[i] + state_.radius[j]));
    });
  }
  return ratio;
}

std::size_t Simulation::memory_bytes() const {
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  const ParticleState& s = state_;
  return bytes(s.position) + bytes(s.velocity) + bytes(s.local_time) + bytes(s.image) +
         bytes(s.radius) + bytes(s.mass) + bytes(s.inertia) + bytes(s.spin) +
         bytes(s.orientation) + cells_.memory_bytes() + bytes(list_centre_) +
         neighbours_.memory_bytes() + bytes(event_time_) +
         bytes(event_partner_) + bytes(partner_count_) + bytes(collision_count_) +
         bytes(last_collision_) + bytes(spin_epoch_) + queue_.memory_bytes() +
         sizeof(*this);
}

}  // namespace edbd
