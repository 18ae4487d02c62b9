#include "core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/prediction.hpp"
#include "core/random.hpp"
#include "core/random_batch.hpp"
#include "core/rotation.hpp"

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

// Inline entries of a neighbour list to start with (neighbour_lists.hpp: the stride widens to what
// the lists need; a dense liquid has about 12 neighbours).
constexpr uint32_t initial_list_stride = 12;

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
    : box_(box),
      options_(std::move(options)),
      skin_(choose_neighbour_skin(particles, box_, options_.neighbour_skin)),
      cells_(box_, max_contact_distance(particles) + skin_, particles.size()),
      calendar_(&event_time_) {
  particles.check_consistent();
  check_options(options_);
  const std::size_t n = particles.size();
  if (n < 2) throw std::invalid_argument("a simulation needs at least two particles");
  if (n >= no_event / 2) throw std::invalid_argument("too many particles");
  now_ = particles.local_time[0];
  for (double t : particles.local_time)
    if (t != now_) throw std::invalid_argument("all particles must start at the same time");
  take_particles(std::move(particles));
  neighbours_ = NeighbourLists(n, initial_list_stride);
  orientation_reference_ = now_;
  initialise_flags();
  list_centre_.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    kin_[i].position = box_.wrap(kin_[i].position);
    list_centre_[i] = {kin_[i].position};
    cells_.insert(i, centre_cell(i));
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
  initialise_redraws();
  predict_all();
}

void Simulation::initialise_redraws() {
  if (std::isfinite(options_.translational_redraw_interval) || !spin_epoch_.empty())
    redraw_normals_.assign(3 * size(), 0.0);
  if (spin_epoch_.empty()) return;
  bath_inertia_ = inertia_.per_particle();
  // Rotational redraws are executed for all particles at once at each k dt_r (bit for bit what
  // each particle's lazy advance would do); a particle lagging behind (possible only in a
  // checkpoint of an older version) catches up lazily at the first one.
  next_spin_redraw_ = *std::min_element(spin_epoch_.begin(), spin_epoch_.end()) + 1;
  spin_redraw_time_ = static_cast<double>(next_spin_redraw_) * options_.rotational_redraw_interval;
}

void Simulation::take_particles(ParticleState&& s) {
  const std::size_t n = s.size();
  kin_.resize(n);
  for (std::size_t i = 0; i < n; ++i) kin_[i] = {s.position[i], s.local_time[i], s.velocity[i], s.radius[i]};
  radius_ = ParticleProperty(std::move(s.radius));
  image_ = ImageCounters(s.image);
  mass_ = ParticleProperty(std::move(s.mass));
  inertia_ = ParticleProperty(std::move(s.inertia));
  spin_ = std::move(s.spin);
  orientation_ = std::move(s.orientation);
  s = ParticleState{};  // its copies are not needed any more: free them before the lists grow
}

ParticleState Simulation::lazy_state() const {
  ParticleState s;
  const std::size_t n = size();
  s.position.resize(n), s.velocity.resize(n), s.local_time.resize(n), s.radius.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.position[i] = kin_[i].position;
    s.velocity[i] = kin_[i].velocity;
    s.local_time[i] = kin_[i].local_time;
    s.radius[i] = kin_[i].radius;
  }
  s.image = image_.per_particle(), s.mass = mass_.per_particle(), s.inertia = inertia_.per_particle(), s.spin = spin_, s.orientation = orientation_;
  return s;
}

void Simulation::initialise_flags() {
  rule_changes_spins_ = changes_spins(options_.rule);
  spins_change_ = rule_changes_spins_ || std::isfinite(options_.rotational_redraw_interval);
}

