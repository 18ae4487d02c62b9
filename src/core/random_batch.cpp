// Variants of the batched normal deviates (random_batch.hpp).
#include "core/random_batch.hpp"

#include "core/random.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define EDBD_HAVE_AVX2_VARIANT 1
#endif

namespace edbd {

namespace {

void normal_triples_scalar(uint64_t seed, uint64_t stream, uint32_t first, uint32_t count, double* out) {
  for (uint32_t l = 0; l < count; ++l) normal_triple(seed, stream, first + l, out + 3 * std::size_t{l});
}

#ifdef EDBD_HAVE_AVX2_VARIANT
#define EDBD_AVX2 __attribute__((target("avx2"), always_inline)) inline

// The vector lanes hold four streams each, one 32-bit word per 64-bit lane, in the lane's low
// half (_mm256_mul_epu32 reads only those; the high halves carry junk until masked).
// Sets of four streams per step, their Philox rounds interleaved: the latency of the rounds,
// not their throughput, bounds one set.
constexpr int sets = 4;
constexpr uint32_t streams_per_step = 4 * sets;

// The ten round keys of philox4x32-10 for a seed, key + r (W0, W1), broadcast: computed once per
// batch (per step, the broadcasts cost about a tenth of the kernel).
struct RoundKeys {
  __m256i k[10][2];
};
EDBD_AVX2 RoundKeys round_keys(uint64_t seed) {
  RoundKeys keys;
  uint32_t k0 = static_cast<uint32_t>(seed), k1 = static_cast<uint32_t>(seed >> 32);
  for (auto& k : keys.k) {
    k[0] = _mm256_set1_epi64x(k0);
    k[1] = _mm256_set1_epi64x(k1);
    k0 += philox_detail::W0;
    k1 += philox_detail::W1;
  }
  return keys;
}

// philox4x32-10 (random.hpp) of 4 x sets counters at once, c[set][word]; common key. One
// round: hi:lo = M0 c0 and M1 c2 (64-bit lanes), then c0 = hi(M1 c2) ^ c1 ^ k0, c1 = lo(M1 c2),
// c2 = hi(M0 c0) ^ c3 ^ k1, c3 = lo(M0 c0).
EDBD_AVX2 void philox4(__m256i (&c)[sets][4], const RoundKeys& keys) {
  const __m256i m0 = _mm256_set1_epi64x(philox_detail::M0);
  const __m256i m1 = _mm256_set1_epi64x(philox_detail::M1);
  for (const auto& k : keys.k)
    for (auto& w : c) {
      const __m256i p0 = _mm256_mul_epu32(w[0], m0), p1 = _mm256_mul_epu32(w[2], m1);
      w[0] = _mm256_xor_si256(_mm256_xor_si256(_mm256_srli_epi64(p1, 32), w[1]), k[0]);
      w[2] = _mm256_xor_si256(_mm256_xor_si256(_mm256_srli_epi64(p0, 32), w[3]), k[1]);
      w[1] = p1;
      w[3] = p0;
    }
}

// The first trial of normal k of four triples (random.hpp, normal triples) by normal(u)'s fast
// path, from the streams' words b_k and b3 (lanes) and b3 stored in b3_words: x where accepted,
// the lanes' acceptance (k 2^21 < kmax) in `accepted` (all ones). The layers are loaded as four
// 16-byte records (kmax, w) (faster than gathers, notably on AMD cores).
EDBD_AVX2 __m256d ziggurat_trial4(__m256i bk, __m256i b3, const uint64_t* b3_words, int k, __m256i& accepted) {
  const auto record = [&](int l) {
    return _mm_loadu_si128(reinterpret_cast<const __m128i*>(&ziggurat_tables.layer[(b3_words[l] >> (8 * k)) & 0xFFu]));
  };
  const __m256i even = _mm256_inserti128_si256(_mm256_castsi128_si256(record(0)), record(2), 1);  // lanes 0, 2
  const __m256i odd = _mm256_inserti128_si256(_mm256_castsi128_si256(record(1)), record(3), 1);   // lanes 1, 3
  const __m256i kmax = _mm256_unpacklo_epi64(even, odd);
  const __m256d w = _mm256_castsi256_pd(_mm256_unpackhi_epi64(even, odd));
  const __m256i m = _mm256_and_si256(bk, _mm256_set1_epi64x(0xFFFFFFFF));
  accepted = _mm256_cmpgt_epi64(kmax, _mm256_slli_epi64(m, 21));  // both below 2^63
  // b_k < 2^32 as a double exactly (2^52 + b_k - 2^52); times 2^21 exactly, then times w: the
  // double of k = b_k 2^21 times w, as normal(u) rounds it.
  const __m256i magic = _mm256_set1_epi64x(0x4330000000000000);  // 2^52
  const __m256d md = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(m, magic)), _mm256_castsi256_pd(magic));
  const __m256d x = _mm256_mul_pd(_mm256_mul_pd(md, _mm256_set1_pd(0x1p21)), w);
  const __m256i sign = _mm256_and_si256(_mm256_slli_epi64(b3, 39 - k), _mm256_set1_epi64x(INT64_MIN));  // bit 24 + k
  return _mm256_castsi256_pd(_mm256_or_si256(_mm256_castpd_si256(x), sign));
}

