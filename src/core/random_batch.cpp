// Variants of the batched normal deviates (random_batch.hpp).
#include "core/random_batch.hpp"

#include "core/random.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define EDBD_HAVE_AVX2_VARIANT 1
#endif

namespace edbd {

namespace {

// Three normals of one stream, one RandomStream::normal() after the other.
void stream_triple(uint64_t seed, uint64_t stream, uint32_t substream, double* out) {
  RandomStream rng(seed, stream, substream);
  for (int k = 0; k < 3; ++k) out[k] = rng.normal();
}

void normal_triples_scalar(uint64_t seed, uint64_t stream, uint32_t first, uint32_t count, double* out) {
  for (uint32_t l = 0; l < count; ++l) stream_triple(seed, stream, first + l, out + 3 * l);
}

#ifdef EDBD_HAVE_AVX2_VARIANT
#define EDBD_AVX2 __attribute__((target("avx2"), always_inline)) inline

// 32 x 32 -> 64-bit products of the eight lanes of c with m: high and low halves.
EDBD_AVX2 void mul_hi_lo(__m256i c, __m256i m, __m256i& hi, __m256i& lo) {
  const __m256i even = _mm256_mul_epu32(c, m);                         // lanes 0, 2, 4, 6
  const __m256i odd = _mm256_mul_epu32(_mm256_srli_epi64(c, 32), m);  // lanes 1, 3, 5, 7
  hi = _mm256_blend_epi32(_mm256_srli_epi64(even, 32), odd, 0xAA);
  lo = _mm256_blend_epi32(even, _mm256_slli_epi64(odd, 32), 0xAA);
}

// philox4x32-10 (random.hpp) of eight counters at once, one per lane; common key.
EDBD_AVX2 void philox8(__m256i& c0, __m256i& c1, __m256i& c2, __m256i& c3, uint64_t seed) {
  const __m256i m0 = _mm256_set1_epi32(static_cast<int>(philox_detail::M0));
  const __m256i m1 = _mm256_set1_epi32(static_cast<int>(philox_detail::M1));
  uint32_t k0 = static_cast<uint32_t>(seed), k1 = static_cast<uint32_t>(seed >> 32);
  for (int r = 0; r < 10; ++r) {
    __m256i hi0, lo0, hi1, lo1;
    mul_hi_lo(c0, m0, hi0, lo0);
    mul_hi_lo(c2, m1, hi1, lo1);
    c0 = _mm256_xor_si256(_mm256_xor_si256(hi1, c1), _mm256_set1_epi32(static_cast<int>(k0)));
    c2 = _mm256_xor_si256(_mm256_xor_si256(hi0, c3), _mm256_set1_epi32(static_cast<int>(k1)));
    c1 = lo1;
    c3 = lo0;
    k0 += philox_detail::W0;
    k1 += philox_detail::W1;
  }
}

// The layer records (kmax, w) of words l and l + 2, in the low and high 128-bit halves.
EDBD_AVX2 __m256i layer_pair(const uint64_t (&word)[4], int l) {
  const auto record = [](uint64_t u) {
    return _mm_loadu_si128(reinterpret_cast<const __m128i*>(&ziggurat_tables.layer[u & 0xFF]));
  };
  return _mm256_inserti128_si256(_mm256_castsi128_si256(record(word[l])), record(word[l + 2]), 1);
}

// The fast path of RandomStream::normal() on four 64-bit words at once: x where accepted (k <
// kmax of the word's layer), the lanes' acceptance in `accepted` (all ones). k < 2^53 becomes a
// double exactly, as static_cast<double>(int64_t) does, by two exact 32-bit halves. The layers
// are loaded as four 16-byte records (faster than two gathers, notably on AMD cores).
EDBD_AVX2 __m256d ziggurat_fast4(__m256i u, __m256i& accepted) {
  alignas(32) uint64_t word[4];
  _mm256_store_si256(reinterpret_cast<__m256i*>(word), u);
  const __m256i even = layer_pair(word, 0), odd = layer_pair(word, 1);  // words 0, 2 and 1, 3
  const __m256i kmax = _mm256_unpacklo_epi64(even, odd);
  const __m256d w = _mm256_castsi256_pd(_mm256_unpackhi_epi64(even, odd));
  const __m256i k = _mm256_srli_epi64(u, 11);
  accepted = _mm256_cmpgt_epi64(kmax, k);  // both below 2^63
  const __m256i magic = _mm256_set1_epi64x(0x4330000000000000);  // 2^52
  const __m256d two52 = _mm256_castsi256_pd(magic);
  const __m256d lo = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(_mm256_and_si256(k, _mm256_set1_epi64x(0xFFFFFFFF)), magic)), two52);
  const __m256d hi = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(_mm256_srli_epi64(k, 32), magic)), two52);
  const __m256d kd = _mm256_add_pd(_mm256_mul_pd(hi, _mm256_set1_pd(4294967296.0)), lo);
  const __m256i sign = _mm256_slli_epi64(_mm256_and_si256(u, _mm256_set1_epi64x(0x100)), 55);
  return _mm256_castsi256_pd(_mm256_or_si256(_mm256_castpd_si256(_mm256_mul_pd(kd, w)), sign));
}

