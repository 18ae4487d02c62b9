// Compression by event-driven growth (Lubachevsky-Stillinger; physics.md sec. 5): the growing-sphere
// collision time against closed forms, the collision rule's normal velocity and conservation laws,
// and whole compressions of a binary mixture (units not 1): exact target box, no overlap, radii
// kept, temperature, bitwise reproducibility, clear errors.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/growth_compression.hpp"
#include "core/initial_state.hpp"
#include "core/prediction.hpp"
#include "core/random.hpp"
#include "core/simulation.hpp"
#include "support/systems.hpp"

using namespace edbd;

namespace {

// The gap |dr + dv t|^2 - (sigma + rate t)^2.
double gap(const Vec3& dr, const Vec3& dv, double sigma, double rate, double t) {
  return (dr + dv * t).squaredNorm() - (sigma + rate * t) * (sigma + rate * t);
}

}  // namespace

TEST_CASE("growth: collision times of growing spheres equal the closed forms", "[growth]") {
  const double sigma = 1.3, rate = 0.07;
  SECTION("head-on pair: d - u t = sigma + rate t") {
    const double d = 2.9, u = 0.8;
    const double tau = predict_growing_collision(Vec3(d, 0, 0), Vec3(-u, 0, 0), sigma, rate);
    CHECK(tau == Approx((d - sigma) / (u + rate)).epsilon(1e-15));
  }
  SECTION("pair at rest meets when the growth closes the gap") {
    const Vec3 dr(0.9, -1.7, 1.1);
    const double tau = predict_growing_collision(dr, Vec3::Zero(), sigma, rate);
    CHECK(tau == Approx((dr.norm() - sigma) / rate).epsilon(1e-14));
  }
  SECTION("pair receding slower than the growth is caught up (A < 0, B >= 0)") {
    const double d = 2.1, u = 0.03;
    const double tau = predict_growing_collision(Vec3(0, d, 0), Vec3(0, u, 0), sigma, rate);
    CHECK(tau == Approx((d - sigma) / (rate - u)).epsilon(1e-14));
  }
  SECTION("touching pairs: at once when the gap closes, never when it opens for ever") {
    CHECK(predict_growing_collision(Vec3(sigma, 0, 0), Vec3(0.5 * rate, 0, 0), sigma, rate) == 0.0);
    CHECK(std::isinf(predict_growing_collision(Vec3(sigma, 0, 0), Vec3(2.0 * rate, 0, 0), sigma, rate)));
  }
  SECTION("no growth gives predict_collision bit for bit; random pairs hit the root of the gap") {
    RandomStream rng(11, make_stream_id(RandomPurpose::general, 3), 0);
    int hits = 0;
    for (int k = 0; k < 20000; ++k) {
      const Vec3 dr(4 * rng.uniform() - 2, 4 * rng.uniform() - 2, 4 * rng.uniform() - 2);
      const Vec3 dv(rng.normal(), rng.normal(), rng.normal());
      if (dr.norm() <= sigma) continue;
      CHECK(predict_growing_collision(dr, dv, sigma, 0.0) == predict_collision(dr, dv, sigma));
      {  // the early-out variant: the same time when it comes before the deadline, else none
        const double r = 0.3 * rng.uniform(), deadline = 2.0 * rng.uniform();
        const double t = predict_growing_collision(dr, dv, sigma, r);
        const double early = predict_growing_collision_before(dr, dv, sigma, r, deadline);
        if (t < deadline) REQUIRE(early == t);
        else REQUIRE(!(early < deadline));
      }
      const double r = 2.0 * rng.uniform();  // growth up to twice the thermal speed (A < 0 too)
      const double tau = predict_growing_collision(dr, dv, sigma, r);
      if (dv.squaredNorm() < r * r) REQUIRE(std::isfinite(tau));  // slower than the growth: caught
      if (!std::isfinite(tau)) {
        // Never: the gap stays positive (sampled over a long time) and opens at the end.
        for (double t = 0.01; t < 100.0; t *= 1.5) REQUIRE(gap(dr, dv, sigma, r, t) > 0.0);
        continue;
      }
      ++hits;
      // A root of the gap, with the gap positive before it (first contact).
      const double scale = (dr.norm() + dv.norm() * tau) * (sigma + r * tau);
      REQUIRE(std::abs(gap(dr, dv, sigma, r, tau)) < 1e-12 * scale);
      for (int s = 1; s < 16; ++s) REQUIRE(gap(dr, dv, sigma, r, tau * s / 16.0) > 0.0);
    }
    CHECK(hits > 5000);
  }
}

