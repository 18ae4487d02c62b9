// Exact ties of contact times in the bulk re-prediction (Simulation::predict_all): a particle's
// tied partners go in the order of its own list, so that it gets the event its own prediction
// (predict) gives for the same state, whatever the order the pairs are taken in:
//  - two tied collisions, in the unfiltered pass of a Newtonian start (pairs in list order) and in
//    the filtered pass after a Brownian redraw (pairs in the order of the second-level "gap
//    list", which puts the pairs of relisted particles last, so that it differs from list order);
//  - after a list rebuild, which lists partners in cell order: the first tied partner of the
//    particle's own list is a later id than the other (a tie-break by the pairs' order, the lower
//    id first, chose the other one until 2026-12-24);
//  - a collision tied with a list exit leaves the list exit.
// Tied times are bitwise equal by construction: mirror images (exact negations) at a Newtonian
// start, and touching approaching pairs (contact time 0 for any velocity) after a redraw, whose
// velocities the test cannot choose. The Brownian bath is so cold (kT = 1e-60, speeds ~ 1e-30)
// that no coordinate moves by a bit between redraws: touching pairs stay exactly in contact.
//
// The particle's own prediction is observed through the public API: a copy of the state in
// which every event is cleared and this particle's is a stale one due now, so that the resumed
// engine re-predicts it (predict) and executes what it finds.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/prediction.hpp"
#include "core/simulation.hpp"

using namespace edbd;

