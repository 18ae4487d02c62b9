// Variants of the batched contact-time kernel (contact_kernel.hpp). This file is compiled with
// -fno-trapping-math (floating-point values unchanged; it lets the compiler evaluate both arms
// of the selects below, i.e. vectorise) and -Wno-psabi (the lane templates below pass vectors
// between always-inlined functions: no call, no ABI), see src/CMakeLists.txt.
#include "core/contact_kernel.hpp"

#include <cmath>
#include <cstddef>

#include "core/box.hpp"
#include "core/prediction.hpp"

#include "core/vector_intrinsics.hpp"

namespace edbd {

namespace {

// The contact-time arithmetic, written once for every variant: templates of a lane type V, one
// double (SSE2: the loop of contact_times_body is vectorised) or a GCC vector of doubles, whose
// +, -, *, /, comparisons and selects act lane by lane with the scalar IEEE operations. The
// templates carry no target: always inlined into a kernel, they are compiled for its instruction
// set (AVX2: 4 lanes and blends, AVX-512F: 8 lanes and mask registers).
inline double lane_sqrt(double x) { return std::sqrt(x); }
#if defined(__x86_64__) && defined(__GNUC__)
using Lanes4 = double __attribute__((vector_size(32)));
using Lanes8 = double __attribute__((vector_size(64)));
// Not always_inline: GCC would inline them first into the templates, which have no target, and
// refuse; they are inlined into the kernels with the templates (objdump: no calls).
__attribute__((target("avx2"))) inline Lanes4 lane_sqrt(Lanes4 x) { return _mm256_sqrt_pd(x); }
__attribute__((target("avx512f"))) inline Lanes8 lane_sqrt(Lanes8 x) { return _mm512_sqrt_pd(x); }
#endif

// x in every lane (lane by lane: GCC makes the one broadcast instruction of it).
template <class V>
[[gnu::always_inline]] inline V broadcast(double x) {
  V v;
  for (std::size_t l = 0; l < sizeof(V) / sizeof(double); ++l) v[l] = x;
  return v;
}
template <>
inline double broadcast<double>(double x) {
  return x;
}
// Box::nearby_image of one component.
template <class V>
[[gnu::always_inline]] inline V nearby_image(V d, double edge, double half) {
  d = d > half ? d - edge : d;
  return d < -half ? d + edge : d;
}
// (a0 b0 + a1 b1) + a2 b2, the order of Eigen's 3-vector dot product.
template <class V>
[[gnu::always_inline]] inline V dot(V a0, V a1, V a2, V b0, V b1, V b2) {
  return (a0 * b0 + a1 * b1) + a2 * b2;
}

// The columns of candidate records (x, y, z, local time, velocity, radius), or of probes.
template <class V>
struct RecordLanes {
  V x, y, z, t, vx, vy, vz, a;
};
template <class V>
[[gnu::always_inline]] inline RecordLanes<V> probe_lanes(const ContactProbe& p) {
  return {broadcast<V>(p.position.x()), broadcast<V>(p.position.y()), broadcast<V>(p.position.z()),
          broadcast<V>(p.now),          broadcast<V>(p.velocity.x()), broadcast<V>(p.velocity.y()),
          broadcast<V>(p.velocity.z()), broadcast<V>(p.radius)};
}

// predict_collision's time of probes p and candidates q (after q's free flight to p.t unless
// all_at_now), lane by lane: b = dr.dv, c = |dr|^2 - sigma^2, disc = b^2 - |dv|^2 c.
template <bool all_at_now, class V>
[[gnu::always_inline]] inline V contact_times(RecordLanes<V> q, const RecordLanes<V>& p, double edge) {
  if constexpr (!all_at_now) {
    const V dt = p.t - q.t;  // free flight to now (Simulation::advance)
    q.x = q.x + q.vx * dt, q.y = q.y + q.vy * dt, q.z = q.z + q.vz * dt;
  }
  const double half = 0.5 * edge;
  const V dx = nearby_image(p.x - q.x, edge, half), dy = nearby_image(p.y - q.y, edge, half),
          dz = nearby_image(p.z - q.z, edge, half);
  const V ux = p.vx - q.vx, uy = p.vy - q.vy, uz = p.vz - q.vz, sigma = p.a + q.a;
  const V b = dot(dx, dy, dz, ux, uy, uz), c = dot(dx, dy, dz, dx, dy, dz) - sigma * sigma;
  const V disc = b * b - dot(ux, uy, uz, ux, uy, uz) * c;
  const V root = c / (lane_sqrt(disc < 0.0 ? 0.0 : disc) - b);  // = c/(-b + sqrt(disc))
  const V tk = disc < 0.0 ? infinity : root;
  return b >= 0.0 ? infinity : c <= 0.0 ? 0.0 : tk;
}

// The scalar variant: the candidates' records gathered into columns, then one loop.
template <bool all_at_now>
[[gnu::always_inline]] inline void contact_times_body(const Kinematics* kin, const uint32_t* ids,
                                                      uint32_t count, const ContactProbe& p,
                                                      double* tau) {
  double x[contact_batch], y[contact_batch], z[contact_batch], t[contact_batch];
  double vx[contact_batch], vy[contact_batch], vz[contact_batch], a[contact_batch];
  for (uint32_t k = 0; k < count; ++k) {  // gather (not vectorisable: records)
    const Kinematics& q = kin[ids[k]];
    x[k] = q.position.x(), y[k] = q.position.y(), z[k] = q.position.z(), t[k] = q.local_time;
    vx[k] = q.velocity.x(), vy[k] = q.velocity.y(), vz[k] = q.velocity.z(), a[k] = q.radius;
  }
  const RecordLanes<double> probe = probe_lanes<double>(p);
  for (uint32_t k = 0; k < count; ++k)
    tau[k] = contact_times<all_at_now>(RecordLanes<double>{x[k], y[k], z[k], t[k], vx[k], vy[k], vz[k], a[k]}, probe,
                                       p.box_edge);
}

void contact_times_at_now_sse2(const Kinematics* kin, const uint32_t* ids, uint32_t count,
                               const ContactProbe& p, double* tau) {
  contact_times_body<true>(kin, ids, count, p, tau);
}

EarliestContact earliest_contact_sse2(const Kinematics* kin, const uint32_t* ids, uint32_t count,
                                      const ContactProbe& p, double deadline) {
  EarliestContact best{deadline, count};
  double tau[contact_batch];
  for (uint32_t first = 0; first < count; first += contact_batch) {
    const uint32_t m = count - first < contact_batch ? count - first : contact_batch;
    contact_times_body<false>(kin, ids + first, m, p, tau);
    for (uint32_t k = 0; k < m; ++k)
      if (tau[k] < best.tau) best = {tau[k], first + k};
  }
  return best;
}

// near_candidates' test of one pair, float ops in the order of the AVX2 variant: false when it
// cannot touch before the records' deadline.
inline float image_distance(float a, float b, float edge) {
  const float d = std::fabs(a - b), e = std::fabs(d - edge);
  return e < d ? e : d;
}
inline bool near_keeps(const NearRecord& p, const NearRecord& q, float edge) {
  const float mx = image_distance(p.x, q.x, edge), my = image_distance(p.y, q.y, edge),
              mz = image_distance(p.z, q.z, edge), r = p.reach + q.reach;
  return !((mx * mx + my * my) + mz * mz > r * r);
}

NearCandidates near_candidates_sse2(const NearRecord* near, const uint32_t* ids, uint32_t count, uint32_t self,
                                    float edge, uint32_t* kept_self, uint32_t* kept) {
  NearCandidates c{0, 0};
  for (uint32_t k = 0; k < count; ++k) {
    const uint32_t j = ids[k];
    if (j <= self) continue;
    ++c.considered;
    if (near_keeps(near[self], near[j], edge)) kept_self[c.kept] = self, kept[c.kept++] = j;
  }
  return c;
}

uint32_t near_pairs_sse2(const NearRecord* near, const uint32_t* first, const uint32_t* second, uint32_t count,
                         float edge, uint32_t* kept_first, uint32_t* kept_second) {
  uint32_t kept = 0;
  for (uint32_t k = 0; k < count; ++k)
    if (near_keeps(near[first[k]], near[second[k]], edge)) kept_first[kept] = first[k], kept_second[kept++] = second[k];
  return kept;
}

void pair_times_at_now_sse2(const Kinematics* kin, const uint32_t* first, const uint32_t* second, uint32_t count,
                            double box_edge, double* tau) {
  for (uint32_t k = 0; k < count; ++k) {
    const Kinematics& p = kin[first[k]];
    contact_times_body<true>(kin, second + k, 1, {p.position, p.velocity, p.radius, p.local_time, box_edge}, tau + k);
  }
}

// redraw_records of particle i, scalar; o.within_budget is updated only while true.
inline void redraw_record(const RedrawParticles& p, uint32_t i, NearRecord* near, double* exit_time, uint32_t* partner,
                          RedrawOutcome& o) {
  const Kinematics& k = p.kin[i];
  const double deadline = p.horizon - p.now;
  if (near) {
    const double swept = swept_length(k, deadline);
    near[i] = near_record(k, swept, deadline, p.box_edge);
    if (o.within_budget) {
      const Vec3 &r = k.position, &c = p.reference[i];
      const double extent = std::max({std::fabs(r.x()), std::fabs(r.y()), std::fabs(r.z()), std::fabs(c.x()),
                                      std::fabs(c.y()), std::fabs(c.z())});
      o.within_budget = within_gap_budget(p.budget[i], swept, Box(p.box_edge).nearby_image(r - c).squaredNorm(), extent,
                                          near[i].reach < std::numeric_limits<float>::infinity(), p.box_edge);
    }
  }
  double t = list_exit_time(k.position - p.centre[i].centre, k.velocity, p.exit_radius, deadline);
  partner[i] = p.exit_id;
  if (!(p.now + t < p.horizon)) t = deadline, partner[i] = p.none;
  exit_time[i] = t;
  o.latest = std::max(o.latest, t);
}

RedrawOutcome redraw_records_sse2(const RedrawParticles& p, uint32_t count, NearRecord* near, double* exit_time,
                                  uint32_t* partner) {
  RedrawOutcome o{0.0, near && p.reference};
  for (uint32_t i = 0; i < count; ++i) redraw_record(p, i, near, exit_time, partner, o);
  return o;
}

#if defined(__x86_64__) && defined(__GNUC__)
#define EDBD_HAVE_AVX2_VARIANT 1
#define EDBD_AVX2 __attribute__((target("avx2"), always_inline)) inline
// Rows r[0..3] -> columns c0..c3 of a 4 x 4 block.
EDBD_AVX2 void transpose_avx2(const __m256d (&r)[4], Lanes4& c0, Lanes4& c1, Lanes4& c2, Lanes4& c3) {
  const __m256d t0 = _mm256_unpacklo_pd(r[0], r[1]), t1 = _mm256_unpackhi_pd(r[0], r[1]);
  const __m256d t2 = _mm256_unpacklo_pd(r[2], r[3]), t3 = _mm256_unpackhi_pd(r[2], r[3]);
  c0 = _mm256_permute2f128_pd(t0, t2, 0x20), c2 = _mm256_permute2f128_pd(t0, t2, 0x31);
  c1 = _mm256_permute2f128_pd(t1, t3, 0x20), c3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// The columns of four records q[0..3] (x0..x3, y0..y3, ...): loaded whole (two 32-byte halves
// each) and transposed.
EDBD_AVX2 RecordLanes<Lanes4> record_lanes(const Kinematics* const (&q)[4]) {
  __m256d lo[4], hi[4];
  for (int l = 0; l < 4; ++l) {
    lo[l] = _mm256_load_pd(&q[l]->position.x());  // x, y, z, local time
    hi[l] = _mm256_load_pd(&q[l]->velocity.x());  // vx, vy, vz, radius
  }
  RecordLanes<Lanes4> r;
  transpose_avx2(lo, r.x, r.y, r.z, r.t);
  transpose_avx2(hi, r.vx, r.vy, r.vz, r.a);
  return r;
}

// Candidates k .. k+W-1; past the end, candidate ids[0] fills the lanes (results unused).
template <uint32_t W>
[[gnu::always_inline]] inline void block_records(const Kinematics* kin, const uint32_t* ids, uint32_t count,
                                                 uint32_t k, const Kinematics* (&q)[W]) {
  for (uint32_t l = 0; l < W; ++l) q[l] = kin + ids[k + l < count ? k + l : 0];
}

__attribute__((target("avx2"))) void contact_times_at_now_avx2(const Kinematics* kin, const uint32_t* ids,
                                                               uint32_t count, const ContactProbe& p,
                                                               double* tau) {
  const RecordLanes<Lanes4> probe = probe_lanes<Lanes4>(p);
  for (uint32_t k = 0; k < count; k += 4) {
    const Kinematics* q[4];
    block_records(kin, ids, count, k, q);
    alignas(32) double out[4];
    _mm256_store_pd(out, contact_times<true>(record_lanes(q), probe, p.box_edge));
    for (uint32_t l = 0; l < 4 && k + l < count; ++l) tau[k + l] = out[l];
  }
}

// Per lane the first strict minimum (earlier blocks first), then the smallest index among the
// lanes' equal minima: the first minimum in list order.
__attribute__((target("avx2"))) EarliestContact earliest_contact_avx2(const Kinematics* kin, const uint32_t* ids,
                                                                      uint32_t count, const ContactProbe& p,
                                                                      double deadline) {
  const RecordLanes<Lanes4> probe = probe_lanes<Lanes4>(p);
  __m256d best = _mm256_set1_pd(deadline), index = _mm256_set1_pd(static_cast<double>(count));
  __m256d lane = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
  const __m256d four = _mm256_set1_pd(4.0), end = _mm256_set1_pd(static_cast<double>(count));
  const __m256d inf = _mm256_set1_pd(infinity);
  for (uint32_t k = 0; k < count; k += 4, lane = _mm256_add_pd(lane, four)) {
    const Kinematics* q[4];
    block_records(kin, ids, count, k, q);
    __m256d tk = contact_times<false>(record_lanes(q), probe, p.box_edge);
    tk = _mm256_blendv_pd(tk, inf, _mm256_cmp_pd(lane, end, _CMP_GE_OQ));  // past the end
    const __m256d earlier = _mm256_cmp_pd(tk, best, _CMP_LT_OQ);
    best = _mm256_blendv_pd(best, tk, earlier);
    index = _mm256_blendv_pd(index, lane, earlier);
  }
  alignas(32) double b[4], x[4];
  _mm256_store_pd(b, best);
  _mm256_store_pd(x, index);
  EarliestContact e{b[0], static_cast<uint32_t>(x[0])};
  for (int l = 1; l < 4; ++l)
    if (b[l] < e.tau || (b[l] == e.tau && static_cast<uint32_t>(x[l]) < e.index)) e = {b[l], static_cast<uint32_t>(x[l])};
  return e;
}

__attribute__((target("avx2"))) void pair_times_at_now_avx2(const Kinematics* kin, const uint32_t* first,
                                                            const uint32_t* second, uint32_t count, double box_edge,
                                                            double* tau) {
  for (uint32_t k = 0; k < count; k += 4) {
    const Kinematics *p[4], *q[4];
    block_records(kin, first, count, k, p);
    block_records(kin, second, count, k, q);
    _mm256_storeu_pd(tau + k, contact_times<true>(record_lanes(q), record_lanes(p), box_edge));
  }
}

// near_keeps in 8 lanes: the 16-byte records of 8 candidates are loaded whole and transposed; the
// kept lanes are moved to the front (lanes_of[mask]: the set bits' lane numbers, one per byte) and
// all 8 stored, without a branch.
struct LanesOfMask {
  uint64_t lanes[256];
};
constexpr LanesOfMask lanes_of_mask() {
  LanesOfMask t{};
  for (unsigned mask = 0; mask < 256; ++mask)
    for (unsigned l = 0, m = 0; l < 8; ++l)
      if (mask >> l & 1) t.lanes[mask] |= uint64_t{l} << (8 * m++);
  return t;
}
alignas(64) constexpr LanesOfMask lanes_of = lanes_of_mask();

EDBD_AVX2 __m256 image_distance_avx2(__m256 a, __m256 b, __m256 edge, __m256 sign) {
  const __m256 d = _mm256_andnot_ps(sign, _mm256_sub_ps(a, b));
  return _mm256_min_ps(_mm256_andnot_ps(sign, _mm256_sub_ps(d, edge)), d);  // e < d ? e : d
}
// The columns of the records of 8 particles, or of one broadcast.
struct NearLanes {
  __m256 x, y, z, reach;
};
EDBD_AVX2 NearLanes near_lanes(const NearRecord* near, __m256i id) {
  alignas(32) uint32_t j[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(j), id);
  __m256 r[4];  // records l and l + 4
  for (int l = 0; l < 4; ++l)
    r[l] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(&near[j[l]].x)), _mm_load_ps(&near[j[l + 4]].x), 1);
  const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
  const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
  return {_mm256_shuffle_ps(t0, t2, 0x44), _mm256_shuffle_ps(t0, t2, 0xEE), _mm256_shuffle_ps(t1, t3, 0x44),
          _mm256_shuffle_ps(t1, t3, 0xEE)};
}
// near_keeps lane by lane (all bits set where kept).
EDBD_AVX2 __m256 near_keeps_avx2(const NearLanes& p, const NearLanes& q, __m256 edge) {
  const __m256 sign = _mm256_set1_ps(-0.0f);
  const __m256 mx = image_distance_avx2(p.x, q.x, edge, sign), my = image_distance_avx2(p.y, q.y, edge, sign);
  const __m256 mz = image_distance_avx2(p.z, q.z, edge, sign), reach = _mm256_add_ps(p.reach, q.reach);
  const __m256 d2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(mx, mx), _mm256_mul_ps(my, my)), _mm256_mul_ps(mz, mz));
  return _mm256_cmp_ps(d2, _mm256_mul_ps(reach, reach), _CMP_NGT_UQ);
}
// The pairs (a, b) of the lanes set in keep, moved to the front and stored (all 8 lanes); returns
// how many.
EDBD_AVX2 uint32_t store_kept(__m256 keep, __m256i a, __m256i b, uint32_t* kept_a, uint32_t* kept_b) {
  const auto mask = static_cast<unsigned>(_mm256_movemask_ps(keep));
  const __m256i front = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(lanes_of.lanes[mask])));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(kept_a), _mm256_permutevar8x32_epi32(a, front));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(kept_b), _mm256_permutevar8x32_epi32(b, front));
  return static_cast<uint32_t>(__builtin_popcount(mask));
}
// The lanes of the 8 entries from k on (ids 0 past the end).
EDBD_AVX2 __m256i valid_lanes(uint32_t count, uint32_t k) {
  const int left = static_cast<int>(count - k < 8 ? count - k : 8);
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(left), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}
EDBD_AVX2 __m256i load_ids(const uint32_t* ids, __m256i valid) {
  return _mm256_maskload_epi32(reinterpret_cast<const int*>(ids), valid);
}

