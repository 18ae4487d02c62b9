// Tests of the engine's bucket calendar (src/core/event_calendar.hpp) against an ordered
// reference: the top is always the exact (time, id) minimum of the finite keys, whatever the
// key distribution (ties, infinities, keys before the origin, keys spread over 300 decades).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "core/event_calendar.hpp"
#include "core/random.hpp"
#include "core/vec.hpp"

using namespace edbd;

namespace {

using Reference = std::set<std::pair<double, uint32_t>>;

uint32_t reference_top(const Reference& r) { return r.empty() ? EventCalendar::none : r.begin()->second; }

// The finite keys in (time, id) order.
Reference ordered(const std::vector<double>& times) {
  Reference r;
  for (uint32_t i = 0; i < times.size(); ++i)
    if (times[i] < infinity) r.insert({times[i], i});
  return r;
}

// Keys like the engine's (mostly a little after the present minimum, some exact ties with it,
// some infinite) or arbitrary (tiny, huge, negative), depending on `wild`.
double next_key(RandomStream& rng, double now, bool wild) {
  const double u = rng.uniform();
  if (u < 0.1) return infinity;
  if (u < 0.15) return now;  // exact tie with the present minimum
  if (!wild) return now + -std::log(rng.uniform()) * (u < 0.9 ? 1.0 : 50.0);
  if (u < 0.3) return static_cast<double>(static_cast<int>(8 * rng.uniform()));  // ties
  if (u < 0.4) return std::ldexp(rng.uniform(), static_cast<int>(2000 * rng.uniform()) - 1000);
  return 200.0 * rng.uniform() - 100.0;
}

// n keys from next_key, a calendar over them (rebuilt) and their ordered reference.
struct CalendarUnderTest {
  std::vector<double> times;
  EventCalendar calendar{&times};
  Reference reference;
  CalendarUnderTest(RandomStream& rng, uint32_t n, bool wild) : times(n) {
    for (auto& t : times) t = next_key(rng, 0.0, wild);
    calendar.rebuild();
    reference = ordered(times);
  }
};

// `operations` updates, mostly of the top (an executed event gets a later key) and partners;
// the top is compared with the reference after each one, valid() every check_every operations;
// a fraction `bulk` of the operations changes every key and rebuilds.
void stress(uint32_t n, int operations, int check_every, bool wild, uint64_t seed, double bulk = 0.001) {
  RandomStream rng(seed, make_stream_id(RandomPurpose::general, 11), n);
  CalendarUnderTest c(rng, n, wild);
  std::vector<double>& times = c.times;
  Reference& reference = c.reference;
  EventCalendar& calendar = c.calendar;
  REQUIRE(calendar.valid());
  const std::size_t memory = calendar.memory_bytes();
  int mismatches = 0, invalid = 0;
  for (int op = 0; op < operations; ++op) {
    const uint32_t top = calendar.top();
    if (top != reference_top(reference)) ++mismatches;
    const double now = top == EventCalendar::none ? 0.0 : times[top];
    const double u = rng.uniform();
    if (u < bulk) {
      // Bulk change of every key, then a rebuild (a Brownian redraw).
      reference.clear();
      for (uint32_t i = 0; i < n; ++i) {
        times[i] = next_key(rng, now, wild);
        if (times[i] < infinity) reference.insert({times[i], i});
      }
      calendar.rebuild();
    } else {
      const uint32_t i = (u < 0.5 && top != EventCalendar::none) ? top : static_cast<uint32_t>(n * rng.uniform()) % n;
      reference.erase({times[i], i});
      times[i] = next_key(rng, now, wild);  // changed before update(), as the engine does
      if (times[i] < infinity) reference.insert({times[i], i});
      calendar.update(i);
    }
    if (op % check_every == 0 && !calendar.valid()) ++invalid;
  }
  CHECK(mismatches == 0);
  CHECK(invalid == 0);
  CHECK(calendar.valid());
  CHECK(calendar.size() == reference.size());
  // After rebuild only the heap allocates: up to its largest bucket (at most n ids, doubled).
  CHECK(calendar.memory_bytes() <= memory + 2 * n * sizeof(uint32_t));
}

}  // namespace

