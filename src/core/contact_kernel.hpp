#pragma once
// Batched collision prediction of one particle against many (physics.md section 2): the
// engine's hot loop. The candidates' hot records are gathered into short arrays, then all
// contact times are computed in one branch-free loop that the compiler vectorises, then the
// caller takes the earliest. Every time is computed with exactly the operations, in exactly the
// order, of predict_collision() (prediction.hpp) on the separation given by Box::nearby_image:
// correctly rounded IEEE adds, multiplies, divisions and square roots only (no FMA), so every
// instruction set gives the same bits. The widest variant the CPU supports is chosen once at
// start-up (SSE2, the x86-64 baseline, or AVX2); tests compare all variants bit for bit.
#include <cstdint>
#include <vector>

#include "core/vec.hpp"

namespace edbd {

// Hot record of one particle: everything a pair prediction reads of a partner, in one 64-byte
// cache line. Free flight is lazy: the position is valid at local_time.
struct alignas(64) Kinematics {
  Vec3 position;  // within a neighbour skin of the box
  double local_time;
  Vec3 velocity;
  double radius;
};
static_assert(sizeof(Kinematics) == 64, "one cache line per particle");

// The particle whose partners are predicted, at time now.
struct ContactProbe {
  Vec3 position, velocity;
  double radius, now, box_edge;
};

// Candidates per call of contact_times.
inline constexpr uint32_t contact_batch = 32;

// The contact time of `probe` with particle j after its free flight to probe.now (skipped
// when every candidate's local time is probe.now), i.e. predict_collision(nearby_image(r_i -
// r_j), v_i - v_j, a_i + a_j): infinity for receding or missing pairs, 0 for approaching pairs
// in contact.
//
// contact_times: tau[k] for the candidates ids[k], k < count <= contact_batch.
using ContactTimesKernel = void (*)(const Kinematics* kin, const uint32_t* ids, uint32_t count,
                                    const ContactProbe& probe, double* tau);
// earliest_contact: the first k (in list order) with the smallest tau[k] < deadline, any count;
// index = count when no contact comes before the deadline.
struct EarliestContact {
  double tau;
  uint32_t index;
};
using EarliestContactKernel = EarliestContact (*)(const Kinematics* kin, const uint32_t* ids,
                                                  uint32_t count, const ContactProbe& probe,
                                                  double deadline);
// contacts_before_at_now: the candidates (all at probe.now, count <= contact_batch) whose
// contact time tau[k] is below `deadline`, compacted in list order: hit[m] = k and tau[m] for m
// below the returned number. The AVX2 variant skips the square root and division of blocks of
// four candidates that cannot touch before the deadline (cannot_touch_before, prediction.hpp);
// the times given are those of contact_times in every variant.
using ContactsBeforeKernel = uint32_t (*)(const Kinematics* kin, const uint32_t* ids, uint32_t count,
                                          const ContactProbe& probe, double deadline, uint32_t* hit,
                                          double* tau);
struct ContactKernels {
  const char* name;
  ContactTimesKernel times_at_now;                // all candidates at probe.now
  EarliestContactKernel earliest_after_free_flight;
  ContactsBeforeKernel contacts_before_at_now;
};
// The variant chosen for this CPU.
const ContactKernels& contact_kernels();
// Every variant this CPU can run (for tests).
std::vector<ContactKernels> available_contact_kernels();

}  // namespace edbd