__attribute__((target("avx2"))) NearCandidates near_candidates_avx2(const NearRecord* near, const uint32_t* ids,
                                                                    uint32_t count, uint32_t self, float box_edge,
                                                                    uint32_t* kept_self, uint32_t* kept) {
  const NearRecord& r = near[self];
  const NearLanes p{_mm256_set1_ps(r.x), _mm256_set1_ps(r.y), _mm256_set1_ps(r.z), _mm256_set1_ps(r.reach)};
  const __m256 edge = _mm256_set1_ps(box_edge);
  const __m256i me = _mm256_set1_epi32(static_cast<int>(self));
  NearCandidates c{0, 0};
  for (uint32_t k = 0; k < count; k += 8) {
    const __m256i valid = valid_lanes(count, k), id = load_ids(ids + k, valid);
    const __m256 later = _mm256_castsi256_ps(_mm256_and_si256(valid, _mm256_cmpgt_epi32(id, me)));
    c.kept += store_kept(_mm256_and_ps(later, near_keeps_avx2(p, near_lanes(near, id), edge)), me, id, kept_self + c.kept,
                         kept + c.kept);
    c.considered += static_cast<uint32_t>(__builtin_popcount(static_cast<unsigned>(_mm256_movemask_ps(later))));
  }
  return c;
}

