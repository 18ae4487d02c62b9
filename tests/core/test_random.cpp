// Tests of src/core/random.hpp: Philox4x32-10 known answers, stream layout and determinism,
// and statistical checks of uniform(), normal() and normal_triple().
//
// All statistical tests use fixed seeds, so each one either always passes or always fails;
// the tolerances are 4 standard errors (two-sided probability 6.3e-5 for a correct generator)
// or a stated significance level, so a pass is not luck of the tuning.
#include <catch2/catch.hpp>

#include "core/random.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <string_view>
#include <utility>
#include <vector>

using namespace edbd;

namespace {

using Words4 = std::array<std::uint32_t, 4>;
using Words2 = std::array<std::uint32_t, 2>;

constexpr std::uint64_t test_seed = 0x2545F4914F6CDD1Dull;

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Kolmogorov-Smirnov statistic D_n = sup |F_n(x) - F(x)| of a sample against the N(0,1) CDF
// (sorts the sample in place).
double ks_statistic_normal(std::vector<double>& x) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = normal_cdf(x[i]);
    d = std::max(d, std::max(static_cast<double>(i + 1) / n - f, f - static_cast<double>(i) / n));
  }
  return d;
}

// The engine's normals (the Brownian redraws): normal_triple() of substreams 0 .. 999 of redraw
// events 0, 1, 2, ..., three values each, in order.
struct TripleSource {
  std::uint64_t seed;
  RandomPurpose purpose;
  long drawn = 0;
  std::array<double, 3> z{};
  double operator()() {
    const long triple = drawn / 3;
    const long k = drawn++ % 3;
    if (k == 0)
      normal_triple(seed, make_stream_id(purpose, static_cast<std::uint64_t>(triple / 1000)),
                    static_cast<std::uint32_t>(triple % 1000), z.data());
    return z[k];
  }
};

// Raw moments about zero, sum_i x_i^p / n for p = 1..4.
struct Moments {
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
};
template <class Draw>
Moments raw_moments(int n, Draw draw) {
  Moments m;
  for (int i = 0; i < n; ++i) {
    const double x = draw(i), x2 = x * x;
    m.m1 += x;
    m.m2 += x2;
    m.m3 += x2 * x;
    m.m4 += x2 * x2;
  }
  m.m1 /= n;
  m.m2 /= n;
  m.m3 /= n;
  m.m4 /= n;
  return m;
}

}  // namespace

TEST_CASE("random: Philox4x32-10 reproduces the Random123 known-answer vectors") {
  // Random123 distribution, tests/kat_vectors, lines "philox4x32 10 <ctr0..3> <key0..1> <out0..3>":
  // the all-zero input, the all-ones input, and the hex digits of pi (0x243f6a88 85a308d3 ...).
  struct Kat {
    Words4 ctr;
    Words2 key;
    Words4 out;
  };
  const std::array<Kat, 3> kats{{
      {{0x00000000u, 0x00000000u, 0x00000000u, 0x00000000u},
       {0x00000000u, 0x00000000u},
       {0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u}},
      {{0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu},
       {0xffffffffu, 0xffffffffu},
       {0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu}},
      {{0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u},
       {0xa4093822u, 0x299f31d0u},
       {0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u}},
  }};
  for (const Kat& k : kats) {
    const Words4 got = philox4x32(k.ctr, k.key);
    CHECK(got == k.out);
  }
  // Usable at compile time (checked at run time so that a wrong value fails a test, not the build).
  constexpr Words4 zero = philox4x32({0, 0, 0, 0}, {0, 0});
  CHECK(zero == kats[0].out);
}

