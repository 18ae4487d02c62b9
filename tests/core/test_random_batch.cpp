// The batched normal deviates (src/core/random_batch.hpp) equal normal_triple(), bit for bit, for
// every instruction-set variant this CPU runs: the fast path, the streams that need the
// ziggurat's wedge or tail, partial batches and large substreams. (test_random.cpp checks
// normal_triple() against its documented layout.)
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <vector>

#include "core/random.hpp"
#include "core/random_batch.hpp"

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