__attribute__((target("avx2"))) uint32_t near_pairs_avx2(const NearRecord* near, const uint32_t* first,
                                                         const uint32_t* second, uint32_t count, float box_edge,
                                                         uint32_t* kept_first, uint32_t* kept_second) {
  const __m256 edge = _mm256_set1_ps(box_edge);
  uint32_t kept = 0;
  for (uint32_t k = 0; k < count; k += 8) {
    const __m256i valid = valid_lanes(count, k), i = load_ids(first + k, valid), j = load_ids(second + k, valid);
    const __m256 keep = _mm256_and_ps(_mm256_castsi256_ps(valid), near_keeps_avx2(near_lanes(near, i), near_lanes(near, j), edge));
    kept += store_kept(keep, i, j, kept_first + kept, kept_second + kept);
  }
  return kept;
}

// Columns of the 3-vectors v[0..3] (x0..x3, y0..y3, z0..z3): three unaligned loads, blends and
// lane permutations.
EDBD_AVX2 void vec3_lanes(const Vec3* v, Lanes4& x, Lanes4& y, Lanes4& z) {
  const double* d = v->data();
  const __m256d m0 = _mm256_loadu_pd(d), m1 = _mm256_loadu_pd(d + 4), m2 = _mm256_loadu_pd(d + 8);
  x = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(m0, m2, 0b0010), m1, 0b0100), _MM_SHUFFLE(1, 2, 3, 0));
  y = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(m0, m1, 0b1001), m2, 0b0100), _MM_SHUFFLE(2, 3, 0, 1));
  z = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(m0, m1, 0b0010), m2, 0b1001), _MM_SHUFFLE(3, 0, 1, 2));
}
EDBD_AVX2 __m256d abs_avx2(__m256d x) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x); }

