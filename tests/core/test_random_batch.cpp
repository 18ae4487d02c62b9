// The batched normal deviates (src/core/random_batch.hpp) equal normal_triple(), bit for bit, for
// every instruction-set variant this CPU runs: the fast path, the streams that need the
// ziggurat's wedge or tail, partial batches and large substreams. (test_random.cpp checks
// normal_triple() against its documented layout.)
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/random.hpp"
#include "core/random_batch.hpp"
#include "support/instruction_sets.hpp"

using namespace edbd;

TEST_CASE("random batch: normal triples equal normal_triple() bit for bit", "[random batch]") {
  const std::vector<NormalTriplesVariant> variants = available_normal_triples();
  INFO(variants.size() << " variants, chosen: " << normal_triples_variant().name);
  int mismatches = 0, slow = 0, checked = 0;
  for (uint64_t seed : {uint64_t{0}, uint64_t{45}, uint64_t{0xDEADBEEFCAFEF00D}}) {
    for (uint64_t stream : {make_stream_id(RandomPurpose::translational_redraw, 1),
                            make_stream_id(RandomPurpose::rotational_redraw, 123456789),
                            make_stream_id(RandomPurpose::general, (uint64_t{1} << 56) - 1)}) {
      for (uint32_t first : {0u, 5u, 4294967000u, 4294967093u}) {  // the last: up to 2^32 - 1
        const uint32_t count = 203;  // not a multiple of any lane count
        std::vector<double> reference(3 * count);
        for (uint32_t l = 0; l < count; ++l) {
          normal_triple(seed, stream, first + l, &reference[3 * l]);
          // would the fast path accept all three first trials? (else the wedge/tail ran)
          const auto block = random_block(seed, stream, first + l, 0);
          bool fast = true;
          for (int k = 0; k < 3; ++k) {
            const uint64_t u = triple_trial_word(block, k);
            fast = fast && (u >> 11) < ziggurat_tables.layer[u & 0xFF].kmax;
          }
          slow += !fast;
        }
        for (const NormalTriplesVariant& v : variants) {
          std::vector<double> out(3 * count, -1.0);
          v.run(seed, stream, first, count, out.data());
          mismatches += std::memcmp(out.data(), reference.data(), out.size() * sizeof(double)) != 0;
          ++checked;
        }
      }
    }
  }
  INFO(checked << " batches, " << slow << " streams needed the slow path");
  CHECK(mismatches == 0);
  CHECK(slow > 30);  // the slow path is exercised (expected 4.5 % of 5481 streams)
}

TEST_CASE("random batch: every instruction set of this CPU has its variant, the widest is chosen", "[random batch]") {
  std::vector<std::string> names;
  for (const NormalTriplesVariant& v : available_normal_triples()) names.emplace_back(v.name);
  CHECK(names == test_support::expected_variant_names("scalar"));
  CHECK(names.back() == normal_triples_variant().name);
}

namespace {

// The triple of (seed, stream, substream) by the batch of `count` streams from `first` (which
// contains it), checked against normal_triple() for every variant, with the words after the
// batch's output left alone.
int batch_mismatches(uint64_t seed, uint64_t stream, uint32_t first, uint32_t count) {
  std::vector<double> reference(3 * std::size_t{count} + 5, -7.0);
  for (uint32_t l = 0; l < count; ++l) normal_triple(seed, stream, first + l, &reference[3 * l]);
  int mismatches = 0;
  for (const NormalTriplesVariant& v : available_normal_triples()) {
    std::vector<double> out(reference.size(), -7.0);
    v.run(seed, stream, first, count, out.data());
    mismatches += std::memcmp(out.data(), reference.data(), out.size() * sizeof(double)) != 0;
  }
  return mismatches;
}

// How the triple of a stream continues after its first trials (random.hpp): from its blocks 0 and
// 1, as normal() draws.
enum class Continuation { fast, wedge_accepts, wedge_then_trial, wedge_then_more, tail, several };

Continuation continuation(uint64_t seed, uint64_t stream, uint32_t substream) {
  using namespace ziggurat_detail;
  const auto b = random_block(seed, stream, substream, 0), c = random_block(seed, stream, substream, 1);
  int failed = 0;
  uint64_t u = 0;
  for (int k = 0; k < 3; ++k)
    if (!fast_accepts(triple_trial_word(b, k))) {
      ++failed;
      u = triple_trial_word(b, k);
    }
  if (failed == 0) return Continuation::fast;
  if (failed > 1) return Continuation::several;
  if ((u & 0xFF) == 0) return Continuation::tail;
  if (wedge_y(u, c[0] | uint64_t{c[1]} << 32) < wedge_bound(trial_x(u))) return Continuation::wedge_accepts;
  return fast_accepts(c[2] | uint64_t{c[3]} << 32) ? Continuation::wedge_then_trial : Continuation::wedge_then_more;
}

}  // namespace

TEST_CASE("random batch: every continuation of a rejected first trial, in every lane and step position",
          "[random batch]") {
  const uint64_t seed = 2024, stream = make_stream_id(RandomPurpose::rotational_redraw, 77);
  // the first few streams of each kind (the rarest, wedge_then_more, about 3e-4 of the streams)
  std::vector<std::vector<uint32_t>> found(6);
  for (uint32_t s = 300; s < 400000; ++s) {
    auto& f = found[static_cast<int>(continuation(seed, stream, s))];
    if (f.size() < 3) f.push_back(s);
  }
  int mismatches = 0, batches = 0;
  for (int kind = 1; kind < 6; ++kind) {
    INFO("continuation " << kind);
    REQUIRE(found[kind].size() == 3);
    for (const uint32_t s : found[kind])
      for (uint32_t offset = 0; offset < 300; offset += offset < 40 ? 1 : 37) {  // lanes, sets, steps, chunks
        mismatches += batch_mismatches(seed, stream, s - offset, offset + 1 + offset % 5);
        ++batches;
      }
  }
  INFO(batches << " batches");
  CHECK(mismatches == 0);
}

TEST_CASE("random batch: every batch length, the output's end left alone", "[random batch]") {
  int mismatches = 0;
  for (uint32_t count = 0; count < 600; count += count < 70 ? 1 : 13)
    mismatches += batch_mismatches(9, make_stream_id(RandomPurpose::translational_redraw, count), 11 * count, count);
  CHECK(mismatches == 0);
}
