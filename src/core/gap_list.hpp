#pragma once
// Second-level list of the bulk re-prediction (Simulation::predict_all): the listed pairs that the
// pre-filter's wide records of the last build keep, and what decides when it must be rebuilt
// (contact_kernel.hpp, within_gap_budget, with the proof).
#include <cstdint>
#include <vector>

#include "core/contact_kernel.hpp"
#include "core/vec.hpp"

namespace edbd {

struct GapList {
  std::vector<uint32_t> first, second;  // the pairs
  std::vector<NearRecord> wide;         // wide records of the build
  std::vector<Vec3> reference;          // positions at the build
  std::vector<double> budget;           // swept length of the wide record, or infinity
  std::vector<uint8_t> relisted;        // 1 for a particle whose list was rebuilt since the build
  std::vector<uint32_t> relisted_ids;   // those particles
  std::vector<uint32_t> candidate_first, candidate_second;  // scratch: their pairs, to be filtered
  bool built = false;

  void mark_relisted(uint32_t i) {
    if (!built || relisted[i]) return;
    relisted[i] = 1;
    relisted_ids.push_back(i);
  }
  std::size_t memory_bytes() const {
    const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return bytes(first) + bytes(second) + bytes(wide) + bytes(reference) + bytes(budget) + bytes(relisted) +
           bytes(relisted_ids) + bytes(candidate_first) + bytes(candidate_second);
  }
};

}  // namespace edbd