// redraw_record in 4 lanes, particles i .. i+3: the operations of near_record, within_gap_budget
// and list_exit_time, in their order.
__attribute__((target("avx2"))) RedrawOutcome redraw_records_avx2(const RedrawParticles& p, uint32_t count,
                                                                  NearRecord* near, double* exit_time,
                                                                  uint32_t* partner) {
  const double deadline_1 = p.horizon - p.now;
  const __m256d deadline = _mm256_set1_pd(deadline_1), now = _mm256_set1_pd(p.now), horizon = _mm256_set1_pd(p.horizon);
  const double box_edge = p.box_edge, half_edge = 0.5 * box_edge;
  const __m256d edge = _mm256_set1_pd(box_edge), half = _mm256_set1_pd(half_edge), zero = _mm256_setzero_pd();
  const __m256d inf = _mm256_set1_pd(infinity), radius2 = _mm256_set1_pd(p.exit_radius * p.exit_radius);
  const __m256d sign = _mm256_set1_pd(-0.0);
  // near_record's bounds that do not depend on the particle
  using namespace near_margin;
  const bool bounds = deadline_1 >= min_deadline && deadline_1 <= max_deadline && p.box_edge <= max_length;
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(bounds ? -1 : 0));
  RedrawOutcome o{0.0, near && p.reference};
  __m256d latest = zero;
  bool within = o.within_budget;
  uint32_t i = 0;
  for (; i + 4 <= count; i += 4) {
    const Kinematics* const q[4] = {p.kin + i, p.kin + i + 1, p.kin + i + 2, p.kin + i + 3};
    const RecordLanes<Lanes4> r = record_lanes(q);
    const __m256d speed2 = dot(r.vx, r.vy, r.vz, r.vx, r.vy, r.vz);
    if (near) {
      const __m256d s = _mm256_mul_pd(_mm256_mul_pd(_mm256_sqrt_pd(speed2), _mm256_set1_pd(swept_up)), deadline);
      const __m256d extent_r = _mm256_max_pd(_mm256_max_pd(abs_avx2(r.x), abs_avx2(r.y)), abs_avx2(r.z));
      const __m256d e = _mm256_add_pd(
          _mm256_mul_pd(_mm256_add_pd(_mm256_add_pd(r.a, s), _mm256_div_pd(_mm256_mul_pd(s, s), _mm256_add_pd(r.a, r.a))),
                        _mm256_set1_pd(reach_up)),
          _mm256_mul_pd(_mm256_set1_pd(reach_absolute), _mm256_add_pd(extent_r, half)));
      __m256d bounded = _mm256_and_pd(all, _mm256_cmp_pd(r.a, _mm256_set1_pd(min_radius), _CMP_GE_OQ));
      bounded = _mm256_and_pd(bounded, _mm256_cmp_pd(extent_r, _mm256_set1_pd(max_length), _CMP_LE_OQ));
      bounded = _mm256_and_pd(bounded, _mm256_cmp_pd(e, _mm256_set1_pd(max_length), _CMP_LE_OQ));
      __m128 cx = _mm256_cvtpd_ps(r.x), cy = _mm256_cvtpd_ps(r.y), cz = _mm256_cvtpd_ps(r.z);
      __m128 reach = _mm_blendv_ps(_mm_set1_ps(std::numeric_limits<float>::infinity()), _mm256_cvtpd_ps(e),
                                   _mm256_cvtpd_ps(bounded));  // a set lane converts to a NaN: sign bit set
      _MM_TRANSPOSE4_PS(cx, cy, cz, reach);
      _mm_store_ps(&near[i].x, cx), _mm_store_ps(&near[i + 1].x, cy), _mm_store_ps(&near[i + 2].x, cz);
      _mm_store_ps(&near[i + 3].x, reach);
      if (within) {
        Lanes4 cx2, cy2, cz2;
        vec3_lanes(p.reference + i, cx2, cy2, cz2);
        const __m256d extent =
            _mm256_max_pd(extent_r, _mm256_max_pd(_mm256_max_pd(abs_avx2(cx2), abs_avx2(cy2)), abs_avx2(cz2)));
        const Lanes4 dx = nearby_image(r.x - cx2, box_edge, half_edge);
        const Lanes4 dy = nearby_image(r.y - cy2, box_edge, half_edge);
        const Lanes4 dz = nearby_image(r.z - cz2, box_edge, half_edge);
        const __m256d d2 = dot(dx, dy, dz, dx, dy, dz), budget = _mm256_loadu_pd(p.budget + i);
        const __m256d room = _mm256_sub_pd(
            _mm256_mul_pd(_mm256_sub_pd(budget, _mm256_mul_pd(_mm256_set1_pd(budget_absolute), _mm256_add_pd(extent, edge))),
                          _mm256_set1_pd(budget_down)),
            s);
        __m256d ok = _mm256_and_pd(bounded, _mm256_cmp_pd(room, zero, _CMP_GE_OQ));
        ok = _mm256_and_pd(ok, _mm256_cmp_pd(d2, _mm256_mul_pd(_mm256_mul_pd(room, room), _mm256_set1_pd(budget_down)),
                                             _CMP_LE_OQ));
        ok = _mm256_or_pd(ok, _mm256_cmp_pd(budget, inf, _CMP_NLT_UQ));  // !(budget < infinity)
        within = _mm256_movemask_pd(ok) == 0xF;
      }
    }
    // list_exit_time of d = position - centre
    Lanes4 cx, cy, cz;
    vec3_lanes(&p.centre[i].centre, cx, cy, cz);
    const Lanes4 dx = r.x - cx, dy = r.y - cy, dz = r.z - cz;
    const __m256d d2 = dot(dx, dy, dz, dx, dy, dz);
    const __m256d inside = _mm256_cmp_pd(
        _mm256_mul_pd(_mm256_set1_pd(2.0), _mm256_add_pd(d2, _mm256_mul_pd(_mm256_mul_pd(speed2, deadline), deadline))),
        radius2, _CMP_LT_OQ);
    const __m256d never = _mm256_or_pd(_mm256_cmp_pd(speed2, zero, _CMP_EQ_OQ), inside);
    const __m256d b = dot(dx, dy, dz, r.vx, r.vy, r.vz);
    const __m256d c = _mm256_min_pd(_mm256_sub_pd(d2, radius2), zero);  // std::min(0.0, x): x < 0 ? x : 0
    const __m256d root = _mm256_sqrt_pd(_mm256_sub_pd(_mm256_mul_pd(b, b), _mm256_mul_pd(speed2, c)));
    __m256d t = _mm256_blendv_pd(_mm256_div_pd(_mm256_sub_pd(root, b), speed2),
                                 _mm256_div_pd(_mm256_xor_pd(c, sign), _mm256_add_pd(b, root)),
                                 _mm256_cmp_pd(b, zero, _CMP_GT_OQ));
    t = _mm256_blendv_pd(t, inf, never);
    const __m256d exits = _mm256_cmp_pd(_mm256_add_pd(now, t), horizon, _CMP_LT_OQ);
    t = _mm256_blendv_pd(deadline, t, exits);
    _mm256_storeu_pd(exit_time + i, t);
    const auto mask = static_cast<unsigned>(_mm256_movemask_pd(exits));
    for (uint32_t l = 0; l < 4; ++l) partner[i + l] = mask >> l & 1 ? p.exit_id : p.none;
    latest = _mm256_max_pd(latest, t);
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, latest);
  o.within_budget = within;
  for (double x : lanes) o.latest = std::max(o.latest, x);
  for (; i < count; ++i) redraw_record(p, i, near, exit_time, partner, o);
  return o;
}

