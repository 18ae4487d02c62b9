// Variants of the batched normal deviates (random_batch.hpp).
#include "core/random_batch.hpp"

#include "core/random.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>

#include "core/vector_intrinsics.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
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
// The blocks of the 4 x sets counters c[set][word] (philox4 or philox8).
using PhiloxBlocks = void (*)(__m256i (&c)[sets][4], const RoundKeys& keys);

// philox4 in 8 lanes, sets 2 m and 2 m + 1 in one register, the rounds' three-way xors in one
// ternary logic op (AVX-512F: 32 registers, no spills). Called, not inlined, from the AVX2 code.
__attribute__((target("avx512f"), noinline)) void philox8(__m256i (&c)[sets][4], const RoundKeys& keys) {
  static_assert(sets % 2 == 0);
  __m512i w[sets / 2][4];
  for (int s = 0; s < sets / 2; ++s)
    for (int j = 0; j < 4; ++j) w[s][j] = _mm512_inserti64x4(_mm512_castsi256_si512(c[2 * s][j]), c[2 * s + 1][j], 1);
  const __m512i m0 = _mm512_set1_epi64(philox_detail::M0), m1 = _mm512_set1_epi64(philox_detail::M1);
  constexpr int xor3 = 0x96;  // a ^ b ^ c
  for (const auto& k : keys.k) {
    const __m512i k0 = _mm512_broadcast_i64x4(k[0]), k1 = _mm512_broadcast_i64x4(k[1]);
    for (auto& x : w) {
      const __m512i p0 = _mm512_mul_epu32(x[0], m0), p1 = _mm512_mul_epu32(x[2], m1);
      x[0] = _mm512_ternarylogic_epi64(_mm512_srli_epi64(p1, 32), x[1], k0, xor3);
      x[2] = _mm512_ternarylogic_epi64(_mm512_srli_epi64(p0, 32), x[3], k1, xor3);
      x[1] = p1;
      x[3] = p0;
    }
  }
  for (int s = 0; s < sets / 2; ++s)
    for (int j = 0; j < 4; ++j)
      c[2 * s][j] = _mm512_castsi512_si256(w[s][j]), c[2 * s + 1][j] = _mm512_extracti64x4_epi64(w[s][j], 1);
}

// The layers of normal(u)'s fast path for a triple's first trials, whose k = b 2^21 (b = b_k, a
// 32-bit word; random.hpp): b 2^21 < kmax_i <=> b < kb_i = ceil(kmax_i 2^-21), and
// fl(b (w_i 2^21)) = fl((b 2^21) w_i) (w_i 2^21 is exact). kb_i is held as the bits of the double
// 2^52 + kb_i, which compare as integers like 2^52 + b; one 16-byte record per layer.
struct TripleLayer {
  int64_t kb_bits;
  double w;
};
constexpr int64_t two_pow_52_bits = 0x4330000000000000;

constexpr std::array<TripleLayer, ziggurat_detail::layers> make_triple_layers() {
  std::array<TripleLayer, ziggurat_detail::layers> t{};
  for (int i = 0; i < ziggurat_detail::layers; ++i) {
    const auto [kmax, w] = ziggurat_tables.layer[i];
    const uint64_t kb = (kmax + (uint64_t{1} << 21) - 1) >> 21;
    t[i] = {two_pow_52_bits + static_cast<int64_t>(kb), w * 0x1p21};
  }
  return t;
}
constexpr std::array<TripleLayer, ziggurat_detail::layers> triple_layers = make_triple_layers();

// kb_i is the least b with b 2^21 >= kmax_i, and w_i 2^21 scales back exactly, in every layer.
constexpr bool triple_layers_exact() {
  for (int i = 0; i < ziggurat_detail::layers; ++i) {
    const auto [kmax, w] = ziggurat_tables.layer[i];
    const auto kb = static_cast<uint64_t>(triple_layers[i].kb_bits - two_pow_52_bits);
    if (kb > (uint64_t{1} << 32) || (kb << 21) < kmax || (kb > 0 && ((kb - 1) << 21) >= kmax) ||
        triple_layers[i].w * 0x1p-21 != w)
      return false;
  }
  return true;
}
static_assert(triple_layers_exact());

