// The batched contact-time kernels (src/core/contact_kernel.hpp) against the scalar oracle
// predict_collision(Box::nearby_image(r_i - r_j), v_i - v_j, a_i + a_j) of prediction.hpp,
// bit for bit, for every instruction-set variant this CPU runs; and the earliest-contact rule
// (first minimum in list order, strictly before the deadline).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/contact_kernel.hpp"
#include "core/prediction.hpp"
#include "core/random.hpp"
#include "support/instruction_sets.hpp"

using namespace edbd;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Random neighbours of a probe in a periodic box: mostly near contact (some touching or
// overlapping by rounding, some exactly receding), across the periodic boundary, at earlier
// local times (free flight to now), some at rest.
struct Scene {
  Box box{17.3};
  ContactProbe probe{};
  std::vector<Kinematics> kin;
  std::vector<uint32_t> ids;
};

Scene make_scene(uint64_t seed, uint32_t count, bool all_at_now) {
  RandomStream rng(seed, make_stream_id(RandomPurpose::general, 21), count);
  Scene s;
  const double now = 3.25;
  s.probe.now = now;
  s.probe.box_edge = s.box.edge;
  s.probe.radius = 0.4 + 0.5 * rng.uniform();
  // Near a corner half the time, so that images matter.
  for (int k = 0; k < 3; ++k) s.probe.position[k] = rng.uniform() < 0.5 ? 0.3 * rng.uniform() : s.box.edge * rng.uniform();
  for (int k = 0; k < 3; ++k) s.probe.velocity[k] = 2.0 * rng.normal();
  for (uint32_t m = 0; m < count; ++m) {
    Kinematics q{};
    q.radius = 0.3 + 0.6 * rng.uniform();
    const double u = rng.uniform();
    Vec3 dir(rng.normal(), rng.normal(), rng.normal());
    dir.normalize();
    const double sigma = s.probe.radius + q.radius;
    const double distance = u < 0.1 ? sigma : u < 0.15 ? sigma * (1.0 - 1e-15) : sigma * (1.0 + 2.0 * rng.uniform());
    q.velocity = u < 0.05 ? Vec3::Zero() : Vec3(2.0 * rng.normal(), 2.0 * rng.normal(), 2.0 * rng.normal());
    if (rng.uniform() < 0.05) q.velocity = s.probe.velocity;  // no relative motion
    q.local_time = all_at_now ? now : now - 0.2 * rng.uniform();
    // Position at now, then back to the local time; folded into the box (as the engine keeps it).
    const Vec3 at_now = s.probe.position - distance * dir;
    q.position = s.box.wrap(at_now - q.velocity * (now - q.local_time));
    if (all_at_now) q.position = s.box.wrap(at_now);
    s.kin.push_back(q);
    s.ids.push_back(m);
  }
  // Shuffle the list order.
  for (uint32_t m = count; m > 1; --m) std::swap(s.ids[m - 1], s.ids[static_cast<uint32_t>(m * rng.uniform()) % m]);
  return s;
}

double oracle(const Scene& s, uint32_t j, bool all_at_now) {
  const Kinematics& q = s.kin[j];
  const Vec3 rj = all_at_now ? q.position : Vec3(q.position + q.velocity * (s.probe.now - q.local_time));
  return predict_collision(s.box.nearby_image(s.probe.position - rj), s.probe.velocity - q.velocity,
                           s.probe.radius + q.radius);
}

}  // namespace

