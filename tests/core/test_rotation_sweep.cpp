// The rotational redraw sweep (src/core/rotation.hpp): the vectorised sweep equals the scalar
// one bit for bit, and both equal what the lazy per-particle rule does (free flight, free rotation
// to the redraw time, spin from the stream's normals) -- including particles that rotate by large
// angles (sin/cos branch), do not rotate, are already at the redraw time, or are not due.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "core/random.hpp"
#include "core/rotation.hpp"

using namespace edbd;

namespace {

struct Particles {
  std::vector<Kinematics> kin;
  std::vector<Quat> orientation;
  std::vector<Vec3> spin;
  std::vector<uint64_t> epoch;
  std::vector<double> inertia, normals;
  SpinRedrawSweep sweep(double time, uint64_t index) {
    return {kin.data(), orientation.data(), spin.data(), epoch.data(), inertia.data(), normals.data(), 0.7, time, index};
  }
};

Particles make(uint32_t n, double time, uint64_t index, uint64_t seed) {
  RandomStream rng(seed, make_stream_id(RandomPurpose::general, 31), 0);
  Particles p;
  for (uint32_t i = 0; i < n; ++i) {
    Kinematics k{};
    for (int c = 0; c < 3; ++c) k.position[c] = 10.0 * rng.uniform(), k.velocity[c] = rng.normal();
    const double u = rng.uniform();
    k.local_time = u < 0.05 ? time : time - 0.01 * rng.uniform();  // some already at the redraw time
    k.radius = 0.5;
    p.kin.push_back(k);
    Quat q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    q.normalize();
    p.orientation.push_back(q);
    const double speed = u > 0.9 ? 40.0 : u > 0.85 ? 0.0 : 2.0;  // large angles; no rotation
    p.spin.push_back(speed * Vec3(rng.normal(), rng.normal(), rng.normal()));
    p.epoch.push_back(rng.uniform() < 0.03 ? index - 2 : index - 1);  // a few not due
    p.inertia.push_back(0.1 + rng.uniform());
    for (int c = 0; c < 3; ++c) p.normals.push_back(rng.normal());
  }
  return p;
}

// Every particle due (epoch index - 1), spins of the size the bath gives, a local time before
// the redraw time: all of them go through the vector lanes.
Particles make_plain(uint32_t n, double time, uint64_t index, uint64_t seed) {
  Particles p = make(n, time, index, seed);
  RandomStream rng(seed, make_stream_id(RandomPurpose::general, 33), 0);
  for (uint32_t i = 0; i < n; ++i) {
    p.kin[i].local_time = time - 0.003 * (0.1 + rng.uniform());
    p.spin[i] = 1.5 * Vec3(rng.normal(), rng.normal(), rng.normal());
    p.epoch[i] = index - 1;
  }
  return p;
}

bool same(const Particles& a, const Particles& b) {
  const std::size_t n = a.kin.size();
  return std::memcmp(a.kin.data(), b.kin.data(), n * sizeof(Kinematics)) == 0 &&
         std::memcmp(a.spin.data(), b.spin.data(), n * sizeof(Vec3)) == 0 &&
         std::memcmp(a.orientation.data(), b.orientation.data(), n * sizeof(Quat)) == 0 && a.epoch == b.epoch;
}

}  // namespace

TEST_CASE("rotation sweep: vector lanes equal the scalar rule bit for bit", "[rotation sweep]") {
  const double time = 12.375;
  const uint64_t index = 4125;
  for (uint32_t n : {1u, 3u, 4u, 5u, 7u, 8u, 9u, 12u, 13u, 15u, 16u, 17u, 64u, 1001u, 1003u, 1372u}) {
    const Particles start = make(n, time, index, n);
    Particles fast = start, scalar = start, lazy = start;
    sweep_spin_redraw(fast.sweep(time, index), n);
    sweep_spin_redraw_scalar(scalar.sweep(time, index), n);
    // The rule written out for one particle at a time (Simulation::advance at the redraw time).
    int due = 0;
    for (uint32_t i = 0; i < n; ++i) {
      if (lazy.epoch[i] + 1 != index) continue;
      ++due;
      Kinematics& k = lazy.kin[i];
      if (k.local_time != time) {
        k.position += k.velocity * (time - k.local_time);
        rotate_free(lazy.orientation[i], lazy.spin[i], time - k.local_time);
      }
      k.local_time = time;
      for (int c = 0; c < 3; ++c) lazy.spin[i][c] = std::sqrt(0.7 / lazy.inertia[i]) * lazy.normals[3 * i + c];
      lazy.epoch[i] = index;
    }
    INFO("n = " << n << ", due " << due);
    CHECK(same(fast, scalar));
    CHECK(same(scalar, lazy));
    CHECK(!same(start, fast));  // the comparison can see a change
  }
}