// The AVX-512 variant: 8 candidates per vector (a 64-byte record is one zmm register),
// contact_times in 8 lanes, masked tails. AVX-512F only.
#define EDBD_HAVE_AVX512_VARIANT 1
#define EDBD_AVX512 __attribute__((target("avx512f"), always_inline)) inline
// The columns of eight records q[0..7]: 256-bit halves of records l and l + 2 side by side, then
// the 4 x 4 transposes of both halves at once.
EDBD_AVX512 void transpose8(const __m512d (&r)[4], Lanes8& c0, Lanes8& c1, Lanes8& c2, Lanes8& c3) {
  // r[0] = q0 | q2, r[1] = q1 | q3, r[2] = q4 | q6, r[3] = q5 | q7 (four doubles of each)
  const __m512d t0 = _mm512_unpacklo_pd(r[0], r[1]), t1 = _mm512_unpackhi_pd(r[0], r[1]);  // x0 x1 z0 z1 x2 x3 z2 z3
  const __m512d t2 = _mm512_unpacklo_pd(r[2], r[3]), t3 = _mm512_unpackhi_pd(r[2], r[3]);
  c0 = _mm512_shuffle_f64x2(t0, t2, 0x88), c2 = _mm512_shuffle_f64x2(t0, t2, 0xDD);
  c1 = _mm512_shuffle_f64x2(t1, t3, 0x88), c3 = _mm512_shuffle_f64x2(t1, t3, 0xDD);
}
EDBD_AVX512 __m512d halves(const double* a, const double* b) {
  return _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(a)), _mm256_load_pd(b), 1);
}
EDBD_AVX512 RecordLanes<Lanes8> record_lanes(const Kinematics* const (&q)[8]) {
  constexpr int row[4][2] = {{0, 2}, {1, 3}, {4, 6}, {5, 7}};
  __m512d lo[4], hi[4];
  for (int m = 0; m < 4; ++m) {
    lo[m] = halves(&q[row[m][0]]->position.x(), &q[row[m][1]]->position.x());  // x, y, z, local time
    hi[m] = halves(&q[row[m][0]]->velocity.x(), &q[row[m][1]]->velocity.x());  // vx, vy, vz, radius
  }
  RecordLanes<Lanes8> r;
  transpose8(lo, r.x, r.y, r.z, r.t);
  transpose8(hi, r.vx, r.vy, r.vz, r.a);
  return r;
}
// Candidates k .. k+7 (past the end, ids[0]) and the mask of those before the end.
EDBD_AVX512 __mmask8 block_records8(const Kinematics* kin, const uint32_t* ids, uint32_t count, uint32_t k,
                                    const Kinematics* (&q)[8]) {
  block_records(kin, ids, count, k, q);
  return static_cast<__mmask8>(count - k >= 8 ? 0xFF : (1u << (count - k)) - 1);
}

