#pragma once
// Counter-based random numbers of the engine: Philox4x32-10 and a small stream type on top.
//
// Philox4x32-10 is implemented from the algorithm description in
//   J. K. Salmon, M. A. Moraes, R. O. Dror, D. E. Shaw, "Parallel random numbers: as easy as
//   1, 2, 3", Proc. SC'11 (2011), doi:10.1145/2063384.2063405,
// and checked against the known-answer vectors of the Random123 distribution (tests/core/test_random.cpp).
//
// Why counter-based: every draw is a pure function of (seed, stream, substream, position). The engine
// builds a fresh RandomStream for each (purpose, event, particle), so a restart reproduces the same
// draws without any saved generator state, and the numbers do not depend on the order in which
// events or particles are processed. Nothing here uses <random>; the uniform and normal transforms
// are our own, so results do not depend on the C++ standard library's distributions.
//
// ---------------------------------------------------------------------------------------------
// Bit layout (this is a stability contract: changing it changes every simulation result)
//
//   key      (64 bit):  key[0] = seed bits  0..31,  key[1] = seed bits 32..63
//   counter (128 bit):  ctr[0] = block index (32 bit, 0,1,2,...; one block = 4 output words)
//                       ctr[1] = substream   (32 bit; the engine uses the particle id)
//                       ctr[2] = stream bits  0..31
//                       ctr[3] = stream bits 32..63
//   stream id (64 bit, make_stream_id):  bits 56..63 = RandomPurpose (8 bit)
//                                        bits  0..55 = event index   (56 bit)
//
// Hence ctr[3] = purpose << 24 | event_index bits 32..55, ctr[2] = event_index bits 0..31.
// The substream is limited to 32 bits (values >= 2^32 are rejected by the constructor) and one
// (seed, stream, substream) triple supplies 2^32 blocks = 2^34 32-bit words = 2^33 next_u64()
// draws (about 2^33 / 1.022 = 8.4e9 normals, see below); drawing past that throws
// std::length_error instead of repeating.
//
// Output word order: RandomStream hands out the 4 words of block 0 (ctr[0]=0) in order
// out[0], out[1], out[2], out[3], then block 1, ... next_u32() takes one word; next_u64() takes two
// consecutive words, the first being the low half. Every draw below is built from next_u64().
//
// normal(): 256-layer ziggurat (Marsaglia & Tsang 2000) with Doornik's (2005) separate bits.
// Each trial takes one next_u64() word u and splits it into disjoint fields
//   bits  0..7   layer index i (0..255)
//   bit   8      sign (1 = negative)
//   bits  9..10  unused
//   bits 11..63  53-bit magnitude uniform k, x = fl(k 2^-53 x_i)
// so the layer index is independent of the uniform. A trial outside the layer's inner box takes
// one more word (wedge test) or two per tail trial (Marsaglia's exact tail method beyond
// r = 3.6541528853610088); on average 1.022 next_u64() per normal. Tables: ziggurat_detail,
// compile-time constants. The full algorithm is documented at RandomStream::normal().
//
// normal_triple() (the Brownian redraws: three normals per particle and event, stream = redraw
// event, substream = particle id) has a layout of its own: one Philox block, block 0 of (seed,
// stream, substream), words b0 b1 b2 b3, supplies the first ziggurat trial of all three normals:
//   normal k (k = 0, 1, 2):  magnitude uniform  b_k (32 bit): k = b_k 2^21, x = fl(k 2^-53 x_i)
//                            layer index i      b3 bits 8k .. 8k + 7
//                            sign               b3 bit 24 + k (1 = negative)
//   b3 bits 27..31 unused. So each first trial has 41 independent bits (32-bit magnitude grid,
// x_i 2^-32) and the three trials share none. A normal whose first trial the fast path rejects
// (1.5 %) continues exactly as normal() does, with the words of the same stream from block 1 on
// (RandomStream(seed, stream, substream, 1)), shared in the order k = 0, 1, 2.
//
// Reproducibility contract: the sequence of values of every draw function below, for given
// (seed, stream, substream), is part of the results' provenance. It changed with the switch of
// normal() from the polar method to the ziggurat (before any release); any future change of a
// transform, of the tables or of the bit layout changes every simulation result and needs the
// same deliberate decision. tests/core/test_random.cpp pins the first normals of one stream and
// the first triples of normal_triple() (changed from three normal() of one stream to the
// one-block layout above in issue 12).
// ---------------------------------------------------------------------------------------------
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string_view>