EngineState Simulation::checkpoint() const {
  EngineState e;
  e.particles = lazy_state();
  e.box_edge = box_.edge;
  e.time = now_;
  e.horizon = horizon_;
  e.next_redraw_index = next_redraw_index_;
  e.orientation_reference = orientation_reference_;
  e.skin = skin_;
  e.list_centre.reserve(size());
  for (const ListCentre& c : list_centre_) e.list_centre.push_back(c.centre);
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
    : box_(e.box_edge),
      options_(std::move(options)),
      skin_(e.skin),
      cells_(box_, max_contact_distance(e.particles) + skin_, e.particles.size()),
      calendar_(&event_time_) {
  e.particles.check_consistent();
  check_options(options_);
  const std::size_t n = e.particles.size();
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
  take_particles(std::move(e.particles));
  neighbours_ = NeighbourLists(n, initial_list_stride);
  now_ = e.time;
  horizon_ = e.horizon;
  next_redraw_index_ = e.next_redraw_index;
  orientation_reference_ = e.orientation_reference;
  list_centre_.resize(n);
  std::size_t offset = 0;
  for (uint32_t i = 0; i < n; ++i) {
    if (!(kin_[i].local_time <= now_)) bad("a particle's local time lies after the current time");
    list_centre_[i] = {e.list_centre[i]};
    if (!(box_.wrap(list_centre_[i].centre) == list_centre_[i].centre)) bad("list centre outside the box");
    cells_.insert(i, centre_cell(i));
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
  initialise_redraws();
  calendar_.rebuild();
}

void Simulation::check_no_overlaps() const {
  for (uint32_t i = 0; i < size(); ++i)
    cells_.for_each_neighbour(centre_cell(i), [&](uint32_t j, const Vec3&) {
      if (j <= i) return;
      const Vec3 dr = separation(i, j);
      const double sigma = kin_[i].radius + kin_[j].radius;
      if (dr.norm() < sigma * (1.0 - 1e-9))  // touching pairs (rounding) are valid
        throw std::invalid_argument("overlapping particles " + std::to_string(i) + " and " +
                                    std::to_string(j) + ": distance " +
                                    std::to_string(dr.norm()) + " < contact distance " +
                                    std::to_string(sigma));
    });
}

// ---------------------------------------------------------------- free flight and rotation

void Simulation::advance_rotation(uint32_t i, Quat& q, Vec3& w, uint64_t& epoch, double from,
                                  double to) const {
  const double dt_r = options_.rotational_redraw_interval;
  if (std::isfinite(dt_r)) {
    // Lazy rotational redraws at k dt_r, k > epoch (physics.md sec. 4): w ~ N(0, kT/I).
    const double width = std::sqrt(options_.kT / inertia_[i]);
    for (double boundary = static_cast<double>(epoch + 1) * dt_r; boundary <= to;
         boundary = static_cast<double>(epoch + 1) * dt_r) {
      rotate_free(q, w, boundary - from);
      ++epoch;
      double z[3];
      normal_triple(options_.seed, make_stream_id(RandomPurpose::rotational_redraw, epoch), i, z);
      for (int k = 0; k < 3; ++k) w[k] = width * z[k];
      from = boundary;
    }
  }
  rotate_free(q, w, to - from);
}

void Simulation::advance(uint32_t i, double t) {
  Kinematics& k = kin_[i];
  const double from = k.local_time;
  if (t == from) return;
  k.position += k.velocity * (t - from);
  if (spins_change_) {
    uint64_t dummy = 0;
    uint64_t& epoch = spin_epoch_.empty() ? dummy : spin_epoch_[i];
    advance_rotation(i, orientation_[i], spin_[i], epoch, from, t);
  }
  k.local_time = t;
}

// ---------------------------------------------------------------- neighbour lists

Vec3 Simulation::separation(uint32_t i, uint32_t j) const {
  // Positions stay within skin/2 of folded centres and listed pairs are far closer than L/2.
  const Kinematics &a = kin_[i], &b = kin_[j];
  return box_.nearby_image(a.position + a.velocity * (now_ - a.local_time) -
                           (b.position + b.velocity * (now_ - b.local_time)));
}

template <class Accept, class F>
void Simulation::for_each_centre_within_reach(uint32_t i, Accept accept, F&& f) {
  // The list criterion |c_i - (c_j + shift)| < a_i + a_j + skin over the particles of the 27
  // cells around c_i's cell, in the cell list's order; the accepted ids are collected without a
  // branch on the outcome (it is random: a branch would mispredict), then handed to f in order.
  const Vec3 ci = list_centre_[i].centre;
  const double ai = radius_[i];
  uint32_t m = 0;
  cells_.for_each_neighbour_cell(centre_cell(i), [&](int32_t first, const Vec3& shift) {
    for (int32_t j = first; j != CellList::empty; j = cells_.next(j)) {
      const Vec3& cj = list_centre_[j].centre;
      const double dx = ci.x() - (cj.x() + shift.x()), dy = ci.y() - (cj.y() + shift.y()),
                   dz = ci.z() - (cj.z() + shift.z());
      const double reach = (ai + radius_[j]) + skin_;
      if (m == within_reach_.size()) within_reach_.resize(2 * std::size_t{m} + 64);
      within_reach_[m] = static_cast<uint32_t>(j);
      m += static_cast<uint32_t>(((dx * dx + dy * dy) + dz * dz < reach * reach) & accept(static_cast<uint32_t>(j)));
    }
  });
  for (uint32_t k = 0; k < m; ++k) f(within_reach_[k]);
}

void Simulation::build_all_lists() {
  for (uint32_t i = 0; i < size(); ++i)
    for_each_centre_within_reach(i, [i](uint32_t j) { return j > i; },
                                 [&](uint32_t j) { neighbours_.link(i, j); });
}

void Simulation::rebuild_list(uint32_t i) {
  // i is at now_; fold it into the box (its centre must be folded for the cell list).
  Vec3& r = kin_[i].position;
  for (int k = 0; k < 3; ++k) {
    if (r[k] >= box_.edge) r[k] -= box_.edge, image_.cross(i, k, +1);
    if (r[k] < 0.0) r[k] += box_.edge, image_.cross(i, k, -1);
    if (r[k] >= box_.edge) r[k] = 0.0, image_.cross(i, k, +1);  // -ulp + L rounded up to L
  }
  cells_.move(i, centre_cell(i), cells_.cell_at(r));
  list_centre_[i].centre = r;
  neighbours_.unlink_all(i);
  gap_.mark_relisted(i);
  for_each_centre_within_reach(i, [i](uint32_t j) { return j != i; }, [&](uint32_t j) {
    __builtin_prefetch(&kin_[j]);  // for predict(i), next
    neighbours_.link(i, j);
  });
  ++counters_.list_rebuilds;
}

// ---------------------------------------------------------------- prediction

double Simulation::list_exit_time(uint32_t i) const {
  return edbd::list_exit_time(kin_[i].position - list_centre_[i].centre, kin_[i].velocity, 0.5 * skin_, horizon_ - now_);
}

void Simulation::prefetch_neighbours(uint32_t i) const {
  for (const uint32_t* j = neighbours_.begin(i); j != neighbours_.end(i); ++j) __builtin_prefetch(&kin_[*j]);
}

void Simulation::predict(uint32_t i) {
  ++counters_.predictions;
  const uint32_t n = static_cast<uint32_t>(size());
  double best = list_exit_time(i);  // relative to now_
  uint32_t partner = n;
  if (!(now_ + best < horizon_)) best = horizon_ - now_, partner = no_event;
  const ContactProbe probe{kin_[i].position, kin_[i].velocity, kin_[i].radius, now_, box_.edge};
  const uint32_t* ids = neighbours_.begin(i);
  const uint32_t count = neighbours_.count(i);
  const EarliestContact first = contact_kernels().earliest_after_free_flight(kin_.data(), ids, count, probe, best);
  if (first.index < count) best = first.tau, partner = ids[first.index];
  counters_.pair_checks += count;
  event_partner_[i] = partner;
  event_time_[i] = partner == no_event ? infinity : now_ + best;
  if (partner < n) partner_count_[i] = collision_count_[partner];
}

void Simulation::predict_all() {
  // Bulk re-prediction with every particle at now_: each listed pair is predicted once and
  // updates both partners (half the work of N separate predict() calls).
  const uint32_t n = static_cast<uint32_t>(size());
  // The pre-filter's records (contact_kernel.hpp) for the deadline horizon_ - now_ >= latest (a
  // list exit t with fl(now_ + t) < horizon_ has t < horizon_ - now_), and its second-level list,
  // valid while every particle is within its budget. Only with a translational bath: without one
  // this runs once, and a scratch array of records stayed resident (+16 B a particle at N = 1e6,
  // c_scaling_1e6), so every later pair is kept instead.
  const bool filtered = std::isfinite(options_.translational_redraw_interval);
  const double deadline = horizon_ - now_;
  if (filtered) near_.resize(n);
  for (uint32_t i = 0; i < n; ++i) advance(i, now_);
  // Event times relative to now_ until the end; latest: no contact at or after it can become an event.
  const bool gap_built = filtered && gap_.built;
  const RedrawOutcome step = contact_kernels().redraw_records(
      {kin_.data(), list_centre_.data(), gap_built ? gap_.reference.data() : nullptr,
       gap_built ? gap_.budget.data() : nullptr, now_, horizon_, 0.5 * skin_, box_.edge, n, no_event},
      n, filtered ? near_.data() : nullptr, event_time_.data(), event_partner_.data());
  const double latest = step.latest;
  const bool gap_valid = step.within_budget;
  counters_.predictions += n;
  counters_.pair_checks += neighbours_.pairs();
  // The pairs (i, j > i) of the lists, or those of the second-level list that the pre-filter keeps
  // (it drops only pairs that cannot touch before `latest`), buffered, then their contacts before
  // `latest` (about the horizon): the contacts of all pairs, bit for bit. Tied partners go in
  // the order of i's own list, as predict(i) takes them (a list exit keeps a tie), whatever the
  // order of the pairs here: every particle gets the event its own prediction would give.
  const auto take = [&](uint32_t i, uint32_t j, double t) {
    const uint32_t p = event_partner_[i];
    if (t < event_time_[i] || (t == event_time_[i] && p < n && p != j && list_position(i, j) < list_position(i, p)))
      event_time_[i] = t, event_partner_[i] = j;
  };
  const ContactKernels& kernels = contact_kernels();
  constexpr uint32_t buffer = 8 * contact_batch;
  uint32_t first[buffer + 8], second[buffer + 8], m = 0;
  double tau[buffer + 3];
  const auto flush = [&] {
    kernels.pair_times_at_now(kin_.data(), first, second, m, box_.edge, tau);
    for (uint32_t k = 0; k < m; ++k)
      if (tau[k] < latest) take(first[k], second[k], tau[k]), take(second[k], first[k], tau[k]);
    m = 0;
  };
  if (filtered) {
    if (gap_valid)
      relist_gap_pairs();
    else
      build_gap_list(deadline);
    const auto edge = static_cast<float>(box_.edge);
    for (std::size_t k = 0; k < gap_.first.size(); k += buffer) {
      const auto count = static_cast<uint32_t>(std::min<std::size_t>(gap_.first.size() - k, buffer));
      m = kernels.near_pairs(near_.data(), gap_.first.data() + k, gap_.second.data() + k, count, edge, first, second);
      flush();
    }
  } else {
    for (uint32_t i = 0; i < n; ++i)
      for (const uint32_t* j = neighbours_.begin(i); j != neighbours_.end(i); ++j)
        if (*j > i && (first[m] = i, second[m] = *j, ++m == buffer)) flush();
    flush();
  }
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t partner = event_partner_[i];
    event_time_[i] = partner == no_event ? infinity : now_ + event_time_[i];
    if (partner < n) partner_count_[i] = collision_count_[partner];
  }
  calendar_.rebuild();
}

uint32_t Simulation::list_position(uint32_t i, uint32_t j) const {
  return static_cast<uint32_t>(std::find(neighbours_.begin(i), neighbours_.end(i), j) - neighbours_.begin(i));
}

void Simulation::build_gap_list(double deadline) {
  // Wide records with the slack h (contact_kernel.hpp): the list stays valid while a particle
  // moves by less than about h; h = skin / 8 balances the list's length (~45 % of the listed
  // pairs in the thesis system) against rebuilds (every ~6 redraws there).
  const uint32_t n = static_cast<uint32_t>(size());
  const double slack = 0.125 * skin_;
  gap_.wide.resize(n), gap_.reference.resize(n), gap_.budget.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    const double swept = swept_length(kin_[i], deadline) + slack;
    gap_.wide[i] = near_record(kin_[i], swept, deadline, box_.edge);
    gap_.budget[i] = gap_.wide[i].reach < std::numeric_limits<float>::infinity() ? swept : infinity;
    gap_.reference[i] = kin_[i].position;
  }
  gap_.first.resize(neighbours_.pairs() + contact_batch + 8), gap_.second.resize(gap_.first.size());
  std::size_t m = 0;
  const auto edge = static_cast<float>(box_.edge);
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t k = 0; k < neighbours_.count(i); k += contact_batch)
      m += contact_kernels()
               .near_candidates(gap_.wide.data(), neighbours_.begin(i) + k, std::min(neighbours_.count(i) - k, contact_batch),
                                i, edge, gap_.first.data() + m, gap_.second.data() + m)
               .kept;
  gap_.first.resize(m), gap_.second.resize(m);
  for (uint32_t i : gap_.relisted_ids) gap_.relisted[i] = 0;
  gap_.relisted.resize(n);
  gap_.relisted_ids.clear();
  gap_.built = true;
}