__attribute__((target("avx512f"))) void contact_times_at_now_avx512(const Kinematics* kin, const uint32_t* ids,
                                                                    uint32_t count, const ContactProbe& p,
                                                                    double* tau) {
  const RecordLanes<Lanes8> probe = probe_lanes<Lanes8>(p);
  for (uint32_t k = 0; k < count; k += 8) {
    const Kinematics* q[8];
    const __mmask8 valid = block_records8(kin, ids, count, k, q);
    _mm512_mask_storeu_pd(tau + k, valid, contact_times<true>(record_lanes(q), probe, p.box_edge));
  }
}

// As earliest_contact_avx2: per lane the first strict minimum, then the smallest index among the
// lanes' equal minima.
__attribute__((target("avx512f"))) EarliestContact earliest_contact_avx512(const Kinematics* kin, const uint32_t* ids,
                                                                           uint32_t count, const ContactProbe& p,
                                                                           double deadline) {
  const RecordLanes<Lanes8> probe = probe_lanes<Lanes8>(p);
  __m512d best = _mm512_set1_pd(deadline);
  __m512i index = _mm512_set1_epi64(count), lane = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7);
  const __m512i eight = _mm512_set1_epi64(8);
  for (uint32_t k = 0; k < count; k += 8, lane = _mm512_add_epi64(lane, eight)) {
    const Kinematics* q[8];
    const __mmask8 valid = block_records8(kin, ids, count, k, q);
    const __m512d tk = contact_times<false>(record_lanes(q), probe, p.box_edge);
    const __mmask8 earlier = _mm512_mask_cmp_pd_mask(valid, tk, best, _CMP_LT_OQ);
    best = _mm512_mask_mov_pd(best, earlier, tk);
    index = _mm512_mask_mov_epi64(index, earlier, lane);
  }
  const double tau = _mm512_reduce_min_pd(best);
  if (!(tau < deadline)) return {deadline, count};
  const __mmask8 at = _mm512_cmp_pd_mask(best, _mm512_set1_pd(tau), _CMP_EQ_OQ);
  return {tau, static_cast<uint32_t>(_mm512_mask_reduce_min_epi64(at, index))};
}

