// Tests of the event calendar (src/core/event_queue.hpp) against an ordered reference, and of
// event invalidation inside the engine (src/core/simulation.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "core/event_queue.hpp"
#include "core/initial_state.hpp"
#include "core/particles.hpp"
#include "core/random.hpp"
#include "core/simulation.hpp"

using namespace edbd;

namespace {

// Random key: mostly few distinct values (many exact ties), some continuous, some infinity.
double random_key(RandomStream& rng) {
  const double u = rng.uniform();
  if (u < 0.15) return infinity;
  if (u < 0.6) return static_cast<double>(static_cast<int>(8 * rng.uniform()));  // 0..7, ties
  return 100.0 * rng.uniform() - 10.0;
}

// Runs `operations` random updates on a queue of n keys and compares the top after each one
// with the (time, id) minimum of a std::set. Checks valid() every `check_every` operations.
void stress(uint32_t n, int operations, int check_every, uint64_t seed) {
  RandomStream rng(seed, make_stream_id(RandomPurpose::general, 7), n);
  std::vector<double> times(n);
  for (auto& t : times) t = random_key(rng);
  EventQueue queue(&times);
  queue.rebuild();
  std::set<std::pair<double, uint32_t>> reference;
  for (uint32_t i = 0; i < n; ++i) reference.insert({times[i], i});
  REQUIRE(queue.valid());
  REQUIRE(queue.size() == n);
  int mismatches = 0, invalid = 0;
  for (int op = 0; op < operations; ++op) {
    const double u = rng.uniform();
    if (u < 0.002) {
      // Bulk change of every key followed by a rebuild (what a Brownian redraw does).
      reference.clear();
      for (uint32_t i = 0; i < n; ++i) times[i] = random_key(rng), reference.insert({times[i], i});
      queue.rebuild();
    } else {
      // The engine mostly updates the particle at the top (just executed) or a partner.
      const uint32_t i = u < 0.4 ? queue.top() : static_cast<uint32_t>(n * rng.uniform()) % n;
      reference.erase({times[i], i});
      const double v = rng.uniform();
      if (v < 0.3 && std::isfinite(times[i]))
        times[i] += 5.0 * rng.uniform();      // later (the usual case after an event)
      else if (v < 0.35)
        times[i] = times[queue.top()];         // exact tie with the current minimum
      else
        times[i] = random_key(rng);
      reference.insert({times[i], i});
      queue.update(i);
    }
    if (queue.top() != reference.begin()->second) ++mismatches;
    if (op % check_every == 0 && !queue.valid()) ++invalid;
  }
  CHECK(mismatches == 0);
  CHECK(invalid == 0);
  CHECK(queue.valid());
  CHECK(queue.size() == n);  // fixed memory: one slot per particle, never grows
}

}  // namespace

TEST_CASE("event queue: randomized updates match an ordered reference", "[event queue]") {
  SECTION("one key") { stress(1, 20000, 1, 1); }
  SECTION("two keys") { stress(2, 50000, 1, 2); }
  SECTION("small heap, validity checked after every operation") { stress(61, 200000, 1, 3); }
  SECTION("large heap") { stress(5000, 300000, 97, 4); }
}

TEST_CASE("event queue: all-infinite keys are ordered by particle id", "[event queue]") {
  std::vector<double> times(33, infinity);
  EventQueue queue(&times);
  queue.rebuild();
  CHECK(queue.top() == 0);
  times[0] = 3.0, queue.update(0);
  CHECK(queue.top() == 0);
  times[0] = infinity, queue.update(0);
  times[17] = infinity, queue.update(17);
  CHECK(queue.top() == 0);
  times[5] = 2.0, queue.update(5);
  times[4] = 2.0, queue.update(4);
  CHECK(queue.top() == 4);  // tie at 2.0 broken by the smaller id
  CHECK(queue.valid());
}

TEST_CASE("engine: event invalidation in a dense system keeps the state valid", "[engine]") {
  // N = 108 at phi = 0.5, radius 0.7, mass 2.3, kT = 0.6: most predictions are invalidated
  // by third-party collisions before they come due.
  const double a = 0.7, m = 2.3, kT = 0.6;
  ParticleState s = ParticleState::uniform(108, a, m, 0.4);
  const Box box = place_on_fcc_lattice(s, 0.5, 31);
  assign_maxwell_boltzmann(s, kT, 32);
  SimulationOptions options;
  options.kT = kT;
  Simulation sim(std::move(s), box, options);
  const std::size_t memory = sim.memory_bytes();
  double worst = infinity;
  std::size_t memory_max = memory;
  // 100 samples right after a collision (a pair is in contact) and 100 at times between events.
  for (int k = 0; k < 100; ++k) {
    sim.run_collisions(1000);
    worst = std::min(worst, sim.min_separation_ratio());
    sim.run_until(sim.time() + 0.013 * a * std::sqrt(m / kT));
    worst = std::min(worst, sim.min_separation_ratio());
    memory_max = std::max(memory_max, sim.memory_bytes());
  }
  const auto& c = sim.counters();
  INFO("collisions " << c.collisions << ", stale events " << c.stale_events
                     << ", min separation ratio " << worst << ", memory " << memory << " -> "
                     << memory_max << " bytes");
  CHECK(c.collisions >= 100000);
  CHECK(c.stale_events > 0);
  CHECK(worst >= 1.0 - 1e-10);
  // Only the neighbour lists grow, as the liquid's lists lengthen (a wider stride, spilled lists).
  CHECK(memory_max <= memory + memory / 20);
}
