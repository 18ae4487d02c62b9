#include "core/growth_compression.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/cell_list.hpp"
#include "core/contact_kernel.hpp"
#include "core/event_calendar.hpp"
#include "core/initial_state.hpp"
#include "core/neighbour_lists.hpp"
#include "core/prediction.hpp"

namespace edbd {

Vec3 growing_collision_impulse(const Vec3& n, const Vec3& v_i, const Vec3& v_j, double m_i, double m_j,
                               double sigma_rate) {
  const double u = (v_i - v_j).dot(n);
  const double u_after = sigma_rate + std::max(sigma_rate - u, 1e-6 * sigma_rate);
  const double mu = m_i * m_j / (m_i + m_j);
  return (mu * (u_after - u)) * n;
}

double growth_rate_for(const ParticleState& s, double kT, double rate_over_thermal) {
  if (s.size() == 0) throw std::invalid_argument("growth rate: no particles");
  std::size_t largest = 0;
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s.radius[i] > s.radius[largest]) largest = i;
  // d sigma_max / dt = 2 a_max g = rate_over_thermal sqrt(kT / m).
  return rate_over_thermal * std::sqrt(kT / s.mass[largest]) / (2.0 * s.radius[largest]);
}

namespace {

// The event loop of the growing spheres. Scheme as in Simulation (simulation.hpp): one pending
// event per particle (earliest collision or list exit) in the bucket calendar, stale collisions
// detected by the partners' collision counters, lazy free flight, near-neighbour lists around
// list centres that a particle never leaves by more than skin/2. With growth the list criterion
// is |c_i - c_j| < (a_i + a_j) s(T) + skin, s(t) = 1 + g t, for the end T of the current list
// epoch: an unlisted pair is then apart until T, when every list is rebuilt. Predictions never
// look past the horizon, the earlier of T and the end of the growth.
class GrowingSpheres {
 public:
  GrowingSpheres(const ParticleState& s, const Box& box, double t_stop, const GrowthCompressionOptions& o)
      : start_volume_(sphere_volume(s)),
        box_(box),
        options_(o),
        g_(o.growth_rate),
        t_stop_(t_stop),
        contact_end_(2.0 * s.max_radius() * (1.0 + o.growth_rate * t_stop)),
        skin_(choose_skin(box, contact_end_, o.neighbour_skin)),
        cells_(box_, contact_end_ + skin_, s.size()),
        neighbours_(s.size(), 16),
        calendar_(&event_time_) {
    const std::size_t n = s.size();
    kin_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      kin_[i] = {box_.wrap(s.position[i]), 0.0, s.velocity[i], s.radius[i]};
    mass_ = s.mass;
    id_.resize(n);
    for (uint32_t i = 0; i < n; ++i) id_[i] = i;
    list_centre_.resize(n);
    event_time_.assign(n, infinity);
    event_partner_.assign(n, no_event);
    partner_count_.assign(n, 0);
    collision_count_.assign(n, 0);
    rescale_every_ = std::max<uint64_t>(
        1, static_cast<uint64_t>(0.5 * o.rescale_collisions_per_particle * static_cast<double>(n)));
    max_collisions_ = static_cast<uint64_t>(
        std::min(0.5 * o.max_collisions_per_particle * static_cast<double>(n), 1.8e19));
    new_list_epoch();
  }

  // Grows until t_stop; then every particle is at t_stop.
  void run() {
    const uint32_t n = static_cast<uint32_t>(size());
    for (;;) {
      const uint32_t i = calendar_.top();
      if (i == EventCalendar::none || !(event_time_[i] < horizon_)) {
        now_ = horizon_;
        if (horizon_ == t_stop_) break;
        new_list_epoch();
        continue;
      }
      now_ = event_time_[i];
      const uint32_t partner = event_partner_[i];
      if (partner < n && collision_count_[partner] == partner_count_[i]) {
        execute_collision(i, partner);
        if (collisions_ - last_rescale_ >= rescale_every_) {
          rescale_velocities();
          predict_all();
        }
        if (collisions_ >= max_collisions_)
          throw std::invalid_argument(
              "compression jammed: " + std::to_string(collisions_) + " collisions (" +
              std::to_string(options_.max_collisions_per_particle) + " per particle) at phi = " +
              std::to_string(packing_fraction()) + "; lower the growth rate or the target");
        continue;
      }
      advance(i, now_);
      if (partner == n) rebuild_list(i);
      predict(i);
      calendar_.update(i);
    }
    for (uint32_t i = 0; i < n; ++i) advance(i, now_);
    rescale_velocities();
  }