namespace edbd {

// ------------------------------------------------------------------ Philox4x32-10 bijection

namespace philox_detail {
inline constexpr std::uint32_t M0 = 0xD2511F53u;  // multipliers of Philox4x32 (Salmon et al. 2011)
inline constexpr std::uint32_t M1 = 0xCD9E8D57u;
inline constexpr std::uint32_t W0 = 0x9E3779B9u;  // Weyl key increments: golden ratio, sqrt(3)-1
inline constexpr std::uint32_t W1 = 0xBB67AE85u;

// One Philox S-box round on the 4-word state with round key (k0, k1).
constexpr void round(std::uint32_t& c0, std::uint32_t& c1, std::uint32_t& c2, std::uint32_t& c3,
                     std::uint32_t k0, std::uint32_t k1) noexcept {
  const std::uint64_t p0 = static_cast<std::uint64_t>(M0) * c0;
  const std::uint64_t p1 = static_cast<std::uint64_t>(M1) * c2;
  const auto hi0 = static_cast<std::uint32_t>(p0 >> 32), lo0 = static_cast<std::uint32_t>(p0);
  const auto hi1 = static_cast<std::uint32_t>(p1 >> 32), lo1 = static_cast<std::uint32_t>(p1);
  const std::uint32_t n0 = hi1 ^ c1 ^ k0;
  const std::uint32_t n2 = hi0 ^ c3 ^ k1;
  c0 = n0;
  c1 = lo1;
  c2 = n2;
  c3 = lo0;
}
}  // namespace philox_detail

// Philox4x32 with 10 rounds: a keyed bijection of 128-bit counters. Round keys are
// key + r*(W0, W1) for r = 0..9 (32-bit wrap-around).
[[nodiscard]] constexpr std::array<std::uint32_t, 4> philox4x32(std::array<std::uint32_t, 4> counter,
                                                               std::array<std::uint32_t, 2> key) noexcept {
  std::uint32_t c0 = counter[0], c1 = counter[1], c2 = counter[2], c3 = counter[3];
  std::uint32_t k0 = key[0], k1 = key[1];
  for (int r = 0; r < 10; ++r) {
    philox_detail::round(c0, c1, c2, c3, k0, k1);
    k0 += philox_detail::W0;
    k1 += philox_detail::W1;
  }
  return {c0, c1, c2, c3};
}

namespace philox_detail {
// philox4x32 of the two counters (c0, c1, c2, c3) and (c0 + 1, c1, c2, c3), computed interleaved
// (two independent dependency chains; about 1.6x the throughput of two sequential calls on
// x86-64); words 0..3 of out are the first block, 4..7 the second. c0 + 1 must not wrap.
constexpr void philox4x32_two(std::array<std::uint32_t, 4> counter, std::array<std::uint32_t, 2> key,
                              std::array<std::uint32_t, 8>& out) noexcept {
  std::uint32_t a0 = counter[0], a1 = counter[1], a2 = counter[2], a3 = counter[3];
  std::uint32_t b0 = counter[0] + 1, b1 = counter[1], b2 = counter[2], b3 = counter[3];
  std::uint32_t k0 = key[0], k1 = key[1];
  for (int r = 0; r < 10; ++r) {
    round(a0, a1, a2, a3, k0, k1);
    round(b0, b1, b2, b3, k0, k1);
    k0 += W0;
    k1 += W1;
  }
  out = {a0, a1, a2, a3, b0, b1, b2, b3};
}
}  // namespace philox_detail

// ------------------------------------------------------------------ stream ids

// Purpose tag, the top 8 bits of a stream id. The numeric values are part of the reproducibility
// contract: never renumber, only append.
enum class RandomPurpose : std::uint8_t {
  general = 0,               // ad-hoc use, tests
  initial_positions = 1,
  initial_velocities = 2,
  initial_orientations = 3,
  translational_redraw = 4,  // Brownian velocity redraw events
  rotational_redraw = 5,     // Brownian angular-velocity redraw events
  collision = 6,             // stochastic collision rules, if any
  thermostat = 7,
  insertion = 8,             // particle insertion / trial moves
  analysis = 9,              // random sampling in analysis code
  brownian_displacement = 10,  // time-stepping Brownian dynamics (src/bd): one stream per step,
                               // substream i = particle i (translational, then rotational noise)
};

inline constexpr int stream_purpose_shift = 56;
inline constexpr std::uint64_t max_event_index = (std::uint64_t{1} << stream_purpose_shift) - 1;

// stream id = purpose << 56 | event_index, event_index in [0, 2^56). Throws std::out_of_range
// for a larger event index (it would collide with another purpose).
[[nodiscard]] constexpr std::uint64_t make_stream_id(RandomPurpose purpose, std::uint64_t event_index) {
  if (event_index > max_event_index) throw std::out_of_range("make_stream_id: event index >= 2^56");
  return static_cast<std::uint64_t>(purpose) << stream_purpose_shift | event_index;
}

// ------------------------------------------------------------------ stage seeds

// The stages of a run: each draws from its own seed derived from the run seed (run.seed), so that
// init, equilibrate and produce draw independent numbers from one seed.
enum class RunStage { init, equilibrate, produce, theory_cooling };

// The stage's name, the input of its seed (a stability contract like the bit layout above).
[[nodiscard]] constexpr std::string_view stage_name(RunStage stage) {
  switch (stage) {
    case RunStage::init: return "init";
    case RunStage::equilibrate: return "equilibrate";
    case RunStage::produce: return "produce";
    case RunStage::theory_cooling: return "theory-cooling";
  }
  return "";
}

// The seed of one stage: the splitmix64 finaliser of seed ^ FNV-1a(stage_name(stage)).
[[nodiscard]] constexpr std::uint64_t stage_seed(std::uint64_t seed, RunStage stage) {
  // FNV-1a of the stage name, from 1469598103934665603 (the standard offset basis without its
  // last digit; kept, as it defines every seed so far)
  std::uint64_t h = 1469598103934665603ull;
  for (const char ch : stage_name(stage)) {
    h ^= static_cast<unsigned char>(ch);
    h *= 1099511628211ull;
  }
  std::uint64_t z = seed ^ h;
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// ------------------------------------------------------------------ bits -> doubles

inline constexpr double two_pow_m53 = 1.0 / 9007199254740992.0;  // 2^-53
// (Conversions go through int64_t: a signed int -> double conversion is one instruction on x86-64.)

// The top 53 bits k as k * 2^-53, in [0, 1 - 2^-53]. Exact.
[[nodiscard]] constexpr double u64_to_closed_open(std::uint64_t x) noexcept {
  return static_cast<double>(static_cast<std::int64_t>(x >> 11)) * two_pow_m53;
}
// (k + 1) * 2^-53, in [2^-53, 1]. Exact. Used as the log argument of the ziggurat's tail.
[[nodiscard]] constexpr double u64_to_open_closed(std::uint64_t x) noexcept {
  return static_cast<double>(static_cast<std::int64_t>((x >> 11) + 1)) * two_pow_m53;
}

// ------------------------------------------------------------------ ziggurat tables

// The 256-layer ziggurat of the half-normal density f(x) = exp(-x^2/2), x >= 0 (unnormalised),
// after G. Marsaglia, W. W. Tsang, "The ziggurat method for generating random variables",
// J. Stat. Softw. 5(8) (2000), with the independent-bits fix of J. A. Doornik, "An improved
// ziggurat method to generate normal random samples" (2005); see RandomStream::normal().
//
// Geometry. Points x_0 > x_1 = r > x_2 > ... > x_255 > x_256 = 0 with heights f_i:
//   f_0 = 0,  f_1 = f(r),  f_{i+1} = f_i + v / x_i,  x_{i+1} = sqrt(-2 ln f_{i+1})  (i = 1..254),
//   f_256 = f(0) = 1,  x_0 = v / f(r).
// Layer i (0..255) is the box [0, x_i] x [f_i, f_{i+1}], of area x_i (f_{i+1} - f_i) = v for all i.
// Layer 0 stands for the base box [0, r] x [0, f(r)] plus the tail {x > r, y < f(x)}, whose
// total area r f(r) + int_r^inf f = v as well (x_0 > r is only a scale, not a point of the curve).
// r and v solve the closing condition x_255 (1 - f_255) = v (the top layer ends at f(0) = 1).
// They were computed to 60 digits (bisection in mpmath) and rounded to the nearest double:
//   r = 3.65415288536100877164542972...,  v = 0.00492867323397465534736177540...
// Efficiency (accepted / proposed) = sqrt(pi/2) / (256 v) = 0.99332.
//
// The tables are compile-time constants built by the constexpr functions below (pure IEEE double
// arithmetic, no libm), so they are the same with every compiler, library and machine.
namespace ziggurat_detail {

inline constexpr int layers = 256;
inline constexpr double r = 0x1.d3bb48209ad33p+1;   // 3.654152885361009
inline constexpr double v = 0x1.43016a5a43732p-8;   // 0.004928673233974655

// ln 2 split (fdlibm): hi has 32 significant bits, so k * ln2_hi is exact for |k| < 2^20.
inline constexpr double ln2_hi = 0x1.62e42feep-1;
inline constexpr double ln2_lo = 0x1.a39ef35793c76p-33;
inline constexpr double sqrt_half = 0x1.6a09e667f3bcdp-1;

// exp(x) for -708 < x <= 0: x = k ln2 + t, |t| <= ln2/2, Taylor series of degree 27 (truncation
// < 1e-30), then exact scaling by 2^k. Error about 1 ulp.
constexpr double cx_exp(double x) noexcept {
  const double kd = x / (ln2_hi + ln2_lo);
  const int k = static_cast<int>(kd < 0 ? kd - 0.5 : kd + 0.5);
  const double t = (x - k * ln2_hi) - k * ln2_lo;
  double s = 1.0;
  for (int n = 27; n >= 1; --n) s = 1.0 + s * t / n;
  for (int j = 0; j < k; ++j) s *= 2.0;
  for (int j = 0; j > k; --j) s *= 0.5;
  return s;
}

// ln(a) for 0 < a <= 1 (normal range): a = m 2^e, m in [sqrt(1/2), sqrt(2)) by exact scaling,
// ln m = 2 atanh(s), s = (m-1)/(m+1), |s| <= 0.172, series to s^61 (truncation < 1e-45).
// Error about 1 ulp.
constexpr double cx_log(double a) noexcept {
  int e = 0;
  while (a < sqrt_half) {
    a *= 2.0;
    --e;
  }
  const double s = (a - 1.0) / (a + 1.0), s2 = s * s;
  double sum = 0.0;
  for (int n = 61; n >= 1; n -= 2) sum = 1.0 / n + s2 * sum;
  return (e * ln2_hi + 2.0 * s * sum) + e * ln2_lo;
}

// sqrt(y) for y >= 0: Newton's iteration from above (monotone after the first step), stopped when
// it no longer decreases; the result is within 1 ulp of the true root.
constexpr double cx_sqrt(double y) noexcept {
  if (y == 0.0) return 0.0;
  double g = y > 1.0 ? y : 1.0;  // >= sqrt(y)
  for (int it = 0; it < 2000; ++it) {
    const double n = 0.5 * (g + y / g);
    if (!(n < g)) break;
    g = n;
  }
  return g;
}

// Per-layer data of the fast path, one 16-byte record: w = x_i 2^-53 (so k * w = (k 2^-53) x_i
// exactly, both rounded once) and the acceptance bound kmax: for a 53-bit k,
//   k < kmax  <=>  fl(k * w) < x_{i+1}   (exactly, over all 2^53 values of k),
// i.e. the candidate lies left of the layer above, in the part of the box under the curve.
struct ZigguratLayer {
  std::uint64_t kmax;
  double w;
};

struct ZigguratTables {
  std::array<double, layers + 1> x{};  // x_0 .. x_256 (see above)
  std::array<double, layers + 1> f{};  // f_0 .. f_256
  std::array<ZigguratLayer, layers> layer{};
};

constexpr ZigguratTables make_tables() noexcept {
  ZigguratTables t;
  t.f[0] = 0.0;
  t.x[1] = r;
  t.f[1] = cx_exp(-0.5 * r * r);
  t.x[0] = v / t.f[1];
  for (int i = 1; i < layers - 1; ++i) {
    t.f[i + 1] = t.f[i] + v / t.x[i];
    t.x[i + 1] = cx_sqrt(-2.0 * cx_log(t.f[i + 1]));
  }
  t.f[layers] = 1.0;
  t.x[layers] = 0.0;
  for (int i = 0; i < layers; ++i) {
    const double w = t.x[i] * two_pow_m53;
    const double bound = t.x[i + 1];
    auto below = [&](std::uint64_t k) { return static_cast<double>(static_cast<std::int64_t>(k)) * w < bound; };
    // Estimate, then step to the exact boundary (k -> fl(k w) is monotone).
    std::uint64_t k = static_cast<std::uint64_t>(bound / t.x[i] * 9007199254740992.0);
    while (k > 0 && !below(k - 1)) --k;
    while (below(k)) ++k;
    t.layer[i] = {k, w};
  }
  return t;
}

}  // namespace ziggurat_detail

inline constexpr ziggurat_detail::ZigguratTables ziggurat_tables = ziggurat_detail::make_tables();

namespace ziggurat_detail {
// The parts of one trial of RandomStream::normal() on its word u (layer i = u & 0xFF, k = u >> 11):
// step 1's candidate x = fl(k w_i) and its test k < kmax_i, the sign bit 8 of u, and step 3, the
// wedge test of a layer i >= 1 with the next word.
[[nodiscard]] constexpr double trial_x(std::uint64_t u) noexcept {
  return static_cast<double>(static_cast<std::int64_t>(u >> 11)) * ziggurat_tables.layer[u & 0xFF].w;
}
[[nodiscard]] constexpr bool fast_accepts(std::uint64_t u) noexcept {
  return (u >> 11) < ziggurat_tables.layer[u & 0xFF].kmax;
}
// x >= 0 with the sign bit 8 of u.
[[nodiscard]] constexpr double with_sign(double x, std::uint64_t u) noexcept {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) | (u & 0x100) << 55);
}
// The wedge test accepts x if wedge_y(u, next) < wedge_bound(x).
[[nodiscard]] constexpr double wedge_y(std::uint64_t u, std::uint64_t next) noexcept {
  const auto& t = ziggurat_tables;
  const auto i = static_cast<unsigned>(u & 0xFF);
  return t.f[i] + u64_to_closed_open(next) * (t.f[i + 1] - t.f[i]);
}
[[nodiscard]] inline double wedge_bound(double x) noexcept { return std::exp(-0.5 * x * x); }
}  // namespace ziggurat_detail