// The first trial of normal k of four triples (random.hpp, normal triples) by normal(u)'s fast
// path, from the streams' words b_k and b3 (lanes) and b3 stored in b3_words: x where accepted,
// the lanes' acceptance (b_k < kb) in `accepted` (all ones). The layers are loaded as four
// 16-byte records (kb, w) (faster than gathers, notably on AMD cores).
EDBD_AVX2 __m256d ziggurat_trial4(__m256i bk, __m256i b3, const uint64_t* b3_words, int k, __m256i& accepted) {
  const auto record = [&](int l) {
    return _mm_loadu_si128(reinterpret_cast<const __m128i*>(&triple_layers[(b3_words[l] >> (8 * k)) & 0xFFu]));
  };
  const __m256i even = _mm256_inserti128_si256(_mm256_castsi128_si256(record(0)), record(2), 1);  // lanes 0, 2
  const __m256i odd = _mm256_inserti128_si256(_mm256_castsi128_si256(record(1)), record(3), 1);   // lanes 1, 3
  const __m256i kb = _mm256_unpacklo_epi64(even, odd);
  const __m256d w = _mm256_castsi256_pd(_mm256_unpackhi_epi64(even, odd));
  // b_k < 2^32 as a double exactly: 2^52 + b_k (its bits: 2^52's high word, b_k) - 2^52
  const __m256i magic = _mm256_set1_epi64x(two_pow_52_bits);
  const __m256i m = _mm256_blend_epi32(bk, magic, 0b10101010);
  accepted = _mm256_cmpgt_epi64(kb, m);
  const __m256d x = _mm256_mul_pd(_mm256_sub_pd(_mm256_castsi256_pd(m), _mm256_castsi256_pd(magic)), w);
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

// One chunk of up to `chunk` streams of the batch: their blocks 0, and the streams with a rejected
// first trial, which are completed after the vector work (interleaved, their long scalar chains
// slowed the vector loop down), their blocks 1 in vector lanes too (a scalar RandomStream refill
// costs about four Philox blocks).
constexpr uint32_t chunk = 256;

struct Chunk {
  uint32_t begin;  // the batch index of its first stream
  // word j of block 0 of stream begin + 4 s + l in the low half of block0[s][j][l]
  alignas(32) uint64_t block0[chunk / 4][4][4];
  std::array<uint32_t, chunk> rejected;  // batch indexes, size of them
  uint32_t size = 0;

  [[nodiscard]] std::array<uint32_t, 4> block(uint32_t index) const {
    const auto& w = block0[(index - begin) / 4];
    const uint32_t l = (index - begin) % 4;
    return {static_cast<uint32_t>(w[0][l]), static_cast<uint32_t>(w[1][l]), static_cast<uint32_t>(w[2][l]),
            static_cast<uint32_t>(w[3][l])};
  }
};

// Counters (block, substream, stream) of four streams, one per 64-bit lane, in c[0 .. 3].
EDBD_AVX2 void set_counters(__m256i (&c)[4], __m256i block, __m256i substream, uint64_t stream) {
  c[0] = block;
  c[1] = substream;  // its low half
  c[2] = _mm256_set1_epi64x(static_cast<uint32_t>(stream));
  c[3] = _mm256_set1_epi64x(static_cast<uint32_t>(stream >> 32));
}

// Four triples of streams index, ..., index + 3 of the batch into o[0 .. 11] from their blocks 0
// (b, the streams in the lanes, which go to c.block0) by the fast path of the three first trials;
// the streams among the first `lanes` with a rejected trial are listed in c.rejected (the others
// are discarded). Without branches (a rejection per lane is unpredictable).
EDBD_AVX2 void triples4(uint32_t index, int lanes, double* o, Chunk& c) {
  const auto& word = c.block0[(index - c.begin) / 4];
  __m256i b[4];
  for (int j = 0; j < 4; ++j) b[j] = _mm256_load_si256(reinterpret_cast<const __m256i*>(word[j]));
  __m256i ok0, ok1, ok2;
  const __m256d x0 = ziggurat_trial4(b[0], b[3], word[3], 0, ok0);
  const __m256d x1 = ziggurat_trial4(b[1], b[3], word[3], 1, ok1);
  const __m256d x2 = ziggurat_trial4(b[2], b[3], word[3], 2, ok2);
  store_triples4(x0, x1, x2, o);
  const unsigned ok = static_cast<unsigned>(
      _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_and_si256(_mm256_and_si256(ok0, ok1), ok2))));
  const unsigned listed = ~ok & ((1u << std::clamp(lanes, 0, 4)) - 1);
  uint32_t size = c.size;
  for (uint32_t l = 0; l < 4; ++l) {  // (size <= index - c.begin + l < chunk)
    c.rejected[size] = index + l;
    size += listed >> l & 1u;
  }
  c.size = size;
}