  std::size_t size() const { return kin_.size(); }
  double scale(double t) const { return 1.0 + g_ * t; }
  double packing_fraction() const {
    const double s = scale(now_);
    return start_volume_ * s * s * s / box_.volume();
  }
  // Particle k of the internal (spatially sorted) order and its index in the given state.
  const Kinematics& particle(uint32_t k) const { return kin_[k]; }
  uint32_t id(uint32_t k) const { return id_[k]; }
  uint64_t collisions() const { return collisions_; }
  uint64_t rescales() const { return rescales_; }
  uint64_t list_epochs() const { return list_epochs_; }

 private:
  static constexpr uint32_t no_event = UINT32_MAX;

  // As the engine's skin (simulation.cpp), in final contact distances, narrowed where the box
  // is too small for the cell list of the list centres (4 cells of final contact + skin).
  static double choose_skin(const Box& box, double contact_end, double fraction) {
    if (!(fraction > 0.0) || !(fraction <= 1.0))
      throw std::invalid_argument("compression: neighbour skin must lie in (0, 1] contact distances");
    const double skin = std::min(fraction * contact_end, box.edge / 4.0 * (1.0 - 1e-9) - contact_end);
    if (!(skin > 0.02 * contact_end))
      throw std::invalid_argument("compression: box edge " + std::to_string(box.edge) +
                                  " too small for 4 final contact distances; use more particles");
    return skin;
  }

  void advance(uint32_t i, double t) {
    Kinematics& k = kin_[i];
    k.position += k.velocity * (t - k.local_time);
    k.local_time = t;
  }

  Vec3 position_now(uint32_t j) const {
    const Kinematics& k = kin_[j];
    return k.position + k.velocity * (now_ - k.local_time);
  }

  // Folds i (at now_) into the box and makes its position its list centre.
  void fold_and_centre(uint32_t i) {
    Vec3& r = kin_[i].position;
    for (int k = 0; k < 3; ++k) {
      if (r[k] >= box_.edge) r[k] -= box_.edge;
      if (r[k] < 0.0) r[k] += box_.edge;
      if (r[k] >= box_.edge) r[k] = 0.0;  // -ulp + L rounded up to L
    }
    list_centre_[i] = r;
  }

  template <class Accept, class F>
  void for_each_within_reach(uint32_t i, Accept accept, F&& f) const {
    const Vec3 ci = list_centre_[i];
    const double ai = kin_[i].radius;
    cells_.for_each_neighbour_cell(cells_.cell_at(ci), [&](int32_t first, const Vec3& shift) {
      for (int32_t j = first; j != CellList::empty; j = cells_.next(j)) {
        const Vec3 d = ci - (list_centre_[j] + shift);
        const double reach = (ai + kin_[j].radius) * list_scale_ + skin_;
        if (d.squaredNorm() < reach * reach && accept(static_cast<uint32_t>(j))) f(static_cast<uint32_t>(j));
      }
    });
  }

  void rebuild_list(uint32_t i) {
    const uint32_t from = cells_.cell_at(list_centre_[i]);  // the cell it was inserted into
    fold_and_centre(i);
    neighbours_.unlink_all(i);
    cells_.move(i, from, cells_.cell_at(list_centre_[i]));
    for_each_within_reach(i, [i](uint32_t j) { return j != i; }, [&](uint32_t j) { neighbours_.link(i, j); });
  }

  // Particles renumbered along a Z curve of the cells, so that neighbours share cache lines
  // and pages (random insertion leaves them in random order). Only the internal order changes;
  // every event is re-predicted after it, so the collision counters start again.
  void sort_spatially() {
    const uint32_t n = static_cast<uint32_t>(size());
    const std::vector<uint32_t> order = cells_.z_curve_order(n, [&](uint32_t i) { return cells_.cell_at(kin_[i].position); });
    std::vector<Kinematics> kin(n);
    std::vector<double> mass(n);
    std::vector<uint32_t> id(n);
    for (uint32_t k = 0; k < n; ++k) kin[k] = kin_[order[k]], mass[k] = mass_[order[k]], id[k] = id_[order[k]];
    kin_.swap(kin), mass_.swap(mass), id_.swap(id);
    std::fill(collision_count_.begin(), collision_count_.end(), 0u);
    cells_ = CellList(box_, contact_end_ + skin_, n);
    for (uint32_t i = 0; i < n; ++i) cells_.insert(i, cells_.cell_at(kin_[i].position));
  }