namespace {

constexpr double box_edge = 8.0;
constexpr double sigma = 1.0;  // contact distance, radius 0.5
constexpr uint32_t no_event = UINT32_MAX;

ParticleState at_rest(const std::vector<Vec3>& positions) {
  ParticleState s = ParticleState::uniform(positions.size(), 0.5 * sigma, 1.0, 0.4);
  s.position = positions;
  return s;
}

// i's list in a checkpoint.
std::vector<uint32_t> list_of(const EngineState& e, uint32_t i) {
  std::size_t offset = 0;
  for (uint32_t k = 0; k < i; ++k) offset += e.neighbour_count[k];
  return {e.neighbour_ids.begin() + offset, e.neighbour_ids.begin() + offset + e.neighbour_count[i]};
}

// Place of j in i's list.
std::size_t list_position(const EngineState& e, uint32_t i, uint32_t j) {
  const std::vector<uint32_t> list = list_of(e, i);
  return std::find(list.begin(), list.end(), j) - list.begin();
}

// Contact time of the pair (i, j) in a checkpoint whose particles are all at its time.
double contact_time(const EngineState& e, uint32_t i, uint32_t j) {
  const ParticleState& p = e.particles;
  return predict_collision(p.position[i] - p.position[j], p.velocity[i] - p.velocity[j], sigma);
}

// The pair (i, j) of a checkpoint closes in.
bool approaching(const EngineState& e, uint32_t i, uint32_t j) {
  const ParticleState& p = e.particles;
  return (p.position[i] - p.position[j]).dot(p.velocity[i] - p.velocity[j]) < 0.0;
}

// What i's own prediction (predict) gives in the state e: its collision partner, or size() for
// a list exit. Every other event is cleared and i's is made stale (its partner collided since),
// due at e.time; the resumed engine re-predicts i and executes events up to the first collision.
uint32_t own_prediction(EngineState e, uint32_t i, const SimulationOptions& options, double t_end) {
  const auto n = static_cast<uint32_t>(e.event_time.size());
  std::fill(e.event_time.begin(), e.event_time.end(), infinity);
  std::fill(e.event_partner.begin(), e.event_partner.end(), no_event);
  const uint32_t other = (i + 1) % n;
  e.event_time[i] = e.time, e.event_partner[i] = other, e.partner_count[i] = e.collision_count[other] + 1;
  Simulation sim = Simulation::resume(e, options);
  sim.run_until(t_end, 1);
  const EngineState after = sim.checkpoint();
  REQUIRE(after.counters.stale_events == e.counters.stale_events + 1);
  if (after.counters.list_rebuilds > e.counters.list_rebuilds) return n;  // the exit came first
  REQUIRE(after.collision_count[i] == e.collision_count[i] + 1);
  for (uint32_t j = 0; j < n; ++j)
    if (j != i && after.collision_count[j] != e.collision_count[j]) return j;
  FAIL("no partner of particle " << i << " collided");
  return n;
}

// The Brownian bath of the redraw tests: so cold that no coordinate >= 1 moves between redraws.
SimulationOptions cold_bath(uint64_t seed) {
  SimulationOptions o;
  o.kT = 1e-60;
  o.translational_redraw_interval = 1.0;
  o.seed = seed;
  return o;
}

// The velocities of n particles after each of the first `redraws` redraws (they depend on the
// seed, the redraw and the particle only), from particles far apart.
std::vector<std::vector<Vec3>> redrawn_velocities(uint32_t n, const SimulationOptions& options, int redraws) {
  std::vector<Vec3> spread;
  for (uint32_t i = 0; i < n; ++i) spread.emplace_back(1.0 + 2.0 * i, 1.0, 1.0);
  Simulation sim(at_rest(spread), Box(box_edge), options);
  std::vector<std::vector<Vec3>> v(redraws + 1);
  for (int k = 1; k <= redraws; ++k) {
    sim.run_until(k * options.translational_redraw_interval);
    REQUIRE(sim.counters().collisions == 0);
    for (uint32_t i = 0; i < n; ++i) v[k].push_back(sim.velocity(i));
  }
  return v;
}

// A unit axis vector s along which a touching partner q = p + sigma s of p recedes from p after
// redraw `recede` and approaches it after redraw `approach` (0: no condition), other than
// `taken`; zero if there is none. w_k = v_p - v_q after redraw k; they approach where s.w_k > 0.
Vec3 contact_direction(const std::vector<std::vector<Vec3>>& v, uint32_t p, uint32_t q, int recede, int approach,
                       const Vec3& taken) {
  for (int a = 0; a < 3; ++a) {
    const double closing = (v[approach][p] - v[approach][q])[a];
    const double opening = recede ? -(v[recede][p] - v[recede][q])[a] : closing;
    Vec3 s = Vec3::Zero();
    s[a] = closing > 0.0 ? 1.0 : -1.0;
    if (closing != 0.0 && opening * closing > 0.0 && s != taken) return s;
  }
  return Vec3::Zero();
}

// A list centre behind particle i (beyond its exit radius) along its velocity after a redraw:
// its list exit is then due at once (contact time 0).
Vec3 centre_behind(const Vec3& position, const Vec3& velocity, double skin) {
  int a = 0;
  for (int k = 1; k < 3; ++k)
    if (std::fabs(velocity[k]) > std::fabs(velocity[a])) a = k;
  Vec3 c = position;
  c[a] -= (velocity[a] > 0.0 ? 0.75 : -0.75) * skin;
  return c;
}

// In a redraw's state e: p touches a and b, both approaching (tied at contact time 0), and p's
// event, from the bulk pass and from its own prediction, is the collision with `expected`.
void check_touching_tie(const EngineState& e, uint32_t p, uint32_t a, uint32_t b, uint32_t expected,
                        const SimulationOptions& options) {
  REQUIRE(contact_time(e, p, a) == 0.0);
  REQUIRE(contact_time(e, p, b) == 0.0);
  REQUIRE(approaching(e, p, a));
  REQUIRE(approaching(e, p, b));
  CHECK(e.event_partner[p] == expected);
  CHECK(e.event_time[p] == e.time);
  CHECK(own_prediction(e, p, options, e.time + 0.5) == expected);
}

}  // namespace