// ------------------------------------------------------------------ RandomStream

// A sequence of random numbers identified by (seed, stream, substream); see the layout above.
// Cheap to construct (no Philox call until the first draw), copyable; copies continue
// identically. Not thread-safe (one object per thread / per event).
class RandomStream {
 public:
  // substream must be < 2^32 (std::out_of_range otherwise). The words start at block
  // first_block (normal_triple() continues its streams at block 1).
  RandomStream(std::uint64_t seed, std::uint64_t stream, std::uint64_t substream, std::uint32_t first_block = 0)
      : key_{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)},
        block_(first_block),
        substream_(static_cast<std::uint32_t>(substream)),
        stream_lo_(static_cast<std::uint32_t>(stream)),
        stream_hi_(static_cast<std::uint32_t>(stream >> 32)) {
    if (substream >> 32) throw std::out_of_range("RandomStream: substream >= 2^32");
  }

  // The same stream from block `block` on, whose words (random_block(seed, stream, substream,
  // block)) the caller has computed (e.g. in vector lanes): continues identically. block < 2^32 - 1.
  RandomStream(std::uint64_t seed, std::uint64_t stream, std::uint64_t substream, std::uint32_t block,
               const std::array<std::uint32_t, 4>& words)
      : RandomStream(seed, stream, substream, block + 1) {
    for (std::uint32_t j = 0; j < 4; ++j) buf_[4 + j] = words[j];
    pos_ = 4;
  }

  // Next 32-bit word of the sequence.
  std::uint32_t next_u32() {
    if (pos_ == buffer_words) refill();
    return buf_[pos_++];
  }

  // Next two words, first = low half.
  std::uint64_t next_u64() {
    if (pos_ <= buffer_words - 2) [[likely]] {
      const std::uint64_t v = buf_[pos_] | static_cast<std::uint64_t>(buf_[pos_ + 1]) << 32;
      pos_ += 2;
      return v;
    }
    const std::uint64_t lo = next_u32();
    return lo | static_cast<std::uint64_t>(next_u32()) << 32;
  }

  // Uniform on the grid {k 2^-53 : k = 1, ..., 2^53 - 1}, i.e. in (0,1), never 0 or 1, 53-bit
  // resolution, mean exactly 1/2. Built from the top 53 bits of next_u64(); k = 0 (probability
  // 2^-53) is rejected and a new word drawn.
  double uniform() {
    std::uint64_t k;
    do {
      k = next_u64() >> 11;
    } while (k == 0);
    return static_cast<double>(static_cast<std::int64_t>(k)) * two_pow_m53;
  }

  // Uniform on {k 2^-53 : k = 0, ..., 2^53 - 1} subset of [0,1), one next_u64() per call.
  double uniform_closed_open() { return u64_to_closed_open(next_u64()); }

  // N(0,1) by the 256-layer ziggurat (tables: ziggurat_tables, see ziggurat_detail). One trial:
  //   u = next_u64();  i = u & 0xFF (layer);  s = bit 8 of u (sign, 1 = negative);
  //   k = u >> 11 (53 bits; bits 9, 10 unused);  x = fl(k 2^-53 x_i)   [in [0, x_i]]
  //   1. x < x_{i+1}:  accept x                                  (k < kmax_i; 98.5% of trials)
  //   2. i = 0 (x >= r):  tail, Marsaglia (1964): repeat a = -ln(U1)/r, b = -ln(U2) until
  //      2b > a^2, accept r + a; U1, U2 = u64_to_open_closed(next_u64()) in (0, 1]
  //   3. i >= 1 (wedge):  y = f_i + V (f_{i+1} - f_i), V = u64_to_closed_open(next_u64());
  //      accept x if y < exp(-x^2/2) (std::exp), else start a new trial
  //   return s ? -x : x  (the sign bit is set, so x = 0 can come out as -0.0).
  // Layer, sign and magnitude come from disjoint bits of one word, so the layer index is
  // independent of the uniform (Doornik 2005). Every accepted point lies under f, and every such
  // point is reachable with the same density, so the result is exactly N(0,1) up to the 2^-53
  // grid of k and double rounding. Mean cost: 1.0067 trials, about 1.022 next_u64() per normal.
  // The wedge and tail use libm's std::exp / std::log; the fast path is exact IEEE arithmetic.
  // |z| <= r + 53 ln 2 / r = 13.71 (U1 >= 2^-53).
  double normal() { return normal(next_u64()); }

  // normal() with the first trial's word u given (normal_triple()); further trials draw from here.
  double normal(std::uint64_t u) {
    if (ziggurat_detail::fast_accepts(u)) [[likely]]
      return ziggurat_detail::with_sign(ziggurat_detail::trial_x(u), u);
    return normal_slow(u);
  }

 private:
  // Steps 2 and 3 of normal() for the rejected first word u, then further trials until one is
  // accepted. Out of line, so that the fast path inlines small.
  [[gnu::noinline]] double normal_slow(std::uint64_t u) {
    using namespace ziggurat_detail;
    for (;;) {
      const double x = trial_x(u);
      if (fast_accepts(u)) return with_sign(x, u);
      if ((u & 0xFF) == 0) {
        double a, b;
        do {
          a = -std::log(u64_to_open_closed(next_u64())) / r;
          b = -std::log(u64_to_open_closed(next_u64()));
        } while (!(b + b > a * a));
        return with_sign(r + a, u);
      }
      if (wedge_y(u, next_u64()) < wedge_bound(x)) return with_sign(x, u);
      u = next_u64();
    }
  }

  // Computes the next two blocks (block_, block_ + 1) at once: the Philox latency, not its
  // throughput, bounds a draw loop, and two interleaved blocks cost little more than one. The
  // word sequence is the same as block by block. block_ + 1 must be <= 2^32 - 1 (a stream from an
  // odd first block ends before block 2^32 - 1). Out of line (once per 4 draws), which keeps the
  // inlined draw functions small.
  [[gnu::noinline]] void refill() {
    if (block_ >= 0xFFFFFFFFu) [[unlikely]]
      throw std::length_error("RandomStream: more than 2^32 Philox blocks drawn from one stream");
    philox_detail::philox4x32_two({static_cast<std::uint32_t>(block_), substream_, stream_lo_, stream_hi_},
                                  key_, buf_);
    block_ += 2;
    pos_ = 0;
  }

  static constexpr std::uint32_t buffer_words = 8;
  std::array<std::uint32_t, buffer_words> buf_{};
  std::array<std::uint32_t, 2> key_;
  std::uint64_t block_;  // next block to compute; only < 2^32 - 1 is used
  std::uint32_t substream_;
  std::uint32_t stream_lo_;
  std::uint32_t stream_hi_;
  std::uint32_t pos_ = buffer_words;  // buffer_words = buffer empty
};