TEST_CASE("contact kernel: every variant equals the scalar prediction bit for bit", "[contact kernel]") {
  const std::vector<ContactKernels> variants = available_contact_kernels();
  INFO("variants on this CPU: " << variants.size() << ", chosen: " << contact_kernels().name);
  REQUIRE(!variants.empty());
  int compared = 0, mismatches = 0, finite = 0, zero = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    for (bool at_now : {true, false}) {
      // earliest contact takes any count: up to three batches, every tail length of the lanes
      const uint32_t count = 1 + static_cast<uint32_t>(seed % (at_now ? contact_batch : 3 * contact_batch));
      const Scene s = make_scene(seed, count, at_now);
      for (const ContactKernels& v : variants) {
        // earliest contact, with a deadline that cuts some of the candidates
        double oracle_best = infinity;
        for (uint32_t j : s.ids) oracle_best = std::min(oracle_best, oracle(s, j, at_now));
        for (double deadline : {infinity, 1.5 * oracle_best, oracle_best, 0.5 * oracle_best}) {
          uint32_t first = count;
          double best = deadline;
          for (uint32_t k = 0; k < count; ++k) {
            const double t = oracle(s, s.ids[k], at_now);
            if (t < best) best = t, first = k;
          }
          if (at_now) continue;  // the earliest-contact kernel always advances its candidates
          const EarliestContact e = v.earliest_after_free_flight(s.kin.data(), s.ids.data(), count, s.probe, deadline);
          ++compared;
          if (e.index != first || !same_bits(e.tau, best)) ++mismatches;
        }
        if (at_now) {
          double tau[contact_batch];
          v.times_at_now(s.kin.data(), s.ids.data(), count, s.probe, tau);
          for (uint32_t k = 0; k < count; ++k) {
            const double t = oracle(s, s.ids[k], true);
            ++compared;
            finite += std::isfinite(t) && t > 0;
            zero += t == 0.0;
            if (!same_bits(tau[k], t)) ++mismatches;
          }
        }
      }
    }
  }
  INFO(compared << " comparisons, " << finite << " finite positive times, " << zero << " zeros");
  CHECK(mismatches == 0);
  CHECK(finite > 500);   // the scenes contain real collisions,
  CHECK(zero > 50);      // touching pairs,
  CHECK(compared > 10000);
}

TEST_CASE("contact kernel: every instruction set of this CPU has its variant, the widest is chosen", "[contact kernel]") {
  std::vector<std::string> names;
  for (const ContactKernels& v : available_contact_kernels()) names.emplace_back(v.name);
  CHECK(names == test_support::expected_variant_names("sse2"));
  CHECK(names.back() == contact_kernels().name);
}

TEST_CASE("contact kernel: ties go to the first candidate in list order", "[contact kernel]") {
  // Five identical approaching partners (same contact time, particles 1..5) and a receding one
  // (particle 0), listed in the order 0, 3, 1, 2, 4, 5: the earliest contact is list position 1,
  // and none comes before a deadline equal to its time.
  const Box box(20.0);
  std::vector<Kinematics> kin;
  for (int m = 0; m < 6; ++m) {
    Kinematics q{};
    q.radius = 0.5;
    q.position = Vec3(5.0 + 3.0 * (m == 0 ? -1 : 1), 5.0, 5.0);
    q.velocity = Vec3(m == 0 ? -1.0 : -2.0, 0.0, 0.0);
    q.local_time = 1.0;
    kin.push_back(q);
  }
  const ContactProbe probe{Vec3(5.0, 5.0, 5.0), Vec3::Zero(), 0.5, 1.0, box.edge};
  for (const ContactKernels& v : available_contact_kernels()) {
    const std::vector<uint32_t> order{0, 3, 1, 2, 4, 5};
    const EarliestContact e = v.earliest_after_free_flight(kin.data(), order.data(), 6, probe, infinity);
    CHECK(e.index == 1);  // order[1] = 3, the first of the tied partners
    CHECK(e.tau == 1.0);  // gap 2, closing speed 2
    const EarliestContact none = v.earliest_after_free_flight(kin.data(), order.data(), 6, probe, 1.0);
    CHECK(none.index == 6);
    CHECK(none.tau == 1.0);
    // Across vectors: tied partners at list positions 6, 9 and 17 (lane 6 of the first 8 lanes,
    // lane 1 of the next two; lanes 2, 1, 1 of 4), the receding particle everywhere else.
    std::vector<uint32_t> longer(20, 0);
    longer[6] = 3, longer[9] = 1, longer[17] = 2;
    CHECK(v.earliest_after_free_flight(kin.data(), longer.data(), 20, probe, infinity).index == 6);
  }
}

