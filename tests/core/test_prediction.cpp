// Unit tests of predict_collision / predict_collision_before (src/core/prediction.hpp), against
// physics.md section 2: tau = c / (-b + sqrt(b^2 - A c)), b = dr.dv, c = |dr|^2 - sigma^2,
// A = |dv|^2; no collision unless b < 0 and disc >= 0; c <= 0 with b < 0 collides at tau = 0.
//
// Radii, speeds and box edges are deliberately not 1 so that hard-coded units cannot hide.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/box.hpp"
#include "core/prediction.hpp"
#include "core/random.hpp"
#include "core/vec.hpp"

using namespace edbd;

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();  // 2.2e-16

// Long-double reference of the physics.md sec. 2 root from the same double inputs.
long double reference_tau(const Vec3& dr, const Vec3& dv, double sigma) {
  long double b = 0, r2 = 0, a = 0;
  for (int k = 0; k < 3; ++k) {
    b += static_cast<long double>(dr[k]) * dv[k];
    r2 += static_cast<long double>(dr[k]) * dr[k];
    a += static_cast<long double>(dv[k]) * dv[k];
  }
  const long double c = r2 - static_cast<long double>(sigma) * sigma;
  if (b >= 0) return std::numeric_limits<long double>::infinity();
  if (c <= 0) return 0;
  const long double disc = b * b - a * c;
  if (disc < 0) return std::numeric_limits<long double>::infinity();
  return c / (-b + std::sqrt(disc));
}

// The textbook root (-b - sqrt(disc))/A in double, which cancels catastrophically when
// A c << b^2 (nearly touching, fast pair). Only used to show that the test below detects it.
double naive_tau(const Vec3& dr, const Vec3& dv, double sigma) {
  const double b = dr.dot(dv), c = dr.squaredNorm() - sigma * sigma, a = dv.squaredNorm();
  return (-b - std::sqrt(b * b - a * c)) / a;
}

}  // namespace

TEST_CASE("prediction: head-on pair meets after (d - sigma)/|dv|", "[prediction]") {
  const double ai = 0.7, aj = 0.45, sigma = ai + aj;
  const double d = 3.1;
  const Vec3 dir = Vec3(0.3, -0.5, 0.8).normalized();
  const double ui = 0.37, uj = -1.9;  // speeds along -dir (i) and -dir (j): closing speed ui - uj
  const Vec3 dr = d * dir;
  const Vec3 dv = -(ui - uj) * dir;
  const double expected = (d - sigma) / (ui - uj);
  const double tau = predict_collision(dr, dv, sigma);
  // Inputs are generic doubles: c = d^2 - sigma^2 is far from 0 (well conditioned), so a few
  // ulps of relative error are all rounding can produce.
  CHECK(std::abs(tau - expected) <= 16 * eps * expected);
  // The sign convention: dr = r_i - r_j, dv = v_i - v_j. Swapping i and j changes nothing.
  CHECK(std::abs(predict_collision(-dr, -dv, sigma) - expected) <= 16 * eps * expected);
  // Moving apart along the same line: never.
  CHECK(predict_collision(dr, -dv, sigma) == infinity);
  // The deadline variant agrees when the deadline lies beyond the contact and gives up before.
  CHECK(predict_collision_before(dr, dv, sigma, 1.01 * expected) == tau);
  CHECK(predict_collision_before(dr, dv, sigma, 0.99 * expected) >= 0.99 * expected);
}

TEST_CASE("prediction: grazing pair collides just inside the impact parameter sigma only",
          "[prediction]") {
  const double sigma = 1.2;  // radii 0.5 + 0.7
  const double x = 4.0, speed = 2.3;
  const Vec3 dv(-speed, 0.0, 0.0);
  for (double rel : {1e-3, 1e-6, 1e-9}) {
    INFO("impact parameter sigma (1 -+ " << rel << ")");
    // Impact parameter h < sigma: contact after (x - sqrt(sigma^2 - h^2))/speed.
    const double h_in = sigma * (1.0 - rel);
    const Vec3 dr_in(x, 0.0, h_in);
    const double expected = (x - std::sqrt(sigma * sigma - h_in * h_in)) / speed;
    const double tau = predict_collision(dr_in, dv, sigma);
    REQUIRE(std::isfinite(tau));
    // disc = speed^2 (sigma^2 - h^2) is well conditioned for rel >= 1e-9 (relative rounding of
    // sigma^2 - h^2 is ~ eps / rel <= 2e-7; tau depends on it through sqrt, damped by x).
    CHECK(std::abs(tau - expected) <= 1e-6 * expected);
    // Impact parameter h > sigma: the spheres miss.
    const Vec3 dr_out(x, 0.0, sigma * (1.0 + rel));
    CHECK(predict_collision(dr_out, dv, sigma) == infinity);
    CHECK(predict_collision_before(dr_out, dv, sigma, 1e9) == infinity);
  }
}