__attribute__((target("avx512f"))) void pair_times_at_now_avx512(const Kinematics* kin, const uint32_t* first,
                                                                 const uint32_t* second, uint32_t count,
                                                                 double box_edge, double* tau) {
  for (uint32_t k = 0; k < count; k += 8) {
    const Kinematics *p[8], *q[8];
    const __mmask8 valid = block_records8(kin, first, count, k, p);
    block_records8(kin, second, count, k, q);
    _mm512_mask_storeu_pd(tau + k, valid, contact_times<true>(record_lanes(q), record_lanes(p), box_edge));
  }
}
#endif

const ContactKernels sse2_kernels{"sse2", contact_times_at_now_sse2, earliest_contact_sse2,
                                  near_candidates_sse2, near_pairs_sse2, pair_times_at_now_sse2,
                                  redraw_records_sse2};
#ifdef EDBD_HAVE_AVX2_VARIANT
const ContactKernels avx2_kernels{"avx2", contact_times_at_now_avx2, earliest_contact_avx2,
                                  near_candidates_avx2, near_pairs_avx2, pair_times_at_now_avx2,
                                  redraw_records_avx2};
#endif
#ifdef EDBD_HAVE_AVX512_VARIANT
const ContactKernels avx512_kernels{"avx512", contact_times_at_now_avx512, earliest_contact_avx512,
                                    near_candidates_avx2, near_pairs_avx2, pair_times_at_now_avx512,
                                    redraw_records_avx2};
#endif

}  // namespace

std::vector<ContactKernels> available_contact_kernels() {
  std::vector<ContactKernels> v{sse2_kernels};
#ifdef EDBD_HAVE_AVX2_VARIANT
  if (__builtin_cpu_supports("avx2")) v.push_back(avx2_kernels);
#endif
#ifdef EDBD_HAVE_AVX512_VARIANT
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f")) v.push_back(avx512_kernels);
#endif
  return v;
}

const ContactKernels& contact_kernels() {
  static const ContactKernels chosen = available_contact_kernels().back();
  return chosen;
}

}  // namespace edbd