TEST_CASE("contact kernel: the pre-filter drops only pairs without a contact before the deadline", "[contact kernel]") {
  // Random scenes (near contact, across the periodic boundary, unequal radii, some head-on pairs
  // whose contact falls just before or after the deadline) with the probe among the records: every
  // later candidate that near_candidates drops has a scalar time >= the deadline, and the times of
  // the kept pairs (pair_times_at_now) are the scalar predictions bit for bit, so the contacts
  // before the deadline are those of all later candidates, in list order; every variant keeps the
  // same pairs.
  int calls = 0, mismatches = 0, dropped = 0, hits = 0, boundary_hits = 0;
  for (uint64_t seed = 1; seed <= 400; ++seed) {
    const uint32_t count = 1 + static_cast<uint32_t>(seed % contact_batch);
    Scene s = make_scene(seed, count, true);
    RandomStream rng(seed, make_stream_id(RandomPurpose::general, 22), 0);
    const double t_edge = seed % 3 == 0 ? 0.05 : 0.01;  // head-on pairs meeting near this time
    const Vec3 ahead = s.probe.velocity.normalized();
    for (uint32_t j = 0; j < count; j += 3) {  // straight at the probe: closing speed |v_i| + |v_j|
      Kinematics& q = s.kin[j];
      const double speed = 3.0 * rng.uniform(), closing = s.probe.velocity.norm() + speed;
      const double gap = closing * t_edge * (1.0 + 0.04 * (rng.uniform() - 0.5));
      q.velocity = -speed * ahead;
      q.position = s.box.wrap(s.probe.position + (s.probe.radius + q.radius + gap) * ahead);
    }
    // The probe is record `self`; the candidates below it are earlier (not considered).
    const uint32_t self = count / 2;
    std::vector<Kinematics> kin = s.kin;
    kin.insert(kin.begin() + self, Kinematics{s.probe.position, s.probe.now, s.probe.velocity, s.probe.radius});
    std::vector<uint32_t> ids, later;
    for (uint32_t j : s.ids) ids.push_back(j < self ? j : j + 1);
    for (uint32_t j : ids)
      if (j > self) later.push_back(j);
    const auto oracle_time = [&](uint32_t j) {
      return predict_collision(s.box.nearby_image(s.probe.position - kin[j].position), s.probe.velocity - kin[j].velocity,
                               s.probe.radius + kin[j].radius);
    };
    for (double deadline : {1e-40, 1e-12, 1e-3, t_edge, 0.05, 1.0, 1e6, infinity}) {
      std::vector<NearRecord> near;
      for (const Kinematics& k : kin) near.push_back(near_record(k, swept_length(k, deadline), deadline, s.box.edge));
      std::vector<uint32_t> reference;
      for (const ContactKernels& v : available_contact_kernels()) {
        ++calls;
        uint32_t kept_self[contact_batch + 8], kept[contact_batch + 8];
        double tau[contact_batch + 3];
        const NearCandidates c = v.near_candidates(near.data(), ids.data(), count, self, static_cast<float>(s.box.edge),
                                                   kept_self, kept);
        const std::vector<uint32_t> kept_ids(kept, kept + c.kept);
        if (reference.empty()) reference = kept_ids;
        bool same = c.considered == later.size() && kept_ids == reference;
        // near_pairs on the pairs (self, later) keeps the same
        const std::vector<uint32_t> selves(later.size(), self);
        uint32_t pair_first[contact_batch + 8], pair_second[contact_batch + 8];
        const uint32_t pairs_kept = v.near_pairs(near.data(), selves.data(), later.data(), static_cast<uint32_t>(later.size()),
                                                 static_cast<float>(s.box.edge), pair_first, pair_second);
        same = same && std::vector<uint32_t>(pair_second, pair_second + pairs_kept) == kept_ids &&
               std::vector<uint32_t>(pair_first, pair_first + pairs_kept) == std::vector<uint32_t>(pairs_kept, self);
        // kept: a subsequence of the later candidates; the dropped ones cannot touch in time
        for (uint32_t k = 0, m = 0; k < later.size(); ++k) {
          if (m < c.kept && kept[m] == later[k]) {
            same = same && kept_self[m++] == self;
            continue;
          }
          ++dropped;
          same = same && !(oracle_time(later[k]) < deadline);
        }
        v.pair_times_at_now(kin.data(), kept_self, kept, c.kept, s.box.edge, tau);
        std::vector<uint32_t> contacts, expected;  // before the deadline: kept pairs, all later ones
        for (uint32_t j : later)
          if (oracle_time(j) < deadline) expected.push_back(j);
        for (uint32_t k = 0; k < c.kept; ++k) {
          same = same && same_bits(tau[k], oracle_time(kept[k]));
          if (!(tau[k] < deadline)) continue;
          contacts.push_back(kept[k]);
          ++hits;
          boundary_hits += deadline == t_edge && tau[k] > 0.9 * deadline;
        }
        if (!same || contacts != expected) ++mismatches;
      }
    }
  }
  INFO(calls << " calls, " << dropped << " dropped, " << hits << " contacts, " << boundary_hits << " near the deadline");
  CHECK(mismatches == 0);
  CHECK(dropped > 5000);       // the filter drops pairs,
  CHECK(hits > 2000);          // keeps contacts,
  CHECK(boundary_hits > 100);  // also those just before the deadline
}