TEST_CASE("event calendar: randomized updates match an ordered reference", "[event calendar]") {
  SECTION("one key") { stress(1, 20000, 1, false, 1); }
  SECTION("two keys, arbitrary values") { stress(2, 50000, 1, true, 2); }
  SECTION("small calendar, engine-like keys, checked after every operation") { stress(61, 100000, 1, false, 3); }
  SECTION("small calendar, arbitrary keys, checked after every operation") { stress(61, 100000, 1, true, 4); }
  SECTION("medium calendar, engine-like keys") { stress(300, 300000, 7, false, 7, 0.0); }  // no rebuilds: overflow refills
  SECTION("large calendar, engine-like keys") { stress(5000, 400000, 997, false, 5); }
  SECTION("large calendar, arbitrary keys") { stress(5000, 200000, 997, true, 6); }
}

TEST_CASE("event calendar: infinite keys are not filed, ties go to the smaller id", "[event calendar]") {
  std::vector<double> times(33, infinity);
  EventCalendar calendar(&times);
  calendar.rebuild();
  CHECK(calendar.top() == EventCalendar::none);
  CHECK(calendar.size() == 0);
  times[5] = 2.0, calendar.update(5);
  times[4] = 2.0, calendar.update(4);
  times[30] = 1e300, calendar.update(30);
  CHECK(calendar.top() == 4);
  times[4] = infinity, calendar.update(4);
  CHECK(calendar.top() == 5);
  times[5] = 1e300, calendar.update(5);
  CHECK(calendar.top() == 5);  // tie at 1e300, far beyond the ring
  times[5] = infinity, calendar.update(5);
  CHECK(calendar.top() == 30);
  CHECK(calendar.size() == 1);
  CHECK(calendar.valid());
}

namespace {

// As the engine files a collision's two partners: both withdrawn, both keys changed, both filed
// (the heap of the current bucket must never compare a changed key it still holds, and a re-tune,
// which re-reads every key, must not file a withdrawn one). A third of the events are single (list
// exits: re-tunes fall between a pair's filings). With cooling > 1 the time between events grows
// by that factor every 2000 operations, as in a cooling system: the calendar re-tunes.
void pair_stress(double cooling, uint64_t seed) {
  const uint32_t n = 400;
  RandomStream rng(seed, make_stream_id(RandomPurpose::general, 12), n);
  CalendarUnderTest c(rng, n, false);
  std::vector<double>& times = c.times;
  Reference& reference = c.reference;
  EventCalendar& calendar = c.calendar;
  int mismatches = 0, invalid = 0;
  double spread = 1.0;
  for (int op = 0; op < 100000; ++op) {
    if (op % 2000 == 1999) spread *= cooling;
    const uint32_t top = calendar.top();
    if (top != reference_top(reference)) ++mismatches;
    const double now = top == EventCalendar::none ? 0.0 : times[top];
    const uint32_t i = top == EventCalendar::none ? 0 : top;
    const uint32_t j = (i + 1 + static_cast<uint32_t>((n - 1) * rng.uniform()) % (n - 1)) % n;
    const bool pair = rng.uniform() >= 1.0 / 3.0;
    const std::vector<uint32_t> changed = pair ? std::vector<uint32_t>{i, j} : std::vector<uint32_t>{i};
    calendar.prefetch(j);
    for (uint32_t k : changed) calendar.withdraw(k);
    for (uint32_t k : changed) {
      reference.erase({times[k], k});
      times[k] = now + spread * next_key(rng, 0.0, false);
      if (times[k] < infinity) reference.insert({times[k], k});
      calendar.prefetch(k);
    }
    for (uint32_t k : changed) calendar.file(k);
    if (op % 5 == 0 && !calendar.valid()) ++invalid;
  }
  CHECK(mismatches == 0);
  CHECK(invalid == 0);
  CHECK(calendar.size() == reference.size());
}

}  // namespace

TEST_CASE("event calendar: keys of a pair changed at once, withdrawn before and filed after", "[event calendar]") {
  SECTION("engine-like keys") { pair_stress(1.0, 8); }
  SECTION("a cooling system (the calendar re-tunes)") { pair_stress(1000.0, 9); }
}