void Simulation::relist_gap_pairs() {
  // The pairs of a relisted particle: those of its list now that the wide records of the build keep
  // (as (i, j > i), the orientation of all pairs' predictions).
  if (gap_.relisted_ids.empty()) return;
  std::size_t m = 0;
  for (std::size_t k = 0; k < gap_.first.size(); ++k)
    if (!gap_.relisted[gap_.first[k]] && !gap_.relisted[gap_.second[k]])
      gap_.first[m] = gap_.first[k], gap_.second[m] = gap_.second[k], ++m;
  std::vector<uint32_t>& first = gap_.candidate_first;  // scratch: no allocation once grown
  std::vector<uint32_t>& second = gap_.candidate_second;
  first.clear(), second.clear();
  for (uint32_t i : gap_.relisted_ids)
    for (const uint32_t* j = neighbours_.begin(i); j != neighbours_.end(i); ++j)
      if (!gap_.relisted[*j] || *j > i) first.push_back(std::min(i, *j)), second.push_back(std::max(i, *j));
  gap_.first.resize(m + first.size() + 8), gap_.second.resize(gap_.first.size());
  m += contact_kernels().near_pairs(gap_.wide.data(), first.data(), second.data(), static_cast<uint32_t>(first.size()),
                                    static_cast<float>(box_.edge), gap_.first.data() + m, gap_.second.data() + m);
  gap_.first.resize(m), gap_.second.resize(m);
  for (uint32_t i : gap_.relisted_ids) gap_.relisted[i] = 0;
  gap_.relisted_ids.clear();
}