// Normals a, b, c of four particles (lanes) into o[0 .. 11] as a0 b0 c0 a1 b1 c1 ...
EDBD_AVX2 void store_triples4(__m256d a, __m256d b, __m256d c, double* o) {
  const __m256d pa = _mm256_permute4x64_pd(a, _MM_SHUFFLE(1, 2, 3, 0));  // a0 a3 a2 a1
  const __m256d pb = _mm256_permute_pd(b, 0b0101);                       // b1 b0 b3 b2
  const __m256d pc = _mm256_permute4x64_pd(c, _MM_SHUFFLE(3, 0, 1, 2));  // c2 c1 c0 c3
  _mm256_storeu_pd(o, _mm256_blend_pd(_mm256_blend_pd(pa, pb, 0b0010), pc, 0b0100));      // a0 b0 c0 a1
  _mm256_storeu_pd(o + 4, _mm256_blend_pd(_mm256_blend_pd(pa, pb, 0b1001), pc, 0b0010));  // b1 c1 a2 b2
  _mm256_storeu_pd(o + 8, _mm256_blend_pd(_mm256_blend_pd(pa, pb, 0b0100), pc, 0b1001));  // c2 a3 b3 c3
}

// A stream with a rejected first trial, left for normal_triple(): its index in the batch, block 0.
struct Rejected {
  uint32_t index;
  std::array<uint32_t, 4> block;
};
// The rejected streams of up to `chunk` streams are collected and completed after the vector
// work, their blocks 1 in vector lanes too (interleaved, their long scalar chains slowed the
// vector loop down, and a scalar RandomStream refill costs about four Philox blocks).
constexpr uint32_t chunk = 256;

struct RejectedList {
  std::array<Rejected, chunk> item;
  int size = 0;
};

// Counters (block, substream, stream) of four streams, one per 64-bit lane, in c[0 .. 3].
EDBD_AVX2 void set_counters(__m256i (&c)[4], __m256i block, __m256i substream, uint64_t stream) {
  c[0] = block;
  c[1] = substream;  // its low half
  c[2] = _mm256_set1_epi64x(static_cast<uint32_t>(stream));
  c[3] = _mm256_set1_epi64x(static_cast<uint32_t>(stream >> 32));
}

// Four triples of streams index, ..., index + 3 of the batch into o[0 .. 11] from their blocks 0
// (b, the streams in the lanes) by the fast path of the three first trials; the streams among the
// first `lanes` with a rejected trial go to `rejected` (the others are discarded).
EDBD_AVX2 void triples4(uint32_t index, int lanes, const __m256i (&b)[4], double* o, RejectedList& rejected) {
  alignas(32) uint64_t word[4][4];
  for (int j = 0; j < 4; ++j) _mm256_store_si256(reinterpret_cast<__m256i*>(word[j]), b[j]);
  __m256i ok0, ok1, ok2;
  const __m256d x0 = ziggurat_trial4(b[0], b[3], word[3], 0, ok0);
  const __m256d x1 = ziggurat_trial4(b[1], b[3], word[3], 1, ok1);
  const __m256d x2 = ziggurat_trial4(b[2], b[3], word[3], 2, ok2);
  store_triples4(x0, x1, x2, o);
  const unsigned ok = static_cast<unsigned>(
      _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_and_si256(_mm256_and_si256(ok0, ok1), ok2))));
  for (int l = 0; l < std::min(lanes, 4); ++l)
    if (!(ok >> l & 1u))
      rejected.item[rejected.size++] = {index + static_cast<uint32_t>(l),
                                        {static_cast<uint32_t>(word[0][l]), static_cast<uint32_t>(word[1][l]),
                                         static_cast<uint32_t>(word[2][l]), static_cast<uint32_t>(word[3][l])}};
}