TEST_CASE("random: stream id and counter layout follow the documented bit layout") {
  CHECK(make_stream_id(RandomPurpose::general, 0) == 0u);
  CHECK(make_stream_id(RandomPurpose::translational_redraw, 0x123456789ABCDEull) == 0x04123456789ABCDEull);
  CHECK(make_stream_id(RandomPurpose::rotational_redraw, max_event_index) == 0x05FFFFFFFFFFFFFFull);
  CHECK_THROWS_AS(make_stream_id(RandomPurpose::initial_positions, max_event_index + 1), std::out_of_range);
  CHECK_THROWS_AS(RandomStream(1, 2, std::uint64_t{1} << 32), std::out_of_range);
  CHECK_NOTHROW(RandomStream(1, 2, 0xFFFFFFFFull));

  // Word k of a fresh stream is word k%4 of philox4x32({k/4, substream, stream_lo, stream_hi},
  // {seed_lo, seed_hi}).
  const std::uint64_t seed = 0x0123456789ABCDEFull;
  const std::uint64_t stream = make_stream_id(RandomPurpose::initial_velocities, 0xA1B2C3D4E5ull);
  const std::uint32_t substream = 77;
  RandomStream s(seed, stream, substream);
  for (std::uint32_t block = 0; block < 3; ++block) {
    const Words4 w = philox4x32({block, substream, 0xB2C3D4E5u, 0x020000A1u}, {0x89ABCDEFu, 0x01234567u});
    CHECK(w == random_block(seed, stream, substream, block));
    for (int j = 0; j < 4; ++j) CHECK(s.next_u32() == w[j]);
  }

  // next_u64 takes two consecutive words, low half first, also across a block boundary.
  RandomStream a(seed, stream, substream), b(seed, stream, substream);
  a.next_u32();
  b.next_u32();
  for (int i = 0; i < 10; ++i) {
    const std::uint64_t lo = a.next_u32();
    const std::uint64_t hi = a.next_u32();
    CHECK(b.next_u64() == (lo | hi << 32));
  }
}

TEST_CASE("random: the bit-to-double maps hit their documented end points") {
  CHECK(u64_to_closed_open(0) == 0.0);
  CHECK(u64_to_closed_open(~std::uint64_t{0}) == 1.0 - 0x1p-53);
  CHECK(u64_to_closed_open(~std::uint64_t{0}) < 1.0);
  CHECK(u64_to_open_closed(0) == 0x1p-53);
  CHECK(u64_to_open_closed(~std::uint64_t{0}) == 1.0);
  // uniform() returns k * 2^-53 with 1 <= k <= 2^53 - 1: both ends stay inside (0, 1).
  CHECK(static_cast<double>((std::uint64_t{1} << 53) - 1) * two_pow_m53 < 1.0);
  CHECK(1.0 * two_pow_m53 > 0.0);
}

TEST_CASE("random: streams are deterministic and distinct streams differ") {
  const std::uint64_t stream = make_stream_id(RandomPurpose::translational_redraw, 12345);
  constexpr int n = 1000;
  auto draw = [&](std::uint64_t seed, std::uint64_t st, std::uint64_t sub) {
    RandomStream s(seed, st, sub);
    std::vector<std::uint64_t> v(n);
    for (auto& x : v) x = s.next_u64();
    return v;
  };
  const auto ref = draw(test_seed, stream, 3);
  CHECK(draw(test_seed, stream, 3) == ref);

  // Any change of seed, stream (event index or purpose) or substream changes the sequence; for a
  // good generator no position coincides (probability ~ n 2^-64).
  const std::vector<std::vector<std::uint64_t>> others{
      draw(test_seed, stream, 4),
      draw(test_seed, stream + 1, 3),
      draw(test_seed, make_stream_id(RandomPurpose::rotational_redraw, 12345), 3),
      draw(test_seed ^ 1, stream, 3),
      draw(test_seed ^ (std::uint64_t{1} << 63), stream, 3),
      draw(test_seed, stream ^ (std::uint64_t{1} << 40), 3),
  };
  for (const auto& o : others) {
    int equal = 0;
    for (int i = 0; i < n; ++i) equal += (o[i] == ref[i]);
    CHECK(equal == 0);
  }

  // A copy continues exactly like the original, also from the middle of a Philox block.
  RandomStream s(test_seed, stream, 9);
  (void)s.normal();
  (void)s.next_u32();
  RandomStream t = s;
  for (int i = 0; i < 101; ++i) CHECK(s.normal() == t.normal());
  for (int i = 0; i < 10; ++i) CHECK(s.uniform() == t.uniform());

  // A stream from a later first block is the tail of the whole stream, also when given that
  // block's words (the batched normal triples start their streams at block 1 that way).
  for (const std::uint32_t first : {1u, 2u, 7u}) {
    RandomStream whole(test_seed, stream, 9), from(test_seed, stream, 9, first),
        given(test_seed, stream, 9, first, random_block(test_seed, stream, 9, first));
    for (std::uint32_t j = 0; j < 4 * first; ++j) (void)whole.next_u32();
    for (int i = 0; i < 50; ++i) {
      const std::uint64_t w = whole.next_u64();
      CHECK(from.next_u64() == w);
      CHECK(given.next_u64() == w);
    }
  }

  // Normal draws of neighbouring substreams (particles) are uncorrelated: |r| < 4/sqrt(n).
  constexpr int m = 100000;
  RandomStream p0(test_seed, stream, 0), p1(test_seed, stream, 1);
  double sxy = 0;
  for (int i = 0; i < m; ++i) sxy += p0.normal() * p1.normal();
  CHECK(std::abs(sxy / m) < 4.0 / std::sqrt(static_cast<double>(m)));
}