TEST_CASE("growth: the collision leaves the pair separating faster than the contact grows", "[growth]") {
  RandomStream rng(12, make_stream_id(RandomPurpose::general, 4), 0);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 n = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
    const Vec3 vi(rng.normal(), rng.normal(), rng.normal()), vj(rng.normal(), rng.normal(), rng.normal());
    const double mi = 0.5 + rng.uniform(), mj = 0.5 + 3 * rng.uniform(), rate = 0.5 * rng.uniform();
    const double u = (vi - vj).dot(n);
    if (!(u < rate)) continue;  // the prediction only brings together pairs with u < rate
    const Vec3 dp = growing_collision_impulse(n, vi, vj, mi, mj, rate);
    const Vec3 vi2 = vi + dp / mi, vj2 = vj - dp / mj;
    // Elastic in the frame of the growing surfaces: u - rate -> -(u - rate).
    const double u2 = (vi2 - vj2).dot(n);
    CHECK(u2 == Approx(2 * rate - u).margin(1e-14));
    CHECK(u2 >= rate);
    // Along the normal only; momentum conserved; tangential velocities unchanged.
    CHECK((dp - dp.dot(n) * n).norm() < 1e-15 * (1 + dp.norm()));
    CHECK((mi * vi2 + mj * vj2 - mi * vi - mj * vj).norm() < 1e-13);
    // Energy gain mu ((2 rate - u)^2 - u^2) / 2 = 2 mu rate (rate - u) >= 0 (the growth's heat).
    const double mu = mi * mj / (mi + mj);
    const double de = 0.5 * (mi * vi2.squaredNorm() + mj * vj2.squaredNorm() - mi * vi.squaredNorm() -
                             mj * vj.squaredNorm());
    CHECK(de == Approx(2 * mu * rate * (rate - u)).margin(1e-12));
  }
  // No growth: the smooth elastic collision.
  const Vec3 n(1, 0, 0);
  const Vec3 dp = growing_collision_impulse(n, Vec3(-1, 0.3, 0), Vec3(0.5, 0, 0), 2.0, 2.0, 0.0);
  CHECK(dp.x() == Approx(1.5 * 2.0));  // mu = 1, u = -1.5, u' = 1.5
}

