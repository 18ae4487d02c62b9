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
EDBD_AVX2 __m256d halves(const double* lo, const double* hi) {
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(lo)), _mm_loadu_pd(hi), 1);
}
// Four quaternions (16 consecutive doubles, x y z w each) as columns, loaded by halves (fewer
// lane-crossing shuffles than transpose4).
EDBD_AVX2 void load_quats(const double* p, __m256d& x, __m256d& y, __m256d& z, __m256d& w) {
  const __m256d xy02 = halves(p, p + 8), xy13 = halves(p + 4, p + 12);
  const __m256d zw02 = halves(p + 2, p + 10), zw13 = halves(p + 6, p + 14);
  x = _mm256_unpacklo_pd(xy02, xy13), y = _mm256_unpackhi_pd(xy02, xy13);
  z = _mm256_unpacklo_pd(zw02, zw13), w = _mm256_unpackhi_pd(zw02, zw13);
}

// G groups of four particles in lanes, operated on together: the sweep's body is written once,
// and for G = 2 the two groups' dependency chains interleave instruction by instruction (the
// chain of one group is too long for the reorder window to overlap it with the next; G = 3 was
// no faster, its registers spill).
template <int G>
struct Lanes {
  __m256d v[G];
};
template <int G>
EDBD_AVX2 Lanes<G> splat(double x) {
  Lanes<G> r;
  for (int g = 0; g < G; ++g) r.v[g] = _mm256_set1_pd(x);
  return r;
}
#define EDBD_LANES_OP(op, intrinsic)                                                \
  template <int G>                                                                  \
  EDBD_AVX2 Lanes<G> operator op(Lanes<G> a, Lanes<G> b) {                          \
    for (int g = 0; g < G; ++g) a.v[g] = intrinsic(a.v[g], b.v[g]);                 \
    return a;                                                                       \
  }                                                                                 \
  template <int G>                                                                  \
  EDBD_AVX2 Lanes<G> operator op(double a, Lanes<G> b) { return splat<G>(a) op b; } \
  template <int G>                                                                  \
  EDBD_AVX2 Lanes<G> operator op(Lanes<G> a, double b) { return a op splat<G>(b); }
EDBD_LANES_OP(+, _mm256_add_pd)
EDBD_LANES_OP(-, _mm256_sub_pd)
EDBD_LANES_OP(*, _mm256_mul_pd)
#undef EDBD_LANES_OP