TEST_CASE("random: the ziggurat tables have equal layer areas and the documented end points") {
  namespace zd = ziggurat_detail;
  const auto& t = ziggurat_tables;
  // r and v are the doubles nearest to the 60-digit solution quoted in random.hpp.
  CHECK(std::abs(zd::r - 3.6541528853610087716) <= 0.5 * 0x1p-51);
  CHECK(std::abs(zd::v - 0.0049286732339746553474) <= 0.5 * 0x1p-60);
  CHECK(t.x[1] == zd::r);  // the base layer's box ends at r
  CHECK(t.x[0] == zd::v / std::exp(-0.5 * zd::r * zd::r));
  CHECK(t.x[zd::layers] == 0.0);
  CHECK(t.f[0] == 0.0);
  CHECK(t.f[zd::layers] == 1.0);

  // Every layer has area v (1e-12 relative), computed here with libm, independently of the
  // constexpr exp/log used to build the tables. Layer 0 = base box + tail; layer 255 = top cap,
  // whose area equal to v is the closing condition that fixes r.
  auto f = [](double x) { return std::exp(-0.5 * x * x); };
  const double tail = std::sqrt(std::acos(-1.0) / 2.0) * std::erfc(zd::r / std::sqrt(2.0));
  double worst = std::abs((zd::r * f(zd::r) + tail) / zd::v - 1.0);
  for (int i = 1; i < zd::layers; ++i) {
    const double top = i + 1 < zd::layers ? f(t.x[i + 1]) : 1.0;
    worst = std::max(worst, std::abs(t.x[i] * (top - f(t.x[i])) / zd::v - 1.0));
  }
  INFO("max relative deviation of a layer area from v = " << worst);
  CHECK(worst < 1e-12);

  for (int i = 0; i < zd::layers; ++i) {
    INFO("layer " << i);
    REQUIRE(t.x[i + 1] < t.x[i]);
    REQUIRE(t.f[i + 1] > t.f[i]);
    if (i >= 1) REQUIRE(std::abs(t.f[i] / f(t.x[i]) - 1.0) < 1e-14);  // f_i = f(x_i)
    // Fast-path record: w = x_i 2^-53, and k < kmax exactly when fl(k 2^-53 x_i) < x_{i+1}.
    const auto& l = t.layer[i];
    REQUIRE(l.w == t.x[i] * 0x1p-53);
    REQUIRE(l.kmax < (std::uint64_t{1} << 53));
    auto x_of = [&](std::uint64_t k) { return static_cast<double>(k) * 0x1p-53 * t.x[i]; };
    if (l.kmax > 0) REQUIRE(x_of(l.kmax - 1) < t.x[i + 1]);
    REQUIRE(x_of(l.kmax) >= t.x[i + 1]);
  }
  CHECK(t.layer[zd::layers - 1].kmax == 0);  // the top cap has no box under the curve
}

namespace {

// normal() written out from its documentation in random.hpp, on the raw words of a second stream,
// counting which branch produced each value.
struct ZigguratReference {
  RandomStream w;
  long fast = 0, tail = 0, wedge_accept = 0, wedge_reject = 0;

  double next() {
    for (;;) {
      const std::uint64_t u = w.next_u64();
      const int i = static_cast<int>(u & 0xFF);
      if (const auto z = trial(i, (u >> 8) & 1, static_cast<double>(u >> 11) * 0x1p-53 * ziggurat_tables.x[i]))
        return *z;
    }
  }

