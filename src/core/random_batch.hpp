#pragma once
// Batched normal deviates for the Brownian redraws: the normal triples of many streams (seed,
// stream, substream = particle id) at once, bitwise equal to normal_triple() (random.hpp, which
// documents the layout: one Philox block per triple). The Philox blocks of sixteen streams per
// step are computed in the lanes of vector registers, four streams per vector in 64-bit lanes
// (eight with AVX-512F; integer arithmetic: the same bits on every instruction set); the
// ziggurat's fast path then takes the words (AVX2 lanes in both variants); a stream with a first trial
// the fast path rejects (about 4.4 % of them) is completed after the vector work of its chunk of
// streams, from its blocks 0 and 1 (block 1 computed in vector lanes as well): the common case (one
// failed trial, in a wedge) without a branch on the wedge test's outcome, the rest by normal_triple().
#include <cstdint>
#include <vector>

namespace edbd {

// out[3 l + k] = normal k (k = 0, 1, 2) of normal_triple(seed, stream, first + l), l < count.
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