// Words lo, hi of lanes 4 h .. 4 h + 3 as 64-bit values lo | hi << 32.
EDBD_AVX2 __m256i join(__m256i lo, __m256i hi, int h) {
  const __m128i l = h ? _mm256_extracti128_si256(lo, 1) : _mm256_castsi256_si128(lo);
  const __m128i u = h ? _mm256_extracti128_si256(hi, 1) : _mm256_castsi256_si128(hi);
  return _mm256_or_si256(_mm256_cvtepu32_epi64(l), _mm256_slli_epi64(_mm256_cvtepu32_epi64(u), 32));
}

// Eight streams per step: blocks 0 and 1 of substreams first + l (RandomStream's first refill);
// words 0-1, 2-3 and 4-5 are the three fast-path trials.
__attribute__((target("avx2"))) void normal_triples_avx2(uint64_t seed, uint64_t stream, uint32_t first,
                                                         uint32_t count, double* out) {
  const __m256i lane = _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0);
  const __m256i stream_lo = _mm256_set1_epi32(static_cast<int>(static_cast<uint32_t>(stream)));
  const __m256i stream_hi = _mm256_set1_epi32(static_cast<int>(static_cast<uint32_t>(stream >> 32)));
  for (uint32_t l0 = 0; l0 < count; l0 += 8) {
    const __m256i substream = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(first + l0)), lane);
    __m256i a0 = _mm256_setzero_si256(), a1 = substream, a2 = stream_lo, a3 = stream_hi;
    __m256i b0 = _mm256_set1_epi32(1), b1 = substream, b2 = stream_lo, b3 = stream_hi;
    philox8(a0, a1, a2, a3, seed);
    philox8(b0, b1, b2, b3, seed);
    for (int h = 0; h < 2; ++h) {
      __m256i ok0, ok1, ok2;
      alignas(32) double x[3][4];
      _mm256_store_pd(x[0], ziggurat_fast4(join(a0, a1, h), ok0));
      _mm256_store_pd(x[1], ziggurat_fast4(join(a2, a3, h), ok1));
      _mm256_store_pd(x[2], ziggurat_fast4(join(b0, b1, h), ok2));
      const unsigned ok = static_cast<unsigned>(
          _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_and_si256(_mm256_and_si256(ok0, ok1), ok2))));
      for (uint32_t l = 0; l < 4; ++l) {
        const uint32_t i = l0 + 4 * static_cast<uint32_t>(h) + l;
        if (i >= count) break;
        double* o = out + 3 * std::size_t{i};
        if (ok >> l & 1u)
          o[0] = x[0][l], o[1] = x[1][l], o[2] = x[2][l];
        else
          stream_triple(seed, stream, first + i, o);
      }
    }
  }
}
#endif

}  // namespace

std::vector<NormalTriplesVariant> available_normal_triples() {
  std::vector<NormalTriplesVariant> v{{"scalar", normal_triples_scalar}};
#ifdef EDBD_HAVE_AVX2_VARIANT
  if (__builtin_cpu_supports("avx2")) v.push_back({"avx2", normal_triples_avx2});
#endif
  return v;
}

const NormalTriplesVariant& normal_triples_variant() {
  static const NormalTriplesVariant chosen = available_normal_triples().back();
  return chosen;
}

}  // namespace edbd