// ---------------------------------------------------------------- events

void Simulation::execute_collision(uint32_t i, uint32_t j) {
  prefetch_neighbours(i);
  prefetch_neighbours(j);
  advance(i, now_);
  advance(j, now_);
  const Vec3 dr = separation(i, j);
  ContactPair pair{dr.normalized(), kin_[i].velocity, kin_[j].velocity, spin_[i],    spin_[j],
                   mass_[i],         mass_[j],         kin_[i].radius,   kin_[j].radius,
                   inertia_[i],      inertia_[j]};
  bool elastic = false;
  if (!last_collision_.empty()) {
    elastic = now_ - last_collision_[i] < options_.tc_time || now_ - last_collision_[j] < options_.tc_time;
    last_collision_[i] = last_collision_[j] = now_;
  }
  const Vec3 dp = collision_impulse(elastic ? elastic_limit() : options_.rule, pair);
  const PostCollision after = apply_impulse(pair, dp);
  kin_[i].velocity = after.velocity_i;
  kin_[j].velocity = after.velocity_j;
  if (rule_changes_spins_ && !elastic) {  // otherwise only rounding would change the spins
    spin_[i] = after.spin_i;
    spin_[j] = after.spin_j;
  }
  const auto kinetic_energy = [&](const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj) {
    return 0.5 * (pair.mass_i * vi.squaredNorm() + pair.mass_j * vj.squaredNorm() +
                  pair.inertia_i * wi.squaredNorm() + pair.inertia_j * wj.squaredNorm());
  };
  const double energy_before = kinetic_energy(pair.velocity_i, pair.velocity_j, pair.spin_i, pair.spin_j);
  const double energy_after =
      kinetic_energy(after.velocity_i, after.velocity_j, spin_[i], spin_[j]);
  counters_.energy_change += energy_after - energy_before;
  counters_.virial += dr.dot(dp);
  counters_.elastic_tc_collisions += elastic;
  ++counters_.collisions;
  ++collision_count_[i];
  ++collision_count_[j];
  // Both are re-predicted before either is filed again: the misses of filing i overlap predict(j).
  calendar_.withdraw(i);
  calendar_.withdraw(j);
  predict(i);
  calendar_.prefetch(i);
  predict(j);
  calendar_.prefetch(j);
  calendar_.file(i);
  calendar_.file(j);
}