  // All particles to now_ and folded, renumbered in space, every list rebuilt for the next epoch
  // (the contact distance grows by at most a quarter skin in it), velocities rescaled, every
  // event re-predicted.
  void new_list_epoch() {
    const uint32_t n = static_cast<uint32_t>(size());
    const double epoch = 0.25 * skin_ / (2.0 * max_radius() * g_);
    horizon_ = std::min(t_stop_, now_ + epoch);
    if (!(horizon_ > now_)) horizon_ = t_stop_;
    list_scale_ = scale(horizon_);
    for (uint32_t i = 0; i < n; ++i) {
      advance(i, now_);
      fold_and_centre(i);
    }
    sort_spatially();
    for (uint32_t i = 0; i < n; ++i) list_centre_[i] = kin_[i].position;
    neighbours_.clear();
    for (uint32_t i = 0; i < n; ++i)
      for_each_within_reach(i, [i](uint32_t j) { return j > i; }, [&](uint32_t j) { neighbours_.link(i, j); });
    ++list_epochs_;
    rescale_velocities();
    predict_all();
  }

  double max_radius() const {
    double a = 0.0;
    for (const Kinematics& k : kin_) a = std::max(a, k.radius);
    return a;
  }

  // Translational kinetic energy to (3/2)(N - 1) kT (as assign_maxwell_boltzmann sets it).
  void rescale_velocities() {
    double energy = 0.0;
    for (uint32_t i = 0; i < size(); ++i) energy += 0.5 * mass_[i] * kin_[i].velocity.squaredNorm();
    last_rescale_ = collisions_;
    if (!(energy > 0.0)) return;
    const double lambda = std::sqrt(1.5 * static_cast<double>(size() - 1) * options_.kT / energy);
    for (uint32_t i = 0; i < size(); ++i) {
      advance(i, now_);
      kin_[i].velocity *= lambda;
    }
    ++rescales_;
  }

  // Time from now_ until i (at now_) is skin/2 from its centre (as Simulation::list_exit_time).
  double list_exit_time(uint32_t i) const {
    return edbd::list_exit_time(kin_[i].position - list_centre_[i], kin_[i].velocity, 0.5 * skin_, horizon_ - now_);
  }

  // Contact time of i (at now_, position ri) and j; infinity if not before `deadline`.
  double pair_time(uint32_t i, const Vec3& ri, uint32_t j, double deadline) const {
    const Kinematics& kj = kin_[j];
    const Vec3 dr = box_.nearby_image(ri - position_now(j));
    const double sum = kin_[i].radius + kj.radius;
    return predict_growing_collision_before(dr, kin_[i].velocity - kj.velocity, sum * scale(now_), sum * g_,
                                            deadline);
  }

  void predict(uint32_t i) {
    const uint32_t n = static_cast<uint32_t>(size());
    double best = list_exit_time(i);
    uint32_t partner = n;
    if (!(now_ + best < horizon_)) best = horizon_ - now_, partner = no_event;
    const Vec3 ri = kin_[i].position;
    for (const uint32_t* p = neighbours_.begin(i); p != neighbours_.end(i); ++p) {
      const double tau = pair_time(i, ri, *p, best);
      if (tau < best) best = tau, partner = *p;
    }
    event_partner_[i] = partner;
    event_time_[i] = partner == no_event ? infinity : now_ + best;
    if (partner < n) partner_count_[i] = collision_count_[partner];
  }

  void predict_all() {
    const uint32_t n = static_cast<uint32_t>(size());
    for (uint32_t i = 0; i < n; ++i) {
      advance(i, now_);
      event_time_[i] = list_exit_time(i);
      event_partner_[i] = n;
      if (!(now_ + event_time_[i] < horizon_)) event_time_[i] = horizon_ - now_, event_partner_[i] = no_event;
    }
    for (uint32_t i = 0; i < n; ++i) {
      const Vec3 ri = kin_[i].position;
      for (const uint32_t* p = neighbours_.begin(i); p != neighbours_.end(i); ++p) {
        const uint32_t j = *p;
        if (j < i) continue;
        const double tau = pair_time(i, ri, j, std::max(event_time_[i], event_time_[j]));
        if (tau < event_time_[i]) event_time_[i] = tau, event_partner_[i] = j;
        if (tau < event_time_[j]) event_time_[j] = tau, event_partner_[j] = i;
      }
    }
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t partner = event_partner_[i];
      event_time_[i] = partner == no_event ? infinity : now_ + event_time_[i];
      if (partner < n) partner_count_[i] = collision_count_[partner];
    }
    calendar_.rebuild();
  }

  void execute_collision(uint32_t i, uint32_t j) {
    advance(i, now_);
    advance(j, now_);
    const Vec3 dr = box_.nearby_image(kin_[i].position - kin_[j].position);
    const double sigma_rate = (kin_[i].radius + kin_[j].radius) * g_;
    const Vec3 dp = growing_collision_impulse(dr.normalized(), kin_[i].velocity, kin_[j].velocity,
                                              mass_[i], mass_[j], sigma_rate);
    kin_[i].velocity += dp / mass_[i];
    kin_[j].velocity -= dp / mass_[j];
    ++collisions_;
    ++collision_count_[i];
    ++collision_count_[j];
    predict(i);
    calendar_.update(i);
    predict(j);
    calendar_.update(j);
  }