TEST_CASE("prediction: touching and overlapping pairs collide at once only when approaching",
          "[prediction]") {
  // sigma = 1.5 and dr = (1.5, 0, 0): |dr|^2 - sigma^2 = 0 exactly.
  const double sigma = 0.75 + 0.75;
  const Vec3 touching(sigma, 0.0, 0.0);
  const Vec3 approaching(-0.8, 0.3, -0.1), receding(0.8, 0.3, -0.1);
  CHECK(predict_collision(touching, approaching, sigma) == 0.0);
  CHECK(predict_collision(touching, receding, sigma) == infinity);
  CHECK(predict_collision_before(touching, approaching, sigma, 1e-300) == 0.0);
  CHECK(predict_collision_before(touching, receding, sigma, 1e300) == infinity);
  // Touching and moving exactly tangentially (b = 0): no event.
  CHECK(predict_collision(touching, Vec3(0.0, 0.4, -0.2), sigma) == infinity);
  // Rounded into overlap (c < 0): approaching -> 0, receding -> never. No overlap tolerance.
  const Vec3 overlap = sigma * (1.0 - 1e-12) * Vec3(0.6, 0.0, 0.8);
  CHECK(predict_collision(overlap, Vec3(-0.6, 0.0, -0.8), sigma) == 0.0);
  CHECK(predict_collision(overlap, Vec3(0.6, 0.0, 0.8), sigma) == infinity);
  const Vec3 deep = 0.5 * sigma * Vec3(0.6, 0.0, 0.8);
  CHECK(predict_collision(deep, Vec3(-0.1, 0.2, 0.0), sigma) == 0.0);
  CHECK(predict_collision(deep, Vec3(0.1, 0.2, 0.0), sigma) == infinity);
}

TEST_CASE("prediction: parallel motion never collides", "[prediction]") {
  const double sigma = 1.4;
  // Equal velocities (dv = 0), close or far.
  CHECK(predict_collision(Vec3(1.5, 0.2, 0.0), Vec3::Zero(), sigma) == infinity);
  CHECK(predict_collision(Vec3(1.4000001, 0.0, 0.0), Vec3::Zero(), sigma) == infinity);
  // Relative motion perpendicular to the separation with impact parameter > sigma.
  CHECK(predict_collision(Vec3(0.0, 2.0, 0.0), Vec3(3.0, 0.0, 0.0), sigma) == infinity);
  // Side by side, moving parallel to the line of centres offset by more than sigma.
  CHECK(predict_collision(Vec3(5.0, 1.41, 0.0), Vec3(-1.0, 0.0, 0.0), sigma) == infinity);
}

TEST_CASE("prediction: pairs across the periodic boundary use the minimum image", "[prediction]") {
  const Box box(10.0);
  const double sigma = 0.7 + 0.7;
  // i near x = 0 moving left, j near x = L moving right: they meet across the boundary.
  const Vec3 ri(0.3, 4.0, 4.0), rj(8.5, 4.0, 4.0);
  const Vec3 vi(-0.5, 0.0, 0.0), vj(0.3, 0.0, 0.0);
  const Vec3 raw = ri - rj;  // (-8.2, 0, 0): the far image
  const Vec3 dr = box.minimum_image(raw);
  REQUIRE(dr.x() == Approx(1.8).epsilon(1e-14));
  const double gap = dr.norm() - sigma;  // 0.4
  CHECK(predict_collision(dr, vi - vj, sigma) == Approx(gap / 0.8).epsilon(1e-13));
  CHECK(predict_collision(raw, vi - vj, sigma) == infinity);  // the far image recedes
  // Through a corner of the box: every component wraps.
  const Vec3 rk(9.2, 9.1, 0.5), rl(0.4, 0.3, 9.5);
  const Vec3 dkl = box.minimum_image(rk - rl);  // (-1.2, -1.2, 1.0), |dkl| = 1.97 > sigma
  REQUIRE((dkl - Vec3(-1.2, -1.2, 1.0)).norm() < 1e-13);
  const Vec3 closing = -1.7 * dkl.normalized();  // k heads straight at the image of l
  const double expected = (dkl.norm() - sigma) / 1.7;
  CHECK(predict_collision(dkl, closing, sigma) == Approx(expected).epsilon(1e-13));
  CHECK(predict_collision(rk - rl, closing, sigma) == infinity);
}