// ------------------------------------------------------------------ stateless helpers

// The 4 words of block `block` of (seed, stream, substream); substream must be < 2^32
// (only its low 32 bits are used here, no check).
[[nodiscard]] constexpr std::array<std::uint32_t, 4> random_block(std::uint64_t seed, std::uint64_t stream,
                                                                 std::uint64_t substream,
                                                                 std::uint32_t block) noexcept {
  return philox4x32({block, static_cast<std::uint32_t>(substream), static_cast<std::uint32_t>(stream),
                     static_cast<std::uint32_t>(stream >> 32)},
                    {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)});
}

// ------------------------------------------------------------------ normal triples

// The 64-bit first-trial word of normal k (0, 1, 2) of a triple, in normal(u)'s form, from the
// triple's block b (layout above): u = b_k << 32 | sign << 8 | layer, so u >> 11 = b_k 2^21.
[[nodiscard]] constexpr std::uint64_t triple_trial_word(const std::array<std::uint32_t, 4>& b, int k) noexcept {
  return std::uint64_t{b[k]} << 32 | std::uint64_t{(b[3] >> (24 + k)) & 1u} << 8 | ((b[3] >> (8 * k)) & 0xFFu);
}

// The three normals of a triple given its block 0, b, and its stream from block 1 on, rest
// (layout above).
inline void normal_triple(const std::array<std::uint32_t, 4>& b, RandomStream rest, double* out) {
  for (int k = 0; k < 3; ++k) out[k] = rest.normal(triple_trial_word(b, k));
}

// The three normals of (seed, stream, substream): the definition random_batch.hpp computes in bulk.
inline void normal_triple(std::uint64_t seed, std::uint64_t stream, std::uint32_t substream, double* out) {
  // (rest calls Philox only if a trial is rejected)
  normal_triple(random_block(seed, stream, substream, 0), RandomStream(seed, stream, substream, 1), out);
}

}  // namespace edbd