bool Simulation::execute_next_event_before(double t_limit) {
  // What the staleness test reads, started a bucket ahead (random misses otherwise).
  const uint32_t i = calendar_.top([this](uint32_t k) {
    __builtin_prefetch(&event_partner_[k]);
    __builtin_prefetch(&partner_count_[k]);
  });
  if (i == EventCalendar::none) return false;
  const double t = event_time_[i];
  if (!(t < t_limit)) return false;
  now_ = t;
  neighbours_.prefetch(i);
  const uint32_t partner = event_partner_[i];
  const uint32_t n = static_cast<uint32_t>(size());
  if (partner < n) {
    neighbours_.prefetch(partner);
    __builtin_prefetch(&kin_[partner]);
    calendar_.prefetch(partner);
    if (collision_count_[partner] == partner_count_[i]) {
      execute_collision(i, partner);
      return true;
    }
    ++counters_.stale_events;
    advance(i, now_);
    predict(i);
    calendar_.update(i);
    return true;
  }
  advance(i, now_);
  rebuild_list(i);
  predict(i);
  calendar_.update(i);
  return true;
}

void Simulation::translational_redraw() {
  // physics.md sec. 4: at t_k every velocity component is redrawn from N(0, kT/m_i).
  const uint64_t index = next_redraw_index_++;
  const auto n = static_cast<uint32_t>(size());
  if (spins_change_) {  // free flight and rotation in vector lanes (no rotational redraw is due)
    const bool bath = !spin_epoch_.empty();
    sweep_free_motion({kin_.data(), orientation_.data(), spin_.data(), bath ? spin_epoch_.data() : nullptr,
                       nullptr, nullptr, options_.kT, now_, next_spin_redraw_ - 1},
                      n);
  }
  for (uint32_t i = 0; i < n; ++i) advance(i, now_);  // the rest (positions only, or lagging)
  redraw_normals_.resize(3 * std::size_t{n});
  normal_triples(options_.seed, make_stream_id(RandomPurpose::translational_redraw, index), 0, n,
                 redraw_normals_.data());
  const bool equal_masses = mass_.shared();
  const double equal_width = std::sqrt(options_.kT / mass_[0]);  // one square root for equal masses
  for (uint32_t i = 0; i < n; ++i) {
    const double width = equal_masses ? equal_width : std::sqrt(options_.kT / mass_[i]);
    for (int k = 0; k < 3; ++k) kin_[i].velocity[k] = width * redraw_normals_[3 * i + k];
  }
  ++counters_.translational_redraws;
  horizon_ = static_cast<double>(next_redraw_index_) * options_.translational_redraw_interval;
  predict_all();
}