TEST_CASE("growth: two unequal spheres collide at the quadratic's time with the LS rule", "[growth]") {
  // Head-on along x in a box of 20: a = 0.5, 0.8 (sigma = 1.3), m = 1, 3, gap 3 - 1.3, closing at
  // 0.6 + sigma g. Growth to s = 1.3 ends before the first list epoch (no rescale but the first,
  // an identity by the choice of kT, and the last); the pair meets once, then separates.
  ParticleState s = ParticleState::uniform(2, 0.5, 1.0, 0.4);
  s.radius[1] = 0.8, s.mass[1] = 3.0, s.inertia[1] = 0.4 * 3.0 * 0.64;
  s.position = {Vec3(5, 7, 9), Vec3(8, 7, 9)};
  s.velocity = {Vec3(0.4, 0, 0), Vec3(-0.2, 0, 0)};
  const Box box(20.0);
  const double e0 = 0.5 * (1.0 * 0.16 + 3.0 * 0.04);
  GrowthCompressionOptions o;
  o.kT = e0 / 1.5;  // (3/2)(N - 1) kT = E: the first rescale keeps the velocities
  o.growth_rate = 0.1;
  o.neighbour_skin = 1.0;
  o.rescale_collisions_per_particle = 100;
  const double phi0 = sphere_volume(s) / box.volume(), target_phi = phi0 * 1.3 * 1.3 * 1.3;
  const GrowthCompressionResult r = compress_by_growth(s, box, target_phi, o);
  REQUIRE(r.collisions == 1);
  CHECK(r.list_epochs == 1);
  // The oracle: contact when 3 - 0.6 t = 1.3 (1 + g t); u = -0.6 -> u' = 2 sigma' - u.
  const double g = 0.1, sigma = 1.3, rate = sigma * g;
  const double t_c = (3.0 - sigma) / (0.6 + rate);
  const double mu = 0.75, u = -0.6, u_after = 2 * rate - u;
  const double vi = 0.4 - mu * (u_after - u) / 1.0, vj = -0.2 + mu * (u_after - u) / 3.0;  // n = -x
  const Box target = box_for_packing_fraction(sphere_volume(s), target_phi);
  CHECK(r.box.edge == target.edge);
  const double t_stop = (box.edge / target.edge * (1.0 + 1e-9) - 1.0) / g;
  CHECK(r.growth_time == t_stop);
  const double xi = 5.0 + 0.4 * t_c + vi * (t_stop - t_c), xj = 8.0 - 0.2 * t_c + vj * (t_stop - t_c);
  const double shrink = target.edge / box.edge;
  CHECK(s.position[0].x() == Approx(xi * shrink).epsilon(1e-12));
  CHECK(s.position[1].x() == Approx(xj * shrink).epsilon(1e-12));
  CHECK(s.position[0].y() == Approx(7.0 * shrink).epsilon(1e-14));
  // At the end the velocities are rescaled to the energy (3/2) kT = e0.
  const double lambda = std::sqrt(e0 / (0.5 * (vi * vi + 3.0 * vj * vj)));
  CHECK(s.velocity[0].x() == Approx(lambda * vi).epsilon(1e-12));
  CHECK(s.velocity[1].x() == Approx(lambda * vj).epsilon(1e-12));
  CHECK(s.velocity[0].y() == 0.0);
}

namespace {

// A binary mixture (radii 0.5/0.7, masses 1/3) at phi = 0.2 by random insertion, kT = 0.6.
struct Start {
  ParticleState s;
  Box box{1.0};
};
Start mixture_start(std::size_t n, uint64_t seed) {
  Start st{test_support::smooth_mixture(n)};
  st.box = place_randomly(st.s, 0.2, seed);
  assign_maxwell_boltzmann(st.s, 0.6, seed + 1);
  assign_random_orientations(st.s, seed + 2);
  return st;
}

GrowthCompressionOptions options_for(const ParticleState& s, double rate) {
  GrowthCompressionOptions o;
  o.kT = 0.6;
  o.growth_rate = growth_rate_for(s, o.kT, rate);
  return o;
}

}  // namespace