  // One trial in layer i with candidate x >= 0: the signed value if accepted; the tail and the
  // wedge test draw from w.
  std::optional<double> trial(int i, bool negative, double x) {
    const auto& t = ziggurat_tables;
    auto sign = [&](double z) { return negative ? -z : z; };
    if (x < t.x[i + 1]) {
      ++fast;
      return sign(x);
    }
    if (i == 0) {
      ++tail;
      const double r = ziggurat_detail::r;
      double a, b;
      do {
        a = -std::log(static_cast<double>((w.next_u64() >> 11) + 1) * 0x1p-53) / r;
        b = -std::log(static_cast<double>((w.next_u64() >> 11) + 1) * 0x1p-53);
      } while (!(2.0 * b > a * a));
      return sign(r + a);
    }
    const double y = t.f[i] + static_cast<double>(w.next_u64() >> 11) * 0x1p-53 * (t.f[i + 1] - t.f[i]);
    if (y < std::exp(-0.5 * x * x)) {
      ++wedge_accept;
      return sign(x);
    }
    ++wedge_reject;
    return std::nullopt;
  }
};

}  // namespace

TEST_CASE("random: normal() is the documented ziggurat on the stream's words") {
  // 1e6 values, bit-identical to the reference (std::bit_cast also compares the sign of zero).
  constexpr long n = 1000000;
  RandomStream s(test_seed, 42, 5);
  ZigguratReference ref{RandomStream(test_seed, 42, 5)};
  for (long j = 0; j < n; ++j) {
    const double got = s.normal(), want = ref.next();
    if (std::bit_cast<std::uint64_t>(got) != std::bit_cast<std::uint64_t>(want)) {
      INFO("value " << j << ": normal() = " << got << ", reference = " << want);
      REQUIRE(false);
    }
  }
  // Both consumed the same words.
  CHECK(s.next_u64() == ref.w.next_u64());

  // All branches were exercised, with the expected frequencies (4 SE). Per trial:
  //   P(fast) = (1/256) sum_i x_{i+1}/x_i,  P(tail) = (1/256)(1 - r/x_0),
  //   P(wedge accept) = 1 - P(fast) - P(tail) - P(wedge reject), and the fraction of accepted
  //   trials is sqrt(pi/2) / (256 v).
  const auto& t = ziggurat_tables;
  double p_fast = 0.0;
  for (int i = 0; i < 256; ++i) p_fast += t.x[i + 1] / t.x[i] / 256.0;
  const double p_tail = (1.0 - t.x[1] / t.x[0]) / 256.0;
  const double p_accept = std::sqrt(std::acos(-1.0) / 2.0) / (256.0 * ziggurat_detail::v);
  const double trials = static_cast<double>(ref.fast + ref.tail + ref.wedge_accept + ref.wedge_reject);
  auto within = [&](long count, double p) {
    INFO("count " << count << ", expected " << p * trials);
    CHECK(std::abs(count - p * trials) < 4.0 * std::sqrt(trials * p * (1.0 - p)));
  };
  INFO("trials " << trials << ": fast " << ref.fast << ", tail " << ref.tail << ", wedge accepted "
                 << ref.wedge_accept << ", wedge rejected " << ref.wedge_reject);
  CHECK(ref.tail > 100);
  CHECK(ref.wedge_reject > 100);
  within(ref.fast, p_fast);
  within(ref.tail, p_tail);
  within(ref.wedge_reject, 1.0 - p_accept);
  CHECK(std::abs(p_accept - 0.99332) < 1e-5);

  // Reproducibility contract: the first values of one stream, exactly.
  RandomStream g(0x0123456789ABCDEFull, make_stream_id(RandomPurpose::translational_redraw, 1), 2);
  const std::array<double, 6> golden{0x1.17308d804f1f1p-1,  0x1.0faf6ed8b13e4p+0,  -0x1.4180363243f53p+0,
                                     -0x1.97c3a7364e8fdp-3, -0x1.3bd84b50797e5p-2, 0x1.e499ee349f3ddp-1};
  for (double z : golden) CHECK(g.normal() == z);
}