void Simulation::rotational_redraw() {
  // physics.md sec. 4: at t = k dt_r every spin component is redrawn from N(0, kT/I_i); every
  // particle is brought to t (the lazy advance() would apply the same redraw when it first
  // passes t; done here for all at once, in vector lanes).
  const uint64_t index = next_spin_redraw_++;
  const auto n = static_cast<uint32_t>(size());
  normal_triples(options_.seed, make_stream_id(RandomPurpose::rotational_redraw, index), 0, n,
                 redraw_normals_.data());
  sweep_spin_redraw({kin_.data(), orientation_.data(), spin_.data(), spin_epoch_.data(),
                     bath_inertia_.data(), redraw_normals_.data(), options_.kT, now_, index},
                    n);
  for (uint32_t i = 0; i < n; ++i)
    if (spin_epoch_[i] < index) advance(i, now_);  // lagging (see initialise_redraws)
  spin_redraw_time_ = static_cast<double>(next_spin_redraw_) * options_.rotational_redraw_interval;
}

bool Simulation::execute_redraw_until(double t_limit) {
  const double t = std::min(spin_redraw_time_, horizon_);
  if (!(t <= t_limit)) return false;
  now_ = t;
  if (spin_redraw_time_ <= horizon_)
    rotational_redraw();  // first where both fall together (they are independent)
  else
    translational_redraw();
  return true;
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
    const double stop = std::min({t_end, horizon_, spin_redraw_time_});
    while (counters_.collisions < limit && execute_next_event_before(stop)) {
    }
    if (counters_.collisions >= limit) return false;
    if (!execute_redraw_until(t_end)) break;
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
    if (!execute_next_event_before(std::min(horizon_, spin_redraw_time_)) &&
        !execute_redraw_until(infinity))
      throw std::runtime_error("run_collisions: no further event (all particles at rest?)");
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
  const Kinematics& k = kin_[i];
  return box_.wrap(k.position + k.velocity * (now_ - k.local_time));
}