// The triples of streams index, ..., index + streams_per_step - 1 of the batch (substreams
// first + index, ...) into o, as triples4.
template <PhiloxBlocks philox>
EDBD_AVX2 void triples_step(const RoundKeys& keys, uint64_t stream, uint32_t first, uint32_t index, int lanes,
                            double* o, Chunk& c) {
  __m256i b[sets][4];
  for (int s = 0; s < sets; ++s) {
    const auto f = static_cast<long long>(first + index + 4 * static_cast<uint32_t>(s));
    set_counters(b[s], _mm256_setzero_si256(), _mm256_add_epi64(_mm256_set1_epi64x(f), _mm256_set_epi64x(3, 2, 1, 0)),
                 stream);  // block 0
  }
  philox(b, keys);
  for (int s = 0; s < sets; ++s)
    for (int j = 0; j < 4; ++j)
      _mm256_store_si256(reinterpret_cast<__m256i*>(c.block0[(index - c.begin) / 4 + s][j]), b[s][j]);
  for (int s = 0; s < sets; ++s) triples4(index + 4 * static_cast<uint32_t>(s), lanes - 4 * s, o + 12 * s, c);
}

// A rejected stream's triple whose first trial of normal k alone failed the fast path, in a layer
// i >= 1 (word u), continues as normal() does with the words c of block 1: the wedge test with
// c0 c1 and, if that rejects, a new trial c2 c3 by the fast path. Both outcomes are computed first
// and one is selected once the wedge bounds (std::exp) of up to streams_per_step such streams are
// known, without branches (the wedge test goes either way about equally often).
struct WedgeThenTrial {
  double x, y;                         // the wedge test: accepted if y < wedge_bound(x)
  uint64_t if_accepted, if_rejected;   // the signed normals' bits
  bool trial_ok;                       // the new trial passes the fast path
  bool applies;                        // (the caller's flag: one failed first trial, not in the tail)

  WedgeThenTrial() = default;  // (uninitialised, as arrays of them are filled one by one)
  WedgeThenTrial(uint64_t u, const std::array<uint32_t, 4>& c, bool applies_) : applies(applies_) {
    using namespace ziggurat_detail;
    const uint64_t next = c[0] | uint64_t{c[1]} << 32, u2 = c[2] | uint64_t{c[3]} << 32;
    x = trial_x(u);
    y = wedge_y(u, next);
    if_accepted = std::bit_cast<uint64_t>(with_sign(x, u));
    if_rejected = std::bit_cast<uint64_t>(with_sign(trial_x(u2), u2));
    trial_ok = fast_accepts(u2);
  }
};