TEST_CASE("tied contacts: a Newtonian start gives the partner first in its list", "[tied contacts]") {
  // Particle p at rest between mirror images j and k, 1.5 from it, closing at 0.5: both meet it
  // at exactly tau = (1.5^2 - 1) / (0.75 + 0.5) = 1. Every assignment of the ids 0, 1, 2 to
  // (p, j, k), so that the tied partners are both later than p, or one earlier.
  const SimulationOptions newtonian{};
  std::array<uint32_t, 3> ids{0, 1, 2};
  int cases = 0;
  do {
    const uint32_t p = ids[0], j = ids[1], k = ids[2];
    ParticleState s = at_rest(std::vector<Vec3>(3));
    s.position[p] = Vec3(4.0, 4.0, 4.0);
    s.position[j] = Vec3(2.5, 4.0, 4.0), s.velocity[j] = Vec3(0.5, 0.0, 0.0);
    s.position[k] = Vec3(5.5, 4.0, 4.0), s.velocity[k] = Vec3(-0.5, 0.0, 0.0);
    const Simulation sim(s, Box(box_edge), newtonian);
    const EngineState e = sim.checkpoint();
    INFO("p " << p << ", j " << j << ", k " << k);
    REQUIRE(contact_time(e, p, j) == 1.0);
    REQUIRE(contact_time(e, p, k) == 1.0);
    const uint32_t first = list_position(e, p, j) < list_position(e, p, k) ? j : k;
    CHECK(e.event_partner[p] == first);
    CHECK(e.event_time[p] == 1.0);
    CHECK(own_prediction(e, p, newtonian, 5.0) == first);
    ++cases;
  } while (std::next_permutation(ids.begin(), ids.end()));
  CHECK(cases == 6);
}

TEST_CASE("tied contacts: a Brownian redraw gives the partner first in its list, not first in the gap list",
          "[tied contacts]") {
  // p = 0 touches q1 = 1 and q2 = 2 (along axes, contact time 0 once they approach); x = 3 is a
  // listed neighbour of p that touches nobody. Resumed from the start with p's list in the order
  // (x, q2, q1) and the list centres of q1 and x behind them: redraw 1 builds the gap list (in list
  // order, the pairs receding), then q1 and x exit their lists at once, in id order. q1's exit
  // moves it to the end of p's list, x's exit moves the last entry (q1) into x's place: p's list
  // is (q1, q2, x). Their pairs go to the end of the gap list: at redraw 2 (the gap list still
  // valid, no particle having moved), when both pairs approach, the gap list has (p, q2) before
  // (p, q1), list order has (p, q1) first.
  uint64_t seed = 1;
  std::vector<std::vector<Vec3>> v;
  Vec3 s1, s2;
  for (;; ++seed) {  // the first seed whose draws allow this: both pairs recede, then approach
    REQUIRE(seed < 100);
    v = redrawn_velocities(4, cold_bath(seed), 2);
    s1 = contact_direction(v, 0, 1, 1, 2, Vec3::Zero());
    s2 = contact_direction(v, 0, 2, 1, 2, s1);
    if (s1 != Vec3::Zero() && s2 != Vec3::Zero()) break;
  }
  const SimulationOptions options = cold_bath(seed);
  const Vec3 p(4.0, 4.0, 4.0);
  const std::vector<Vec3> positions{p, p + sigma * s1, p + sigma * s2, p + Vec3(1.125, 1.125, 1.125)};
  EngineState start = Simulation(at_rest(positions), Box(box_edge), options).checkpoint();
  REQUIRE(start.neighbour_count[0] == 3);
  std::copy_n(std::vector<uint32_t>{3, 2, 1}.begin(), 3, start.neighbour_ids.begin());  // p's list first
  for (uint32_t i : {1u, 3u}) start.list_centre[i] = centre_behind(positions[i], v[1][i], start.skin);

  Simulation sim = Simulation::resume(start, options);
  sim.run_until(1.5);
  REQUIRE(sim.counters().list_rebuilds == 2);  // q1 and x, after the gap list was built
  REQUIRE(sim.counters().collisions == 0);
  sim.run_until(2.0);
  const EngineState e = sim.checkpoint();
  REQUIRE(e.particles.position == positions);  // exactly, so still touching
  REQUIRE(e.counters.list_rebuilds == 2);
  REQUIRE(list_of(e, 0) == std::vector<uint32_t>{1, 2, 3});
  check_touching_tie(e, 0, 1, 2, 1, options);
}