// The triples of streams index, ..., index + streams_per_step - 1 of the batch (substreams
// first + index, ...) into o, as triples4.
EDBD_AVX2 void triples_step(const RoundKeys& keys, uint64_t stream, uint32_t first, uint32_t index, int lanes,
                            double* o, RejectedList& rejected) {
  __m256i b[sets][4];
  for (int s = 0; s < sets; ++s) {
    const auto f = static_cast<long long>(first + index + 4 * static_cast<uint32_t>(s));
    set_counters(b[s], _mm256_setzero_si256(), _mm256_add_epi64(_mm256_set1_epi64x(f), _mm256_set_epi64x(3, 2, 1, 0)),
                 stream);  // block 0
  }
  philox4(b, keys);
  for (int s = 0; s < sets; ++s) triples4(index + 4 * static_cast<uint32_t>(s), lanes - 4 * s, b[s], o + 12 * s, rejected);
}

// normal_triple() of the rejected streams into out, from their blocks 0 and 1, streams_per_step
// blocks 1 at a time.
EDBD_AVX2 void complete_rejected(uint64_t seed, const RoundKeys& keys, uint64_t stream, uint32_t first,
                                 const RejectedList& rejected, double* out) {
  for (int j0 = 0; j0 < rejected.size; j0 += static_cast<int>(streams_per_step)) {
    const auto item = [&](int j) { return rejected.item[std::min(j, rejected.size - 1)]; };
    __m256i b[sets][4];
    for (int s = 0; s < sets; ++s) {
      const int j = j0 + 4 * s;
      set_counters(b[s], _mm256_set1_epi64x(1),
                   _mm256_set_epi64x(first + item(j + 3).index, first + item(j + 2).index, first + item(j + 1).index,
                                     first + item(j).index),
                   stream);  // block 1
    }
    philox4(b, keys);
    alignas(32) uint64_t word[sets][4][4];
    for (int s = 0; s < sets; ++s)
      for (int w = 0; w < 4; ++w) _mm256_store_si256(reinterpret_cast<__m256i*>(word[s][w]), b[s][w]);
    for (int j = j0; j < std::min(rejected.size, j0 + static_cast<int>(streams_per_step)); ++j) {
      const auto& w = word[(j - j0) / 4];
      const int l = (j - j0) % 4;
      const Rejected& r = rejected.item[j];
      const std::array<uint32_t, 4> block1{static_cast<uint32_t>(w[0][l]), static_cast<uint32_t>(w[1][l]),
                                           static_cast<uint32_t>(w[2][l]), static_cast<uint32_t>(w[3][l])};
      normal_triple(r.block, RandomStream(seed, stream, first + r.index, 1, block1), out + 3 * std::size_t{r.index});
    }
  }
}

__attribute__((target("avx2"))) void normal_triples_avx2(uint64_t seed, uint64_t stream, uint32_t first,
                                                         uint32_t count, double* out) {
  static_assert(chunk % streams_per_step == 0);
  const RoundKeys keys = round_keys(seed);
  for (uint32_t c = 0; c < count; c += chunk) {
    const uint32_t end = std::min(count, c + chunk);
    RejectedList rejected;
    uint32_t l = c;
    for (; end - l >= streams_per_step; l += streams_per_step)
      triples_step(keys, stream, first, l, streams_per_step, out + 3 * std::size_t{l}, rejected);
    if (l < end) {  // the last, partial step
      double rest[3 * streams_per_step];
      triples_step(keys, stream, first, l, static_cast<int>(end - l), rest, rejected);
      std::copy_n(rest, 3 * (end - l), out + 3 * std::size_t{l});
    }
    complete_rejected(seed, keys, stream, first, rejected, out);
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