// The rejected normals of the chunk's rejected streams into out (the vector work has stored the
// accepted ones), from their blocks 0 and 1, streams_per_step blocks 1 at a time: by
// WedgeThenTrial where it applies and its new trial is not needed or passes (about 97 % of the
// streams), else by normal_triple() (which overwrites the selected value then).
template <PhiloxBlocks philox>
EDBD_AVX2 void complete_rejected(uint64_t seed, const RoundKeys& keys, uint64_t stream, uint32_t first,
                                 const Chunk& c, double* out) {
  for (uint32_t j0 = 0; j0 < c.size; j0 += streams_per_step) {
    const uint32_t n = std::min(c.size - j0, streams_per_step);
    const auto substream = [&](uint32_t j) { return first + c.rejected[j0 + std::min(j, n - 1)]; };
    __m256i b[sets][4];
    for (uint32_t s = 0; s < sets; ++s)
      set_counters(b[s], _mm256_set1_epi64x(1),
                   _mm256_set_epi64x(substream(4 * s + 3), substream(4 * s + 2), substream(4 * s + 1), substream(4 * s)),
                   stream);  // block 1
    philox(b, keys);
    alignas(32) uint64_t word[sets][4][4];
    for (int s = 0; s < sets; ++s)
      for (int w = 0; w < 4; ++w) _mm256_store_si256(reinterpret_cast<__m256i*>(word[s][w]), b[s][w]);
    const auto block1 = [&](uint32_t j) {
      const auto& w = word[j / 4];
      return std::array<uint32_t, 4>{static_cast<uint32_t>(w[0][j % 4]), static_cast<uint32_t>(w[1][j % 4]),
                                     static_cast<uint32_t>(w[2][j % 4]), static_cast<uint32_t>(w[3][j % 4])};
    };
    WedgeThenTrial wt[streams_per_step];
    int failed_k[streams_per_step];
    for (uint32_t j = 0; j < n; ++j) {
      const std::array<uint32_t, 4> block0 = c.block(c.rejected[j0 + j]);
      unsigned failed = 0;
      for (int k = 0; k < 3; ++k)
        failed |= unsigned{!ziggurat_detail::fast_accepts(triple_trial_word(block0, k))} << k;
      failed_k[j] = std::countr_zero(failed);  // failed != 0
      const uint64_t u = triple_trial_word(block0, failed_k[j]);
      wt[j] = WedgeThenTrial(u, block1(j), std::has_single_bit(failed) && (u & 0xFF) != 0);
    }
    double bound[streams_per_step];
    for (uint32_t j = 0; j < n; ++j) bound[j] = ziggurat_detail::wedge_bound(wt[j].x);
    for (uint32_t j = 0; j < n; ++j) {
      const uint32_t index = c.rejected[j0 + j];
      double* o = out + 3 * std::size_t{index};
      const bool wedge = wt[j].y < bound[j];
      const uint64_t accepted = uint64_t{0} - wedge;  // all ones if the wedge test accepts
      o[failed_k[j]] = std::bit_cast<double>((wt[j].if_accepted & accepted) | (wt[j].if_rejected & ~accepted));
      if (!(wt[j].applies & (wedge | wt[j].trial_ok))) [[unlikely]]  // (& |: no branch on the wedge test)
        normal_triple(c.block(index), RandomStream(seed, stream, first + index, 1, block1(j)), o);
    }
  }
}

template <PhiloxBlocks philox>
EDBD_AVX2 void normal_triples_body(uint64_t seed, uint64_t stream, uint32_t first, uint32_t count, double* out) {
  static_assert(chunk % streams_per_step == 0);
  const RoundKeys keys = round_keys(seed);
  for (uint32_t c = 0; c < count; c += chunk) {
    const uint32_t end = std::min(count, c + chunk);
    Chunk ch;
    ch.begin = c;
    uint32_t l = c;
    for (; end - l >= streams_per_step; l += streams_per_step)
      triples_step<philox>(keys, stream, first, l, streams_per_step, out + 3 * std::size_t{l}, ch);
    if (l < end) {  // the last, partial step
      double rest[3 * streams_per_step];
      triples_step<philox>(keys, stream, first, l, static_cast<int>(end - l), rest, ch);
      std::copy_n(rest, 3 * (end - l), out + 3 * std::size_t{l});
    }
    complete_rejected<philox>(seed, keys, stream, first, ch, out);
  }
}

__attribute__((target("avx2"))) void normal_triples_avx2(uint64_t seed, uint64_t stream, uint32_t first,
                                                         uint32_t count, double* out) {
  normal_triples_body<philox4>(seed, stream, first, count, out);
}
// The AVX2 code with philox8's blocks.
__attribute__((target("avx2"))) void normal_triples_avx512(uint64_t seed, uint64_t stream, uint32_t first,
                                                           uint32_t count, double* out) {
  normal_triples_body<philox8>(seed, stream, first, count, out);
}
#endif

}  // namespace

std::vector<NormalTriplesVariant> available_normal_triples() {
  std::vector<NormalTriplesVariant> v{{"scalar", normal_triples_scalar}};
#ifdef EDBD_HAVE_AVX2_VARIANT
  if (__builtin_cpu_supports("avx2")) v.push_back({"avx2", normal_triples_avx2});
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f")) v.push_back({"avx512", normal_triples_avx512});
#endif
  return v;
}

const NormalTriplesVariant& normal_triples_variant() {
  static const NormalTriplesVariant chosen = available_normal_triples().back();
  return chosen;
}

}  // namespace edbd