TEST_CASE("tied contacts: a Brownian redraw leaves a list exit tied with a collision", "[tied contacts]") {
  // q = 1 touches p = 0 and approaches it after redraw 1; its list centre lies behind it, so its
  // list exit is due at once too: exit and collision both at contact time 0.
  const SimulationOptions options = cold_bath(1);
  const std::vector<std::vector<Vec3>> v = redrawn_velocities(2, options, 1);
  const Vec3 s = contact_direction(v, 0, 1, 0, 1, Vec3::Zero());
  REQUIRE(s != Vec3::Zero());
  const Vec3 p(4.0, 4.0, 4.0);
  const std::vector<Vec3> positions{p, p + sigma * s};
  EngineState start = Simulation(at_rest(positions), Box(box_edge), options).checkpoint();
  start.list_centre[1] = centre_behind(positions[1], v[1][1], start.skin);

  Simulation sim = Simulation::resume(start, options);
  sim.run_until(1.0);
  const EngineState e = sim.checkpoint();
  REQUIRE(e.particles.position == positions);
  REQUIRE(contact_time(e, 0, 1) == 0.0);
  REQUIRE(approaching(e, 0, 1));
  CHECK(e.event_partner[1] == 2);  // the list exit
  CHECK(e.event_time[1] == 1.0);
  CHECK(e.event_partner[0] == 1);
  CHECK(own_prediction(e, 1, options, 1.5) == 2);
}

TEST_CASE("tied contacts: after a list rebuild, a Brownian redraw gives the partner first in its own list",
          "[tied contacts]") {
  // p = 1 touches q = 0 and r = 2 (contact time 0 once they approach); p's list centre lies behind
  // it: p exits at redraw 1 and its list is rebuilt in cell order; at redraw 2 both pairs
  // approach. The first seed whose draws give both pairs receding, then approaching, and a rebuilt
  // list with r before q.
  bool found = false;
  for (uint64_t seed = 1; seed < 100 && !found; ++seed) {
    const std::vector<std::vector<Vec3>> v = redrawn_velocities(3, cold_bath(seed), 2);
    const Vec3 s_q = contact_direction(v, 1, 0, 1, 2, Vec3::Zero());
    const Vec3 s_r = contact_direction(v, 1, 2, 1, 2, s_q);
    if (s_q == Vec3::Zero() || s_r == Vec3::Zero()) continue;
    const SimulationOptions options = cold_bath(seed);
    const Vec3 p(4.0, 4.0, 4.0);
    const std::vector<Vec3> positions{p + sigma * s_q, p, p + sigma * s_r};
    EngineState start = Simulation(at_rest(positions), Box(box_edge), options).checkpoint();
    start.list_centre[1] = centre_behind(positions[1], v[1][1], start.skin);
    Simulation sim = Simulation::resume(start, options);
    sim.run_until(1.5);
    REQUIRE(sim.counters().list_rebuilds == 1);
    REQUIRE(sim.counters().collisions == 0);
    sim.run_until(2.0);
    const EngineState e = sim.checkpoint();
    if (list_of(e, 1) != std::vector<uint32_t>{2, 0}) continue;
    found = true;
    INFO("seed " << seed);
    REQUIRE(e.particles.position == positions);
    check_touching_tie(e, 1, 0, 2, 2, options);
  }
  CHECK(found);
}