TEST_CASE("prediction: cancellation-free root for a nearly touching fast pair", "[prediction]") {
  // Chosen so that c = |dr|^2 - sigma^2 is computed exactly in double: sigma = 3 = 1.5 + 1.5,
  // x = 3 + 2^-24 has 26 significant bits, x^2 = 9 + 6 2^-24 + 2^-48 fits in 53 bits. Then the
  // only rounding left is in b^2, A c, sqrt, one addition and one division: the stable root is
  // good to a few ulps, while the naive (-b - sqrt(disc))/A loses ~log10(b^2/(A c)) ~ 8 digits.
  const double sigma = 1.5 + 1.5;
  const double x = 3.0 + std::ldexp(1.0, -24);
  const Vec3 dr(x, 0.0, 0.0);
  REQUIRE(dr.squaredNorm() - sigma * sigma == 6.0 * std::ldexp(1.0, -24) + std::ldexp(1.0, -48));
  for (const Vec3& dv : {Vec3(-1234.5678, 0.0, 0.0), Vec3(-1000.0, 3.0, -7.0), Vec3(-2.5e4, 11.0, 0.0)}) {
    const long double ref = reference_tau(dr, dv, sigma);
    const double tau = predict_collision(dr, dv, sigma);
    const double naive = naive_tau(dr, dv, sigma);
    const double err = static_cast<double>(std::abs((tau - ref) / ref));
    const double naive_err = static_cast<double>(std::abs((naive - ref) / ref));
    INFO("dv = " << dv.transpose() << ": tau = " << tau << ", relative error " << err
                 << " (naive root: " << naive_err << ")");
    CHECK(err <= 8 * eps);
    // The test is sensitive: the naive formula fails it by orders of magnitude.
    CHECK(naive_err > 1e4 * 8 * eps);
    CHECK(predict_collision_before(dr, dv, sigma, 2.0 * tau) == tau);
  }
}

TEST_CASE("prediction: predict_collision_before agrees with predict_collision", "[prediction]") {
  // Random pairs: whenever the full root lies before the deadline, the early-exit variant must
  // return it bitwise; otherwise it may only return something not before the deadline.
  RandomStream rng(20240611, make_stream_id(RandomPurpose::general, 1), 0);
  const double sigma = 0.5 + 0.7;
  int hits = 0;
  for (int n = 0; n < 200000; ++n) {
    const Vec3 dr(4 * rng.uniform() - 2, 4 * rng.uniform() - 2, 4 * rng.uniform() - 2);
    const Vec3 dv(rng.normal(), rng.normal(), rng.normal());
    const double deadline = 3.0 * rng.uniform();
    const double full = predict_collision(dr, dv, sigma);
    const double early = predict_collision_before(dr, dv, sigma, deadline);
    if (full < deadline) {
      ++hits;
      if (early != full) FAIL("dr = " << dr.transpose() << " dv = " << dv.transpose());
    } else if (early < deadline) {
      FAIL("early exit reported a contact before the deadline that the full root does not");
    }
    // The full root also agrees with the long-double reference wherever it is well conditioned.
    if (std::isfinite(full) && full > 0) {
      const long double ref = reference_tau(dr, dv, sigma);
      const double c = dr.squaredNorm() - sigma * sigma, b = dr.dot(dv);
      const double disc = b * b - dv.squaredNorm() * c;
      if (c > 1e-3 && disc > 1e-3 * b * b &&
          std::abs(static_cast<double>((full - ref) / ref)) > 1e-12)
        FAIL("root differs from the long-double reference: " << full << " vs "
                                                              << static_cast<double>(ref));
    }
  }
  CHECK(hits > 1000);
}