TEST_CASE("random: normal_triple() is the documented one-block layout") {
  // 3e5 triples of 300 events x 1000 particles, bit-identical to the layout of random.hpp written
  // out: block 0 of the stream, normal k's first trial in layer b3 bits 8k..8k+7, sign b3 bit
  // 24 + k, candidate b_k 2^-32 x_i; a rejected trial continues on the words from block 1 on.
  const auto& t = ziggurat_tables;
  long first_fast = 0, first_trials = 0, slow_triples = 0;
  for (std::uint64_t event = 0; event < 300; ++event)
    for (std::uint32_t p = 0; p < 1000; ++p) {
      const std::uint64_t stream = make_stream_id(RandomPurpose::rotational_redraw, event);
      double got[3];
      normal_triple(test_seed, stream, p, got);
      const Words4 b = random_block(test_seed, stream, p, 0);
      ZigguratReference ref{RandomStream(test_seed, stream, p, 1)};
      for (int k = 0; k < 3; ++k) {
        const int i = static_cast<int>((b[3] >> (8 * k)) & 0xFF);
        const long fast_before = ref.fast;
        const auto z = ref.trial(i, (b[3] >> (24 + k)) & 1, static_cast<double>(b[k]) * 0x1p-32 * t.x[i]);
        first_fast += ref.fast - fast_before;
        ++first_trials;
        const double want = z ? *z : ref.next();
        if (std::bit_cast<std::uint64_t>(got[k]) != std::bit_cast<std::uint64_t>(want)) {
          INFO("event " << event << ", particle " << p << ", normal " << k << ": " << got[k] << " != " << want);
          REQUIRE(false);
        }
      }
      slow_triples += ref.tail + ref.wedge_accept + ref.wedge_reject > 0;
    }
  // The first trials took the fast path with the ziggurat's probability (4 SE), and the others
  // ran: P(fast) = (1/256) sum_i x_{i+1}/x_i.
  double p_fast = 0.0;
  for (int i = 0; i < 256; ++i) p_fast += t.x[i + 1] / t.x[i] / 256.0;
  const double n = static_cast<double>(first_trials);
  INFO(first_fast << " of " << first_trials << " first trials fast, " << slow_triples << " triples slow");
  CHECK(std::abs(first_fast - p_fast * n) < 4.0 * std::sqrt(n * p_fast * (1.0 - p_fast)));
  CHECK(slow_triples > 10000);  // about 4.5 % of 3e5

  // Reproducibility contract: the first triples of one redraw event, exactly.
  const std::uint64_t stream = make_stream_id(RandomPurpose::translational_redraw, 1);
  std::array<double, 6> first{};
  normal_triple(0x0123456789ABCDEFull, stream, 0, first.data());
  normal_triple(0x0123456789ABCDEFull, stream, 1, first.data() + 3);
  const std::array<double, 6> golden{0x1.d12dec52ff7a6p-2,  0x1.64ce00ef38dc5p-2, 0x1.2446598226067p+1,
                                     -0x1.eb3af393aa796p-2, 0x1.9ae2b2fa4a911p-5, 0x1.1447782150fe9p-3};
  for (std::size_t j = 0; j < first.size(); ++j) CHECK(first[j] == golden[j]);
}

TEST_CASE("random: uniform() lies in (0,1) with mean 1/2 and variance 1/12") {
  // n = 1e6. Tolerances are 4 standard errors:
  //   mean:      SE = sqrt(Var U / n) = sqrt(1/12 / n) = 2.89e-4
  //   variance:  SE = sqrt((mu4 - sigma^4) / n) = sqrt((1/80 - 1/144) / n) = sqrt(1/180 / n) = 7.45e-5
  constexpr int n = 1000000;
  RandomStream s(test_seed, make_stream_id(RandomPurpose::general, 1), 0);
  std::vector<double> u(n);
  double lo = 1.0, hi = 0.0, sum = 0.0;
  for (auto& x : u) {
    x = s.uniform();
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    sum += x;
  }
  CHECK(lo > 0.0);
  CHECK(hi < 1.0);
  const double mean = sum / n;
  double ss = 0.0;
  for (double x : u) ss += (x - mean) * (x - mean);
  const double var = ss / (n - 1);
  CHECK(std::abs(mean - 0.5) < 4.0 * std::sqrt(1.0 / 12.0 / n));
  CHECK(std::abs(var - 1.0 / 12.0) < 4.0 * std::sqrt(1.0 / 180.0 / n));

  // Chi-square over 100 equal bins: critical value chi2_{0.999}(df = 99) = 148.23 (significance 0.001).
  constexpr int bins = 100;
  std::array<int, bins> count{};
  for (double x : u) ++count[static_cast<int>(x * bins)];
  const double expected = static_cast<double>(n) / bins;
  double chi2 = 0.0;
  for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
  CHECK(chi2 < 148.23);

  // uniform_closed_open(): in [0,1), mean 1/2 within 4 SE.
  RandomStream c(test_seed, make_stream_id(RandomPurpose::general, 2), 0);
  double csum = 0.0, clo = 1.0, chi = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = c.uniform_closed_open();
    csum += x;
    clo = std::min(clo, x);
    chi = std::max(chi, x);
  }
  CHECK(std::abs(csum / n - 0.5) < 4.0 * std::sqrt(1.0 / 12.0 / n));
  CHECK(clo >= 0.0);
  CHECK(chi < 1.0);
}

