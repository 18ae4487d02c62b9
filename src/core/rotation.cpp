// Free rotation and the rotational redraw sweep (rotation.hpp).
#include "core/rotation.hpp"

#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define EDBD_HAVE_AVX2_VARIANT 1
#endif

namespace edbd {

namespace {

// cos x and sin(x)/x as series in x^2 (x half the rotation angle, physics.md sec. 1), as
// (1 - c0 x^2) + x^4 (c1 - c2 x^2): no division or square root, and a short chain of dependent
// operations (the redraw sweep waits on it). Below series_limit the first omitted terms, x^8/8!
// and x^8/9!, are below 2e-17: exact to rounding. The vector sweep below uses the same operations.
constexpr double series_limit = 9e-4;
constexpr double cos_series[3] = {1.0 / 2.0, 1.0 / 24.0, 1.0 / 720.0};
constexpr double sinc_series[3] = {1.0 / 6.0, 1.0 / 120.0, 1.0 / 5040.0};

}  // namespace

void rotate_free(Quat& q, const Vec3& w, double dt) {
  // physics.md sec. 1: q <- exp(w dt/2) (x) q with the space-frame angular velocity w.
  const double half_dt = 0.5 * dt;
  const double x2 = w.squaredNorm() * (half_dt * half_dt);  // (half the rotation angle)^2
  if (x2 == 0.0) return;
  double cos_x, sin_x_over_speed;
  if (x2 < series_limit) {
    const double x4 = x2 * x2;
    cos_x = (1.0 - x2 * cos_series[0]) + x4 * (cos_series[1] - x2 * cos_series[2]);
    sin_x_over_speed = half_dt * ((1.0 - x2 * sinc_series[0]) + x4 * (sinc_series[1] - x2 * sinc_series[2]));
  } else {
    const double x = std::sqrt(x2);
    cos_x = std::cos(x);
    sin_x_over_speed = half_dt * std::sin(x) / x;
  }
  const Quat dq(cos_x, sin_x_over_speed * w.x(), sin_x_over_speed * w.y(), sin_x_over_speed * w.z());
  q = dq * q;
  // Renormalise with one Newton step for 1/|q| (|q| stays 1 to rounding, so this is exact to
  // O(eps^2) and needs no square root or division).
  q.coeffs() *= 1.5 - 0.5 * q.squaredNorm();
}

namespace {

// Whether particle i is swept: with a redraw, the redraw is its next one; without, it has had
// every redraw up to `index` (no redraw falls between its local time and the sweep's time).
template <bool redraw>
bool swept(const SpinRedrawSweep& s, uint32_t i) {
  return s.epoch == nullptr || s.epoch[i] + (redraw ? 1 : 0) == s.index;
}

// One particle, exactly as Simulation::advance(i, time) does it.
template <bool redraw>
void sweep_one(const SpinRedrawSweep& s, uint32_t i) {
  if (!swept<redraw>(s, i)) return;
  Kinematics& k = s.kin[i];
  const double from = k.local_time;
  if (from != s.time) {
    k.position += k.velocity * (s.time - from);
    rotate_free(s.orientation[i], s.spin[i], s.time - from);
  }
  if constexpr (redraw) {
    const double width = std::sqrt(s.kT / s.inertia[i]);
    for (int c = 0; c < 3; ++c) s.spin[i][c] = width * s.normals[3 * i + c];
    s.epoch[i] = s.index;
  }
  k.local_time = s.time;
}

#ifdef EDBD_HAVE_AVX2_VARIANT
static_assert(sizeof(Vec3) == 3 * sizeof(double), "the sweep loads four spins as 12 consecutive doubles");
#define EDBD_AVX2 __attribute__((target("avx2"), always_inline)) inline

EDBD_AVX2 void transpose4(__m256d& a, __m256d& b, __m256d& c, __m256d& d) {
  const __m256d t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b);
  const __m256d t2 = _mm256_unpacklo_pd(c, d), t3 = _mm256_unpackhi_pd(c, d);
  a = _mm256_permute2f128_pd(t0, t2, 0x20), c = _mm256_permute2f128_pd(t0, t2, 0x31);
  b = _mm256_permute2f128_pd(t1, t3, 0x20), d = _mm256_permute2f128_pd(t1, t3, 0x31);
}
EDBD_AVX2 __m256d add(__m256d a, __m256d b) { return _mm256_add_pd(a, b); }
EDBD_AVX2 __m256d sub(__m256d a, __m256d b) { return _mm256_sub_pd(a, b); }
EDBD_AVX2 __m256d mul(__m256d a, __m256d b) { return _mm256_mul_pd(a, b); }
EDBD_AVX2 __m256d div(__m256d a, __m256d b) { return _mm256_div_pd(a, b); }
EDBD_AVX2 __m256d broadcast(double x) { return _mm256_set1_pd(x); }
// rotate_free's series on four lanes, operand for operand.
EDBD_AVX2 __m256d series(__m256d x2, __m256d x4, const double (&c)[3]) {
  return add(sub(broadcast(1.0), mul(x2, broadcast(c[0]))), mul(x4, sub(broadcast(c[1]), mul(x2, broadcast(c[2])))));
}

// Four particles i0 .. i0 + 3 that are all swept: sweep_one's operations on four lanes
// (rotate_free's series branch and Eigen's quaternion product, operand for operand). Returns
// the lanes left to sweep_one: rotation angle too large for the series, or no time elapsed.
template <bool redraw>
__attribute__((target("avx2"))) unsigned sweep_four(const SpinRedrawSweep& s, uint32_t i0) {
  Kinematics* k = s.kin + i0;
  __m256d px = _mm256_load_pd(&k[0].position.x()), py = _mm256_load_pd(&k[1].position.x());
  __m256d pz = _mm256_load_pd(&k[2].position.x()), t = _mm256_load_pd(&k[3].position.x());
  __m256d vx = _mm256_load_pd(&k[0].velocity.x()), vy = _mm256_load_pd(&k[1].velocity.x());
  __m256d vz = _mm256_load_pd(&k[2].velocity.x()), radius = _mm256_load_pd(&k[3].velocity.x());
  transpose4(px, py, pz, t);
  transpose4(vx, vy, vz, radius);
  Quat* q = s.orientation + i0;
  __m256d bx = _mm256_loadu_pd(q[0].coeffs().data()), by = _mm256_loadu_pd(q[1].coeffs().data());
  __m256d bz = _mm256_loadu_pd(q[2].coeffs().data()), bw = _mm256_loadu_pd(q[3].coeffs().data());
  transpose4(bx, by, bz, bw);
  // The four spins are 12 consecutive doubles (x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3).
  double* w = &s.spin[i0].x();
  const __m256d w0 = _mm256_loadu_pd(w), w1 = _mm256_loadu_pd(w + 4), w2 = _mm256_loadu_pd(w + 8);
  const __m256d x0y0x2y2 = _mm256_blend_pd(w0, w1, 0xC), z0x1z2x3 = _mm256_permute2f128_pd(w0, w2, 0x21);
  const __m256d y1z1y3z3 = _mm256_blend_pd(w1, w2, 0xC);
  const __m256d wx = _mm256_blend_pd(x0y0x2y2, z0x1z2x3, 0xA), wy = _mm256_shuffle_pd(x0y0x2y2, y1z1y3z3, 0x5);
  const __m256d wz = _mm256_blend_pd(z0x1z2x3, y1z1y3z3, 0xA);

  const __m256d time = broadcast(s.time), dt = sub(time, t);
  px = add(px, mul(vx, dt)), py = add(py, mul(vy, dt)), pz = add(pz, mul(vz, dt));
  const __m256d half_dt = mul(broadcast(0.5), dt);
  const __m256d x2 = mul(add(add(mul(wx, wx), mul(wy, wy)), mul(wz, wz)), mul(half_dt, half_dt)), x4 = mul(x2, x2);
  const __m256d cos_x = series(x2, x4, cos_series);
  const __m256d sin_x_over_speed = mul(half_dt, series(x2, x4, sinc_series));
  const __m256d ax = mul(sin_x_over_speed, wx), ay = mul(sin_x_over_speed, wy), az = mul(sin_x_over_speed, wz);
  const __m256d aw = cos_x;
  __m256d rx = sub(add(mul(aw, bx), mul(ay, bz)), sub(mul(az, by), mul(ax, bw)));
  __m256d ry = add(add(mul(aw, by), mul(ay, bw)), sub(mul(az, bx), mul(ax, bz)));
  __m256d rz = add(sub(mul(aw, bz), mul(ay, bx)), add(mul(az, bw), mul(ax, by)));
  __m256d rw = sub(sub(mul(aw, bw), mul(ay, by)), add(mul(az, bz), mul(ax, bx)));
  const __m256d norm = add(add(mul(rx, rx), mul(rz, rz)), add(mul(ry, ry), mul(rw, rw)));
  const __m256d f = sub(broadcast(1.5), mul(broadcast(0.5), norm));
  rx = mul(rx, f), ry = mul(ry, f), rz = mul(rz, f), rw = mul(rw, f);

  // Lanes for the scalar code: dt == 0 (nothing moves) or x2 >= series_limit (sin and cos); x2 == 0
  // (no rotation) keeps q.
  const __m256d scalar = _mm256_or_pd(_mm256_cmp_pd(dt, _mm256_setzero_pd(), _CMP_EQ_OQ),
                                      _mm256_cmp_pd(x2, broadcast(series_limit), _CMP_NLT_UQ));
  const __m256d still = _mm256_cmp_pd(x2, _mm256_setzero_pd(), _CMP_EQ_OQ);
  rx = _mm256_blendv_pd(rx, bx, still), ry = _mm256_blendv_pd(ry, by, still);
  rz = _mm256_blendv_pd(rz, bz, still), rw = _mm256_blendv_pd(rw, bw, still);
  const unsigned left = static_cast<unsigned>(_mm256_movemask_pd(scalar));

  transpose4(px, py, pz, t = time);
  transpose4(rx, ry, rz, rw);
  const __m256d rows[4] = {px, py, pz, t}, quats[4] = {rx, ry, rz, rw};
  for (unsigned l = 0; l < 4; ++l) {
    if (left >> l & 1u) continue;
    _mm256_store_pd(&k[l].position.x(), rows[l]);
    _mm256_storeu_pd(q[l].coeffs().data(), quats[l]);
  }
  if constexpr (redraw) {
    const __m256d width = _mm256_sqrt_pd(div(broadcast(s.kT), _mm256_loadu_pd(s.inertia + i0)));
    const double* z = s.normals + 3 * std::size_t{i0};
    if (left == 0) {  // spin c of lane l = width_l z_(3 l + c): the widths spread as the spins lie
      _mm256_storeu_pd(w, mul(_mm256_permute4x64_pd(width, 0x40), _mm256_loadu_pd(z)));
      _mm256_storeu_pd(w + 4, mul(_mm256_permute4x64_pd(width, 0xA5), _mm256_loadu_pd(z + 4)));
      _mm256_storeu_pd(w + 8, mul(_mm256_permute4x64_pd(width, 0xFE), _mm256_loadu_pd(z + 8)));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(s.epoch + i0), _mm256_set1_epi64x(static_cast<long long>(s.index)));
      return left;
    }
    alignas(32) double wd[4];
    _mm256_store_pd(wd, width);
    for (unsigned l = 0; l < 4; ++l) {
      if (left >> l & 1u) continue;
      for (int c = 0; c < 3; ++c) w[3 * l + c] = wd[l] * z[3 * l + c];
      s.epoch[i0 + l] = s.index;
    }
  }
  return left;
}

