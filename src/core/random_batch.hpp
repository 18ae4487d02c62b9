#pragma once
// Batched normal deviates for the Brownian redraws: the first three normals of many streams
// (seed, stream, substream = particle id) at once, bitwise equal to three RandomStream::normal()
// calls on each stream (random.hpp). The Philox blocks of eight streams are computed in the lanes
// of vector registers (integer arithmetic: the same bits on every instruction set); the
// ziggurat's fast path then takes the words; a stream whose first three words are not all
// accepted by the fast path (about 4.5 % of them) is drawn again by RandomStream itself.
#include <cstdint>
#include <vector>

namespace edbd {

// out[3 l + k] = normal k (k = 0, 1, 2) of RandomStream(seed, stream, first + l), l < count.
using NormalTriplesKernel = void (*)(uint64_t seed, uint64_t stream, uint32_t first,
                                     uint32_t count, double* out);
struct NormalTriplesVariant {
  const char* name;
  NormalTriplesKernel run;
};
// The variant chosen for this CPU.
const NormalTriplesVariant& normal_triples_variant();
// Every variant this CPU can run (for tests).
std::vector<NormalTriplesVariant> available_normal_triples();

inline void normal_triples(uint64_t seed, uint64_t stream, uint32_t first, uint32_t count, double* out) {
  normal_triples_variant().run(seed, stream, first, count, out);
}

}  // namespace edbd