TEST_CASE("random: normal() has mean 0, variance 1, skewness 0 and fourth moment 3") {
  // n = 1e6 raw moments about 0 of N(0,1); tolerance 4 SE, SE = sqrt(Var(x^p) / n):
  //   E x   = 0, Var x   = 1                 -> SE = sqrt(1/n)  = 1.0e-3
  //   E x^2 = 1, Var x^2 = E x^4 - 1 = 2     -> SE = sqrt(2/n)  = 1.4e-3
  //   E x^3 = 0, Var x^3 = E x^6 = 15        -> SE = sqrt(15/n) = 3.9e-3
  //   E x^4 = 3, Var x^4 = E x^8 - 9 = 96    -> SE = sqrt(96/n) = 9.8e-3
  constexpr int n = 1000000;
  const double sn = std::sqrt(static_cast<double>(n));
  auto check = [&](const Moments& m) {
    CHECK(std::abs(m.m1) < 4.0 * 1.0 / sn);
    CHECK(std::abs(m.m2 - 1.0) < 4.0 * std::sqrt(2.0) / sn);
    CHECK(std::abs(m.m3) < 4.0 * std::sqrt(15.0) / sn);
    CHECK(std::abs(m.m4 - 3.0) < 4.0 * std::sqrt(96.0) / sn);
  };
  SECTION("one long stream") {
    RandomStream s(test_seed, make_stream_id(RandomPurpose::translational_redraw, 7), 11);
    check(raw_moments(n, [&](int) { return s.normal(); }));
  }
  SECTION("many short streams, 3 normal() each") {
    check(raw_moments(n, [&](int i) {
      const int event = i / 3;
      RandomStream s(test_seed, make_stream_id(RandomPurpose::translational_redraw, event), event % 1000);
      double z = 0.0;
      for (int k = 0; k <= i % 3; ++k) z = s.normal();
      return z;
    }));
  }
  SECTION("normal_triple() of many streams (engine usage)") {
    TripleSource triples{test_seed, RandomPurpose::translational_redraw};
    check(raw_moments(n, [&](int) { return triples(); }));
  }
}

TEST_CASE("random: normal() passes a Kolmogorov-Smirnov test against the N(0,1) CDF") {
  // n = 1e6 draws, fixed seed. Reject if sqrt(n) D_n > 1.9495, the 0.999 quantile of the
  // asymptotic Kolmogorov distribution (significance 0.001).
  constexpr int n = 1000000;
  const double critical = 1.9495 / std::sqrt(static_cast<double>(n));
  std::vector<double> x(n), shifted(n);
  SECTION("one long stream") {
    RandomStream s(test_seed, make_stream_id(RandomPurpose::initial_velocities, 0), 0);
    for (int i = 0; i < n; ++i) x[i] = s.normal();
  }
  SECTION("normal_triple() of many streams (engine usage)") {
    TripleSource triples{test_seed, RandomPurpose::rotational_redraw};
    for (int i = 0; i < n; ++i) x[i] = triples();
  }
  for (int i = 0; i < n; ++i) shifted[i] = x[i] + 0.008;  // a 0.008 sigma shift gives D ~ 0.0032 > 0.0019

  const double d_stream = ks_statistic_normal(x);
  const double d_shifted = ks_statistic_normal(shifted);
  INFO("D(normal) = " << d_stream << ", D(shifted) = " << d_shifted << ", critical = " << critical);
  CHECK(d_stream < critical);
  CHECK(d_shifted > critical);  // the test has the power to see a small error
}