  std::vector<Kinematics> kin_;  // radius = the start radius a_i; a_i(t) = a_i s(t)
  std::vector<double> mass_;
  std::vector<uint32_t> id_;     // index in the given state of each internal particle
  double start_volume_;          // sum of the spheres' volumes at the start radii
  Box box_;
  GrowthCompressionOptions options_;
  double g_, t_stop_, contact_end_, skin_;
  CellList cells_;
  std::vector<Vec3> list_centre_;
  NeighbourLists neighbours_;
  std::vector<double> event_time_;
  std::vector<uint32_t> event_partner_;  // partner id, N for a list exit, or no_event
  std::vector<uint32_t> partner_count_;
  std::vector<uint32_t> collision_count_;
  EventCalendar calendar_;
  double now_ = 0.0;
  double horizon_ = 0.0;     // end of the list epoch (or of the growth)
  double list_scale_ = 1.0;  // s(horizon_), the lists' growth allowance
  uint64_t collisions_ = 0, last_rescale_ = 0, rescale_every_ = 1, max_collisions_ = 0;
  uint64_t rescales_ = 0, list_epochs_ = 0;
};

// Smallest |r_ij| / (a_i + a_j) over the pairs of s in box (cell search over 2 a_max).
double min_separation_ratio(const ParticleState& s, const Box& box) {
  CellList cells(box, 2.0 * s.max_radius(), s.size());
  for (uint32_t i = 0; i < s.size(); ++i) cells.insert(i, cells.cell_at(s.position[i]));
  double ratio = infinity;
  for (uint32_t i = 0; i < s.size(); ++i)
    cells.for_each_neighbour(cells.cell_at(s.position[i]), [&](uint32_t j, const Vec3&) {
      if (j <= i) return;
      ratio = std::min(ratio, box.minimum_image(s.position[i] - s.position[j]).norm() / (s.radius[i] + s.radius[j]));
    });
  return ratio;
}

}  // namespace

GrowthCompressionResult compress_by_growth(ParticleState& s, const Box& box, double phi_target,
                                           const GrowthCompressionOptions& options) {
  s.check_consistent();
  if (s.size() < 2) throw std::invalid_argument("compression needs at least two particles");
  const double volume = sphere_volume(s);
  const double phi = volume / box.volume();
  if (!(phi_target > 0.0) || !(phi_target < 0.74))
    throw std::invalid_argument("target packing fraction must lie in (0, 0.74)");
  if (phi_target < phi) throw std::invalid_argument("compression target below the start packing fraction");
  if (!(options.growth_rate > 0.0) || !std::isfinite(options.growth_rate))
    throw std::invalid_argument("compression: growth rate must be positive");
  if (!(options.kT > 0.0) || !std::isfinite(options.kT)) throw std::invalid_argument("compression: kT must be positive");
  if (!(options.rescale_collisions_per_particle > 0.0) || !(options.max_collisions_per_particle > 0.0))
    throw std::invalid_argument("compression: collisions per rescale and collision limit must be positive");
  for (double t : s.local_time)
    if (t != s.local_time[0]) throw std::invalid_argument("compression: all particles must be at one time");
  const Box target = box_for_packing_fraction(volume, phi_target);
  GrowthCompressionResult result{target};
  if (phi_target > phi) {
    // Growth to a scale factor 1e-9 beyond L_start / L_target: mapped back onto the target box
    // with the original radii, every distance then exceeds its contact distance by ~1e-9.
    const double s_stop = box.edge / target.edge * (1.0 + 1e-9);
    const double t_stop = (s_stop - 1.0) / options.growth_rate;
    GrowingSpheres g(s, box, t_stop, options);
    g.run();
    const double shrink = target.edge / box.edge;
    for (uint32_t k = 0; k < s.size(); ++k) {
      const Kinematics& p = g.particle(k);
      s.position[g.id(k)] = target.wrap(box.wrap(p.position) * shrink);
      s.velocity[g.id(k)] = p.velocity;
    }
    result.collisions = g.collisions();
    result.rescales = g.rescales();
    result.list_epochs = g.list_epochs();
    result.growth_time = t_stop;
  } else {
    for (uint32_t i = 0; i < s.size(); ++i) s.position[i] = target.wrap(s.position[i] * (target.edge / box.edge));
  }
  for (uint32_t i = 0; i < s.size(); ++i) s.local_time[i] = 0.0, s.image[i] = {0, 0, 0};
  const double closest = min_separation_ratio(s, target);
  if (!(closest >= 1.0))
    throw std::logic_error("compression left overlapping spheres (closest pair at " +
                           std::to_string(closest) + " contact distances)");
  return result;
}

}  // namespace edbd