TEST_CASE("rotation sweep: any one lane of a block of eight may go to the scalar code", "[rotation sweep]") {
  // The vector sweep takes eight particles at a time (two groups of four lanes) and leaves some
  // lanes to the scalar code: a rotation too large for the series, none at all, no time elapsed;
  // a particle not due sends its whole block there. Each such particle at each position of a
  // block (and in the group of four and the single particles after the blocks), the others
  // ordinary, in both sweeps: the same bits as the scalar code.
  const double time = 12.375;
  const uint64_t index = 4125;
  enum Kind { large_angle, no_spin, at_time, not_due, kinds };
  for (uint32_t n : {8u, 16u, 23u}) {
    const Particles plain = make_plain(n, time, index, 7);
    for (int kind = 0; kind < kinds; ++kind)
      for (uint32_t p = 0; p < n; ++p) {
        Particles start = plain;
        if (kind == large_angle) start.spin[p] *= 300.0;
        if (kind == no_spin) start.spin[p] = Vec3::Zero();
        if (kind == at_time) start.kin[p].local_time = time;
        if (kind == not_due) start.epoch[p] = index - 2;
        Particles fast = start, scalar = start;
        sweep_spin_redraw(fast.sweep(time, index), n);
        sweep_spin_redraw_scalar(scalar.sweep(time, index), n);
        INFO("n = " << n << ", kind " << kind << ", particle " << p);
        CHECK(same(fast, scalar));
        CHECK(!same(start, fast));
        // Without a redraw (epochs index - 1 are the due ones there).
        Particles fast_free = start, scalar_free = start;
        sweep_free_motion(fast_free.sweep(time, index - 1), n);
        sweep_free_motion_scalar(scalar_free.sweep(time, index - 1), n);
        CHECK(same(fast_free, scalar_free));
        CHECK(!same(start, fast_free));
      }
  }
}

TEST_CASE("rotation sweep: free rotation keeps |q| = 1 and turns by |w| dt", "[rotation sweep]") {
  // About a fixed axis the rotation angle adds up: 1000 small steps equal one large one.
  const Vec3 w(0.3, -1.1, 0.7);
  Quat stepped = Quat::Identity(), once = Quat::Identity();
  for (int k = 0; k < 1000; ++k) rotate_free(stepped, w, 0.002);
  rotate_free(once, w, 2.0);
  CHECK(std::abs(stepped.norm() - 1.0) < 1e-14);
  CHECK(stepped.angularDistance(once) < 1e-12);
  CHECK(std::abs(once.angularDistance(Quat::Identity()) - w.norm() * 2.0) < 1e-12);
}

TEST_CASE("rotation sweep: free motion without redraw equals the scalar rule bit for bit", "[rotation sweep]") {
  // sweep_free_motion (translational redraws): particles whose last redraw is `index`, or all of
  // them without a bath (null epochs), go to the time by free flight and free rotation; spins and
  // epochs stay, the others are untouched.
  const double time = 12.375;
  const uint64_t index = 4124;  // make() gives most particles this epoch, a few index - 1
  for (bool bath : {true, false}) {
    for (uint32_t n : {1u, 3u, 4u, 5u, 7u, 8u, 9u, 12u, 13u, 15u, 16u, 17u, 64u, 1001u, 1003u}) {
      const Particles start = make(n, time, index + 1, n);
      Particles fast = start, scalar = start, lazy = start;
      SpinRedrawSweep f = fast.sweep(time, index), s = scalar.sweep(time, index);
      if (!bath) f.epoch = s.epoch = nullptr;
      sweep_free_motion(f, n);
      sweep_free_motion_scalar(s, n);
      int moved = 0;
      for (uint32_t i = 0; i < n; ++i) {
        if (bath && lazy.epoch[i] != index) continue;
        Kinematics& k = lazy.kin[i];
        if (k.local_time != time) {
          ++moved;
          k.position += k.velocity * (time - k.local_time);
          rotate_free(lazy.orientation[i], lazy.spin[i], time - k.local_time);
        }
        k.local_time = time;
      }
      INFO("bath " << bath << ", n = " << n << ", moved " << moved);
      CHECK(same(fast, scalar));
      CHECK(same(scalar, lazy));
      CHECK(moved > 0);
    }
  }
}

TEST_CASE("rotation sweep: the series rotation equals the exact one to rounding", "[rotation sweep]") {
  // Below x^2 = 9e-4 (x half the angle) rotate_free uses series for cos x and sin(x)/x; the first
  // omitted terms are below x^8/8!, so it must agree with exp(w dt/2) (x) q from sin and cos in
  // long double to that plus a few rounding errors of the product and the renormalisation.
  RandomStream rng(3, make_stream_id(RandomPurpose::general, 32), 0);
  const double eps = std::numeric_limits<double>::epsilon();
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    Quat q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    q.normalize();
    const Vec3 w(rng.normal(), rng.normal(), rng.normal());
    const double x2_target = 9e-4 * std::pow(rng.uniform(), k % 2 == 0 ? 1.0 : 8.0);  // also small
    const double dt = std::sqrt(4.0 * x2_target / w.squaredNorm());
    const long double x = 0.5L * dt * std::sqrt(static_cast<long double>(w.squaredNorm()));
    if (!(x * x < 9e-4L)) continue;
    const long double s = std::sin(x) / x * 0.5L * dt, c = std::cos(x);
    const long double a[4] = {s * w.x(), s * w.y(), s * w.z(), c}, b[4] = {q.x(), q.y(), q.z(), q.w()};
    const long double exact[4] = {a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
                                  a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
                                  a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
                                  a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]};
    Quat series = q;
    rotate_free(series, w, dt);
    const double tolerance = 8.0 * eps + static_cast<double>(x * x * x * x * x * x * x * x) / 40320.0;
    for (int c4 = 0; c4 < 4; ++c4) {
      const double error = std::abs(static_cast<double>(series.coeffs()[c4] - exact[c4]));
      worst = std::max(worst, error / tolerance);
      REQUIRE(error <= tolerance);
    }
  }
  INFO("worst error / tolerance " << worst);
  CHECK(worst > 0.0);
}