Vec3 Simulation::unwrapped_position(uint32_t i) const {
  const ImageCounters::Image img = image_[i];
  const Kinematics& k = kin_[i];
  return k.position + k.velocity * (now_ - k.local_time) +
         box_.edge * Vec3(img[0], img[1], img[2]);
}

Vec3 Simulation::spin(uint32_t i) const {
  Quat q = orientation_[i];
  Vec3 w = spin_[i];
  if (spin_epoch_.empty()) return w;
  uint64_t epoch = spin_epoch_[i];
  advance_rotation(i, q, w, epoch, kin_[i].local_time, now_);
  return w;
}

Quat Simulation::orientation(uint32_t i) const {
  Quat q = orientation_[i];
  Vec3 w = spin_[i];
  if (!spins_change_) {
    rotate_free(q, w, now_ - orientation_reference_);
    return q;
  }
  uint64_t epoch = spin_epoch_.empty() ? 0 : spin_epoch_[i];
  advance_rotation(i, q, w, epoch, kin_[i].local_time, now_);
  return q;
}

ParticleState Simulation::snapshot() const {
  ParticleState s = lazy_state();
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
  for (uint32_t i = 0; i < size(); ++i) e += 0.5 * mass_[i] * kin_[i].velocity.squaredNorm();
  return e;
}

double Simulation::rotational_kinetic_energy() const {
  double e = 0.0;
  for (uint32_t i = 0; i < size(); ++i) e += 0.5 * inertia_[i] * spin(i).squaredNorm();
  return e;
}

Vec3 Simulation::total_momentum() const {
  Vec3 p = Vec3::Zero();
  for (uint32_t i = 0; i < size(); ++i) p += mass_[i] * kin_[i].velocity;
  return p;
}

double Simulation::min_separation_ratio() const {
  double ratio = infinity;
  for (uint32_t i = 0; i < size(); ++i) {
      cells_.for_each_neighbour(centre_cell(i), [&](uint32_t j, const Vec3&) {
      if (j <= i) return;
      ratio = std::min(ratio, separation(i, j).norm() / (kin_[i].radius + kin_[j].radius));
    });
  }
  return ratio;
}

std::size_t Simulation::memory_bytes() const {
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(redraw_normals_) + bytes(kin_) + image_.memory_bytes() + mass_.memory_bytes() + inertia_.memory_bytes() +
         bytes(bath_inertia_) + bytes(spin_) +
         bytes(orientation_) + cells_.memory_bytes() + bytes(list_centre_) + radius_.memory_bytes() + bytes(within_reach_) +
         neighbours_.memory_bytes() + bytes(event_time_) + bytes(event_partner_) +
         bytes(partner_count_) + bytes(collision_count_) + bytes(last_collision_) +
         bytes(spin_epoch_) + bytes(near_) + gap_.memory_bytes() + calendar_.memory_bytes() + sizeof(*this);
}

}  // namespace edbd