// Particles i0 .. i0 + 4G - 1, if all are swept: sweep_one's operations on their lanes, operand
// for operand (rotate_free's series branch, Eigen's quaternion product; each operator below is
// one vector instruction, grouped as written). Returns the lanes left to sweep_one, bit 4 g + l
// for lane l of group g: all of them if one is not swept, else those without rotation or with
// a rotation angle too large for the series.
template <bool redraw, int G>
__attribute__((target("avx2"))) unsigned sweep_lanes(const SpinRedrawSweep& s, uint32_t i0) {
  if (s.epoch != nullptr) {
    const __m256i due = _mm256_set1_epi64x(static_cast<long long>(s.index - (redraw ? 1 : 0)));
    for (int g = 0; g < G; ++g) {
      const __m256i e = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.epoch + i0 + 4 * g));
      if (_mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpeq_epi64(e, due))) != 0xF) return (1u << 4 * G) - 1;
    }
  }
  Kinematics* const k = s.kin + i0;
  double* const q = s.orientation[i0].coeffs().data();  // x y z w, 4 doubles per particle
  double* const w = &s.spin[i0].x();                    // 3 doubles per particle
  Lanes<G> t, bx, by, bz, bw, wx, wy, wz;
  for (int g = 0; g < G; ++g) {
    const Kinematics* kg = k + 4 * g;
    const __m256d t01 = _mm256_blend_pd(_mm256_broadcast_sd(&kg[0].local_time), _mm256_broadcast_sd(&kg[1].local_time), 0x2);
    const __m256d t23 = _mm256_blend_pd(_mm256_broadcast_sd(&kg[2].local_time), _mm256_broadcast_sd(&kg[3].local_time), 0x8);
    t.v[g] = _mm256_blend_pd(t01, t23, 0xC);
    load_quats(q + 16 * g, bx.v[g], by.v[g], bz.v[g], bw.v[g]);
    // The four spins are 12 consecutive doubles (x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3).
    const double* wg = w + 12 * g;
    const __m256d w0 = _mm256_loadu_pd(wg), w1 = _mm256_loadu_pd(wg + 4), w2 = _mm256_loadu_pd(wg + 8);
    const __m256d x0y0x2y2 = _mm256_blend_pd(w0, w1, 0xC), z0x1z2x3 = _mm256_permute2f128_pd(w0, w2, 0x21);
    const __m256d y1z1y3z3 = _mm256_blend_pd(w1, w2, 0xC);
    wx.v[g] = _mm256_blend_pd(x0y0x2y2, z0x1z2x3, 0xA), wy.v[g] = _mm256_shuffle_pd(x0y0x2y2, y1z1y3z3, 0x5);
    wz.v[g] = _mm256_blend_pd(z0x1z2x3, y1z1y3z3, 0xA);
  }

  const Lanes<G> dt = s.time - t, half_dt = 0.5 * dt;
  const Lanes<G> x2 = ((wx * wx + wy * wy) + wz * wz) * (half_dt * half_dt), x4 = x2 * x2;
  const Lanes<G> cos_x = (1.0 - x2 * cos_series[0]) + x4 * (cos_series[1] - x2 * cos_series[2]);
  const Lanes<G> sin_x_over_speed =
      half_dt * ((1.0 - x2 * sinc_series[0]) + x4 * (sinc_series[1] - x2 * sinc_series[2]));
  const Lanes<G> ax = sin_x_over_speed * wx, ay = sin_x_over_speed * wy, az = sin_x_over_speed * wz, aw = cos_x;
  Lanes<G> rx = (aw * bx + ay * bz) - (az * by - ax * bw);
  Lanes<G> ry = (aw * by + ay * bw) + (az * bx - ax * bz);
  Lanes<G> rz = (aw * bz - ay * bx) + (az * bw + ax * by);
  Lanes<G> rw = (aw * bw - ay * by) - (az * bz + ax * bx);
  const Lanes<G> f = 1.5 - 0.5 * ((rx * rx + rz * rz) + (ry * ry + rw * rw));
  rx = rx * f, ry = ry * f, rz = rz * f, rw = rw * f;

  // The series lanes are those with 0 < x2 < series_limit; the others go to the scalar code:
  // x2 >= series_limit (sin and cos), x2 == 0 (no rotation: q stays; also whenever dt == 0).
  unsigned left = 0;
  for (int g = 0; g < G; ++g) {
    const __m256d scalar = _mm256_or_pd(_mm256_cmp_pd(x2.v[g], _mm256_setzero_pd(), _CMP_NGT_UQ),
                                        _mm256_cmp_pd(x2.v[g], _mm256_set1_pd(series_limit), _CMP_NLT_UQ));
    left |= static_cast<unsigned>(_mm256_movemask_pd(scalar)) << 4 * g;
  }
  // Free flight on the particles' rows (x y z local_time) as they lie, then the new orientations.
  const __m256d time = _mm256_set1_pd(s.time);
  for (int g = 0; g < G; ++g) {
    __m256d quats[4] = {rx.v[g], ry.v[g], rz.v[g], rw.v[g]};
    transpose4(quats[0], quats[1], quats[2], quats[3]);
    for (int l = 0; l < 4; ++l) {
      if (left >> (4 * g + l) & 1u) continue;
      Kinematics& kl = k[4 * g + l];
      const __m256d dt_l = _mm256_sub_pd(time, _mm256_broadcast_sd(&kl.local_time));
      const __m256d p = _mm256_add_pd(_mm256_load_pd(&kl.position.x()), _mm256_mul_pd(_mm256_load_pd(&kl.velocity.x()), dt_l));
      _mm256_store_pd(&kl.position.x(), _mm256_blend_pd(p, time, 0x8));
      _mm256_storeu_pd(q + 4 * (4 * g + l), quats[l]);
    }
  }
  if constexpr (redraw) {
    for (int g = 0; g < G; ++g) {
      const uint32_t ig = i0 + 4 * g;
      const __m256d width = _mm256_sqrt_pd(_mm256_div_pd(_mm256_set1_pd(s.kT), _mm256_loadu_pd(s.inertia + ig)));
      const double* z = s.normals + 3 * std::size_t{ig};
      double* wg = w + 12 * g;
      const unsigned lanes = left >> 4 * g & 0xFu;
      if (lanes == 0) {  // spin c of lane l = width_l z_(3 l + c): the widths spread as the spins lie
        _mm256_storeu_pd(wg, _mm256_mul_pd(_mm256_permute4x64_pd(width, 0x40), _mm256_loadu_pd(z)));
        _mm256_storeu_pd(wg + 4, _mm256_mul_pd(_mm256_permute4x64_pd(width, 0xA5), _mm256_loadu_pd(z + 4)));
        _mm256_storeu_pd(wg + 8, _mm256_mul_pd(_mm256_permute4x64_pd(width, 0xFE), _mm256_loadu_pd(z + 8)));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(s.epoch + ig), _mm256_set1_epi64x(static_cast<long long>(s.index)));
        continue;
      }
      alignas(32) double wd[4];
      _mm256_store_pd(wd, width);
      for (unsigned l = 0; l < 4; ++l) {
        if (lanes >> l & 1u) continue;
        for (int c = 0; c < 3; ++c) wg[3 * l + c] = wd[l] * z[3 * l + c];
        s.epoch[ig + l] = s.index;
      }
    }
  }
  return left;
}

// Groups of eight particles (two interleaved groups of four), then one of four, then one by one.
template <bool redraw>
__attribute__((target("avx2"))) void sweep_avx2(const SpinRedrawSweep& s, uint32_t n) {
  uint32_t i = 0;
  const auto rest = [&](unsigned left, uint32_t lanes) {
    for (uint32_t l = 0; l < lanes; ++l)
      if (left >> l & 1u) sweep_one<redraw>(s, i + l);
  };
  for (; i + 8 <= n; i += 8) rest(sweep_lanes<redraw, 2>(s, i), 8);
  for (; i + 4 <= n; i += 4) rest(sweep_lanes<redraw, 1>(s, i), 4);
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