TEST_CASE("contact kernel: a pair off the gap list cannot touch before the deadline while both ends are within budget",
          "[contact kernel]") {
  // Pairs just beyond the wide records' reach at the build, then each end displaced towards the
  // other by the most within_gap_budget allows, moving head on (some obliquely) at a speed up to
  // the budget: no contact before the deadline, and some within 1 % of it (a bound 3 % too loose
  // fails). Small swept lengths against the radii, so the s^2 / (2 a) terms leave little slack.
  const Box box(10.0);
  RandomStream rng(7, make_stream_id(RandomPurpose::general, 23), 0);
  int pairs = 0, early = 0;
  double closest = infinity;
  const auto unit = [&] {
    const Vec3 u(rng.normal(), rng.normal(), rng.normal());
    return Vec3(u.normalized());
  };
  for (int trial = 0; trial < 20000; ++trial) {
    const double a[2] = {1.0 + rng.uniform(), 1.0 + rng.uniform()};
    const double t_build = 0.002 + 0.05 * rng.uniform(), deadline = 0.002 + 0.05 * rng.uniform();
    const Vec3 u = unit();
    const bool oblique = trial % 4 == 0;
    Kinematics built[2], now[2];
    double budget[2];
    NearRecord wide[2];
    for (int e = 0; e < 2; ++e) {
      built[e] = {Vec3::Zero(), 0.0, unit() * (0.004 * a[e] * rng.uniform() / t_build), a[e]};
      budget[e] = swept_length(built[e], t_build) + 0.004 * a[e] * rng.uniform();
    }
    built[0].position = Vec3(box.edge * rng.uniform(), box.edge * rng.uniform(), box.edge * rng.uniform());
    for (int k = 0; k < 3; ++k) {  // the reach depends a little on the position
      for (int e = 0; e < 2; ++e) wide[e] = near_record(built[e], budget[e], t_build, box.edge);
      built[1].position = box.wrap(built[0].position + u * ((wide[0].reach + wide[1].reach) * (1.0 + 0x1p-20)));
    }
    for (int e = 0; e < 2; ++e) wide[e] = near_record(built[e], budget[e], t_build, box.edge);
    const uint32_t zero = 0, one = 1;
    uint32_t kept_first[8], kept_second[8];
    if (contact_kernels().near_pairs(wide, &zero, &one, 1, static_cast<float>(box.edge), kept_first, kept_second) != 0)
      continue;  // on the list
    bool within = true;
    for (int e = 0; e < 2; ++e) {
      const Vec3 towards = e == 0 ? u : Vec3(-u);
      const double speed = budget[e] * (0.3 + 0.7 * rng.uniform()) / deadline;
      now[e] = {Vec3::Zero(), 0.0, (oblique ? Vec3((towards + 0.1 * unit()).normalized()) : towards) * speed, a[e]};
      const double swept = swept_length(now[e], deadline);
      const Vec3 move = oblique ? Vec3((towards + 0.1 * unit()).normalized()) : towards;
      const auto position = [&](double d) { return box.wrap(built[e].position + d * move); };
      const auto allowed = [&](double d) {
        const Vec3 r = position(d), c = built[e].position;
        const double extent = std::max({std::fabs(r.x()), std::fabs(r.y()), std::fabs(r.z()), std::fabs(c.x()),
                                        std::fabs(c.y()), std::fabs(c.z())});
        now[e].position = r;
        return within_gap_budget(budget[e], swept, box.nearby_image(r - c).squaredNorm(), extent,
                                 near_record(now[e], swept, deadline, box.edge).reach < infinity, box.edge);
      };
      double lo = 0.0, hi = budget[e];  // the largest displacement allowed
      for (int k = 0; k < 60; ++k) (allowed(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
      within = within && allowed(lo);
    }
    if (!within) continue;
    ++pairs;
    for (const ContactKernels& v : available_contact_kernels()) {
      double tau[4];
      v.pair_times_at_now(now, &zero, &one, 1, box.edge, tau);
      early += tau[0] < deadline;
      closest = std::min(closest, tau[0] / deadline);
    }
  }
  INFO(pairs << " pairs within budget, closest contact at " << closest << " deadlines");
  CHECK(pairs > 15000);
  CHECK(early == 0);
  CHECK(closest < 1.01);
}

TEST_CASE("contact kernel: redraw records of every variant equal the scalar ones bit for bit", "[contact kernel]") {
  // Particles at one time with list centres within the exit radius (some on it, some at the
  // centre, some at rest), list exits before and after the horizon, references of a gap list
  // near the positions (some across the box edge), infinite budgets, and one particle out of its
  // budget (or none), at every position of the lanes; counts not a multiple of 4.
  RandomStream rng(11, make_stream_id(RandomPurpose::general, 23), 0);
  const Box box{17.3};
  int compared = 0, exits = 0, mismatches = 0, outcomes = 0, within = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const uint32_t n = 1 + static_cast<uint32_t>(23 * rng.uniform());
    const double now = 2.5 + rng.uniform(), horizon = now + 0.002 + 0.02 * rng.uniform(), exit_radius = 0.3;
    const double deadline = horizon - now;
    constexpr uint32_t no_partner = UINT32_MAX;
    std::vector<Kinematics> kin(n);
    std::vector<ListCentre> centre(n);
    std::vector<Vec3> reference(n);
    std::vector<double> budget(n);
    const uint32_t outside = static_cast<uint32_t>((n + 2) * rng.uniform());  // >= n: none
    for (uint32_t i = 0; i < n; ++i) {
      Kinematics& k = kin[i];
      k.radius = 0.5 + rng.uniform();
      k.local_time = now;
      k.position = Vec3(box.edge * rng.uniform(), box.edge * rng.uniform(), box.edge * rng.uniform());
      if (rng.uniform() < 0.2) k.position.x() = 1e-3 * rng.uniform();  // at the edge
      const double u = rng.uniform();
      const double speed = u < 0.1 ? 0.0 : u < 0.5 ? 2.0 * rng.uniform() : 20.0 + 100.0 * rng.uniform();
      k.velocity = speed * Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
      const double v = rng.uniform(), from_centre = v < 0.1 ? 0.0 : v < 0.2 ? exit_radius : exit_radius * rng.uniform();
      centre[i].centre = k.position - from_centre * Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
      const double swept = swept_length(k, deadline), slack = 0.05;
      budget[i] = rng.uniform() < 0.1 ? infinity : swept + slack;
      const double moved = i == outside ? 2.0 * slack : 0.5 * slack * rng.uniform();
      reference[i] = box.wrap(k.position + moved * Vec3(rng.normal(), rng.normal(), rng.normal()).normalized());
    }
    std::vector<NearRecord> near_oracle(n);
    std::vector<double> exit_oracle(n);
    std::vector<uint32_t> partner_oracle(n);
    bool within_oracle = true;
    double latest_oracle = 0.0;
    for (uint32_t i = 0; i < n; ++i) {
      const Kinematics& k = kin[i];
      const double swept = swept_length(k, deadline);
      near_oracle[i] = near_record(k, swept, deadline, box.edge);
      const Vec3 &r = k.position, &c = reference[i];
      const double extent = std::max({std::fabs(r.x()), std::fabs(r.y()), std::fabs(r.z()), std::fabs(c.x()),
                                      std::fabs(c.y()), std::fabs(c.z())});
      within_oracle = within_oracle && within_gap_budget(budget[i], swept, box.nearby_image(r - c).squaredNorm(), extent,
                                                         near_oracle[i].reach < infinity, box.edge);
      exit_oracle[i] = list_exit_time(k.position - centre[i].centre, k.velocity, exit_radius, deadline);
      partner_oracle[i] = n;
      if (!(now + exit_oracle[i] < horizon)) exit_oracle[i] = deadline, partner_oracle[i] = no_partner;
      exits += partner_oracle[i] == n;
      latest_oracle = std::max(latest_oracle, exit_oracle[i]);
    }
    within += within_oracle;
    for (const ContactKernels& v : available_contact_kernels()) {
      for (const bool with_gap : {true, false}) {
        std::vector<NearRecord> near(n);
        std::vector<double> exit_time(n);
        std::vector<uint32_t> partner(n);
        const RedrawOutcome o = v.redraw_records(
            {kin.data(), centre.data(), with_gap ? reference.data() : nullptr, with_gap ? budget.data() : nullptr, now,
             horizon, exit_radius, box.edge, n, no_partner},
            n, near.data(), exit_time.data(), partner.data());
        for (uint32_t i = 0; i < n; ++i) {
          ++compared;
          mismatches += std::memcmp(&near[i], &near_oracle[i], sizeof near[i]) != 0 ||
                        !same_bits(exit_time[i], exit_oracle[i]) || partner[i] != partner_oracle[i];
        }
        outcomes += !same_bits(o.latest, latest_oracle) || o.within_budget != (with_gap && within_oracle);
      }
    }
  }
  INFO(compared << " particles, " << exits << " list exits, " << within << " trials within budget");
  CHECK(mismatches == 0);
  CHECK(outcomes == 0);
  CHECK(exits > 500);
  CHECK(within > 50);
  CHECK(within < 350);
}