TEST_CASE("growth: compression ends on the exact box of the target, no overlap, radii kept", "[growth]") {
  for (const double target : {0.45, 0.56}) {
    Start st = mixture_start(500, 21);
    const ParticleState before = st.s;
    const GrowthCompressionResult r = compress_by_growth(st.s, st.box, target, options_for(st.s, 0.05));
    INFO("target " << target << ": " << r.collisions << " collisions, " << r.rescales << " rescales, "
                   << r.list_epochs << " list epochs");
    CHECK(r.box.edge == box_for_packing_fraction(sphere_volume(st.s), target).edge);
    CHECK(sphere_volume(st.s) / r.box.volume() == Approx(target).epsilon(1e-15));
    CHECK(st.s.radius == before.radius);
    CHECK(st.s.mass == before.mass);
    CHECK(st.s.spin == before.spin);
    for (uint32_t i = 0; i < st.s.size(); ++i) REQUIRE(st.s.orientation[i].coeffs() == before.orientation[i].coeffs());
    CHECK(r.collisions > 1000);
    double energy = 0.0;
    Vec3 momentum = Vec3::Zero();
    for (uint32_t i = 0; i < st.s.size(); ++i) {
      CHECK(st.s.local_time[i] == 0.0);
      CHECK(st.s.position[i] == r.box.wrap(st.s.position[i]));
      energy += 0.5 * st.s.mass[i] * st.s.velocity[i].squaredNorm();
      momentum += st.s.mass[i] * st.s.velocity[i];
    }
    CHECK(energy == Approx(1.5 * (st.s.size() - 1) * 0.6).epsilon(1e-13));
    CHECK(momentum.norm() < 1e-10);
    // No overlap at all (not even by rounding): every pair is at least at contact.
    double closest = infinity;
    for (uint32_t i = 0; i < st.s.size(); ++i)
      for (uint32_t j = i + 1; j < st.s.size(); ++j)
        closest = std::min(closest, r.box.minimum_image(st.s.position[i] - st.s.position[j]).norm() /
                                        (st.s.radius[i] + st.s.radius[j]));
    CHECK(closest >= 1.0);
    CHECK(closest < 1.0 + 1e-3);  // dense: some pair is nearly touching
    Simulation sim(st.s, r.box, SimulationOptions{});  // the engine accepts the state
    sim.run_collisions(2000);
    CHECK(sim.min_separation_ratio() >= 1.0 - 1e-9);
  }
}

TEST_CASE("growth: compression is bitwise reproducible for a fixed seed", "[growth]") {
  Start a = mixture_start(256, 31), b = mixture_start(256, 31);
  const GrowthCompressionResult ra = compress_by_growth(a.s, a.box, 0.5, options_for(a.s, 0.05));
  const GrowthCompressionResult rb = compress_by_growth(b.s, b.box, 0.5, options_for(b.s, 0.05));
  CHECK(ra.collisions == rb.collisions);
  CHECK(a.s.position == b.s.position);
  CHECK(a.s.velocity == b.s.velocity);
  // Another growth rate gives another state in the same box.
  Start c = mixture_start(256, 31);
  const GrowthCompressionResult rc = compress_by_growth(c.s, c.box, 0.5, options_for(c.s, 0.1));
  CHECK(rc.box.edge == ra.box.edge);
  CHECK(c.s.position != a.s.position);
  CHECK(rc.collisions < ra.collisions);
}

TEST_CASE("growth: bad targets, options and jams give clear errors", "[growth]") {
  Start st = mixture_start(108, 41);
  const GrowthCompressionOptions o = options_for(st.s, 0.05);
  CHECK_THROWS_WITH(compress_by_growth(st.s, st.box, 0.1, o), Catch::Contains("below the start"));
  CHECK_THROWS_WITH(compress_by_growth(st.s, st.box, 0.8, o), Catch::Contains("(0, 0.74)"));
  GrowthCompressionOptions no_growth = o;
  no_growth.growth_rate = 0.0;
  CHECK_THROWS_WITH(compress_by_growth(st.s, st.box, 0.5, no_growth), Catch::Contains("growth rate"));
  GrowthCompressionOptions few = o;
  few.max_collisions_per_particle = 3;
  CHECK_THROWS_WITH(compress_by_growth(st.s, st.box, 0.5, few), Catch::Contains("jammed"));
  // The target at the start: only mapped onto its own box.
  const ParticleState before = st.s;
  const double phi = sphere_volume(st.s) / st.box.volume();
  const GrowthCompressionResult r = compress_by_growth(st.s, st.box, phi, o);
  CHECK(r.collisions == 0);
  CHECK(r.box.edge == box_for_packing_fraction(sphere_volume(st.s), phi).edge);
}