template <bool redraw>
__attribute__((target("avx2"))) void sweep_avx2(const SpinRedrawSweep& s, uint32_t n) {
  uint32_t i = 0;
  for (; i + 4 <= n; i += 4) {
    bool all = true;
    for (uint32_t l = 0; l < 4; ++l) all = all && swept<redraw>(s, i + l);
    const unsigned left = all ? sweep_four<redraw>(s, i) : 0xFu;
    for (unsigned l = 0; l < 4; ++l)
      if (left >> l & 1u) sweep_one<redraw>(s, i + l);
  }
  for (; i < n; ++i) sweep_one<redraw>(s, i);
}
#endif

template <bool redraw>
void sweep_scalar(const SpinRedrawSweep& s, uint32_t n) {
  for (uint32_t i = 0; i < n; ++i) sweep_one<redraw>(s, i);
}

template <bool redraw>
void sweep(const SpinRedrawSweep& s, uint32_t n) {
#ifdef EDBD_HAVE_AVX2_VARIANT
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return sweep_avx2<redraw>(s, n);
#endif
  sweep_scalar<redraw>(s, n);
}

}  // namespace

void sweep_spin_redraw(const SpinRedrawSweep& s, uint32_t n) { sweep<true>(s, n); }
void sweep_spin_redraw_scalar(const SpinRedrawSweep& s, uint32_t n) { sweep_scalar<true>(s, n); }
void sweep_free_motion(const SpinRedrawSweep& s, uint32_t n) { sweep<false>(s, n); }
void sweep_free_motion_scalar(const SpinRedrawSweep& s, uint32_t n) { sweep_scalar<false>(s, n); }

}  // namespace edbd