TEST_CASE("random: normal() has the N(0,1) tail probabilities and bin frequencies over 1e7 draws") {
  // n = 1e7 values of one stream, and of normal triples.
  constexpr long n = 10000000;
  const double r = ziggurat_detail::r;
  RandomStream s(test_seed, make_stream_id(RandomPurpose::analysis, 3), 1);
  TripleSource triples{test_seed, RandomPurpose::analysis};
  std::function<double()> draw;
  SECTION("one long stream") { draw = [&] { return s.normal(); }; }
  SECTION("normal_triple() of many streams (engine usage)") { draw = std::ref(triples); }

  // 100 equiprobable bins of the N(0,1) CDF: edges q_j = Phi^-1(j/100) by bisection on normal_cdf.
  constexpr int bins = 100;
  std::array<double, bins - 1> edge{};
  for (int j = 1; j < bins; ++j) {
    double lo = -10.0, hi = 10.0;
    for (int it = 0; it < 200 && lo < hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (mid == lo || mid == hi) break;
      (normal_cdf(mid) < j / static_cast<double>(bins) ? lo : hi) = mid;
    }
    edge[j - 1] = hi;
  }
  std::array<long, bins> count{};
  const std::array<double, 5> cut{2.0, 3.0, 3.5, r, 4.0};
  std::array<long, 5> beyond{};
  std::vector<double> tail;  // |z| - r for |z| > r (the tail branch)
  for (long i = 0; i < n; ++i) {
    const double z = draw();
    ++count[std::upper_bound(edge.begin(), edge.end(), z) - edge.begin()];
    const double a = std::abs(z);
    for (std::size_t c = 0; c < cut.size(); ++c) beyond[c] += (a > cut[c]);
    if (a > r) tail.push_back(a);
  }

  {  // P(|z| > c) within 4 binomial standard errors
    for (std::size_t c = 0; c < cut.size(); ++c) {
      const double p = std::erfc(cut[c] / std::sqrt(2.0));  // two-sided
      const double se = std::sqrt(p * (1.0 - p) / n);
      const double phat = static_cast<double>(beyond[c]) / n;
      INFO("P(|z| > " << cut[c] << "): observed " << phat << ", expected " << p << ", (obs - exp)/SE = "
                      << (phat - p) / se);
      CHECK(std::abs(phat - p) < 4.0 * se);
    }
  }
  {  // chi-square over 100 equiprobable bins
    // Critical value chi2_{0.999}(df = 99) = 148.23 (significance 0.001).
    const double expected = static_cast<double>(n) / bins;
    double chi2 = 0.0;
    for (long c : count) chi2 += (c - expected) * (c - expected) / expected;
    INFO("chi2 = " << chi2 << " (df = 99)");
    CHECK(chi2 < 148.23);
  }
  {  // the values beyond r follow the conditional tail distribution (KS)
    // F(a | a > r) = 1 - Q(a)/Q(r), Q(a) = erfc(a/sqrt 2); critical sqrt(m) D = 1.9495 (0.001).
    std::sort(tail.begin(), tail.end());
    const double m = static_cast<double>(tail.size());
    const double qr = std::erfc(r / std::sqrt(2.0));
    double d = 0.0;
    for (std::size_t i = 0; i < tail.size(); ++i) {
      const double f = 1.0 - std::erfc(tail[i] / std::sqrt(2.0)) / qr;
      d = std::max(d, std::max((i + 1) / m - f, f - i / m));
    }
    INFO(m << " values beyond r, sqrt(m) D = " << std::sqrt(m) * d);
    CHECK(m > 2000);
    CHECK(std::sqrt(m) * d < 1.9495);
  }
}

TEST_CASE("random: stage seeds are fixed, distinct per stage and per run seed") {
  using edbd::RunStage;
  using edbd::stage_seed;
  // Known answers (a stability contract: every stage's numbers, hence every result, follow from
  // them): splitmix64 of seed ^ an FNV-1a hash of the stage name, computed independently here.
  // The hash starts from 1469598103934665603, the standard FNV offset basis 14695981039346656037
  // without its last digit, as the code always did (changing it would change every seed).
  const auto reference = [](std::uint64_t seed, std::string_view name) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
    std::uint64_t z = (seed ^ h) + 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  const std::pair<RunStage, const char*> stages[] = {{RunStage::init, "init"},
                                                     {RunStage::equilibrate, "equilibrate"},
                                                     {RunStage::produce, "produce"},
                                                     {RunStage::theory_cooling, "theory-cooling"}};
  std::set<std::uint64_t> seen;
  for (const std::uint64_t seed : {0ull, 1ull, 11ull, 18446744073709551615ull})
    for (const auto& [stage, name] : stages) {
      CHECK(edbd::stage_name(stage) == name);
      CHECK(stage_seed(seed, stage) == reference(seed, name));
      CHECK(seen.insert(stage_seed(seed, stage)).second);
    }
  static_assert(stage_seed(1, RunStage::init) == stage_seed(1, RunStage::init));
}
