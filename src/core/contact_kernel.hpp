#pragma once
// Batched collision prediction of one particle against many (physics.md section 2): the
// engine's hot loop. The candidates' hot records are gathered into short arrays, then all
// contact times are computed in one branch-free loop that the compiler vectorises, then the
// caller takes the earliest. Every time is computed with exactly the operations, in exactly the
// order, of predict_collision() (prediction.hpp) on the separation given by Box::nearby_image:
// correctly rounded IEEE adds, multiplies, divisions and square roots only (no FMA), so every
// instruction set gives the same bits. The widest variant the CPU supports is chosen once at
// start-up (SSE2, the x86-64 baseline, or AVX2); tests compare all variants bit for bit.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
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
// Pre-filter of the bulk re-prediction (Simulation::predict_all: all particles at one time, one
// deadline T): a 16-byte record per particle, the position in float and a reach e_i >= a_i + s_i +
// s_i^2 / (2 a_i), s_i >= |v_i| T, plus rounding margins (near_record). near_candidates
// keeps the later candidates ids[k] > self (k < count <= contact_batch) in list order, except those
// whose float minimum-image distance to `self` exceeds e_self + e_j: kept_self[m] = self and
// kept[m] = ids[k] for m below the number kept (both arrays need room for count + 7 entries); the
// later candidates are counted in `considered`. 22 kB of records for N = 1372 (the 64-byte ones
// take 88 kB); 8 pairs per AVX2 vector, no branch on the outcome. A dropped pair has contact time
// tau >= T as contact_times and pair_times_at_now compute it, so the contacts of the kept
// pairs before T are those of all, bit for bit.
//
// Proof. u = 2^-24 and eps = 2^-53 (unit roundoffs), S = a_i + a_j, U = |v_i| + |v_j| (exact
// norms), X_i the double and x_i the float coordinates, P_i = max |X_i| over the components, d the
// kernel's separation (double ops, nearby_image), b, c, disc as in predict_collision, beta = -b.
// near_record sets e_i = infinity (pair kept) unless 2^-100 <= T <= 2^100, L <= 2^40, a_i >=
// 2^-40, P_i <= 2^40 and e_i <= 2^40.
// (1) Distance. With D = min(|Delta|, ||Delta| - L|), Delta = X_i - X_j, the float component m_x =
// min(|x_i - x_j|, ||x_i - x_j| - L|) (float ops, L rounded to float) is within 2^-21 (P_i + P_j +
// L) of D_x, and the kernel's |d_x| = |Delta + k L|, k in {-1, 0, 1}, up to 2^-50 (P_i + P_j + L),
// is at least D_x less that; so |d| >= |m| - sqrt(3) 2^-21 (1 + 2^-20)(P_i + P_j + L). Dropped means
// fl(|m|^2) > fl(fl(e_i + e_j)^2), so (errors (1 + u)^3 and (1 - u)^3; underflows negligible as
// e_i >= 2^-40) |m| > (1 - 2^-22)(e_i + e_j); with e_i = float((a_i + s_i + s_i^2 / (2 a_i))(1 +
// 2^-18) + 2^-20 (P_i + L / 2)) this gives |d| > (1 + 2^-19) X0, X0 = S + U T + (s_i^2 / a_i + s_j^2
// / a_j) / 2.
// (2) Geometry. sqrt(S^2 + U^2 T^2) <= S + U^2 T^2 / (2 S) and U^2 T^2 / S <= (s_i + s_j)^2 / (a_i +
// a_j) <= s_i^2 / a_i + s_j^2 / a_j, so X0 >= X = U T + sqrt(S^2 + U^2 T^2), the root of X^2 - 2 X U
// T - S^2 = 0.
// (3) Kernel rounding. c >= (1 - rho)|d|^2 - (1 + rho) S^2 and beta <= (1 + rho)|d| U, rho = 2^-50
// (underflows add less than 2^-1000 |d|^2 resp. 2^-1000 beta when beta >= 2^-500). With y = |d| / X
// >= 1 + 2^-19: c - 2 beta T >= (1 - rho) y^2 X^2 - (1 + rho) y (2 X U T + S^2) = y X^2 ((1 - rho) y
// - 1 - rho) >= 2^-20 X^2 >= 2^-98.
// (4) Time. c > 0 by (3); b >= 0 or disc < 0 give infinity. Else disc <= fl(b^2), and beta <=
// 2^500 (|d| <= 2^43, |v| <= 2^140). For beta >= 2^-500, sqrt(fl(b^2)) = beta, so the denominator
// is <= 2 beta and tau >= fl(c / (2 beta)) >= T by (3). For beta < 2^-500 the denominator is <=
// 2^-499 and tau >= fl(c 2^499) >= 2^401 > T.
struct alignas(16) NearRecord {
  float x, y, z, reach;
};
static_assert(sizeof(NearRecord) == 16, "four floats");
// The record of one particle (radius > 0) for the deadline T, with the reach of the proof.
inline NearRecord near_record(const Kinematics& k, double deadline, double box_edge) {
  const Vec3& r = k.position;
  const double p = std::max({std::fabs(r.x()), std::fabs(r.y()), std::fabs(r.z())});
  // s >= |v| T: the computed norm errs by less than 3 eps
  const double s = std::sqrt(k.velocity.squaredNorm()) * (1.0 + 0x1p-40) * deadline, a = k.radius;
  const double e = (a + s + s * s / (2.0 * a)) * (1.0 + 0x1p-18) + 0x1p-20 * (p + 0.5 * box_edge);
  const bool bounded = deadline >= 0x1p-100 && deadline <= 0x1p100 && box_edge <= 0x1p40 && a >= 0x1p-40 &&
                       p <= 0x1p40 && e <= 0x1p40;
  return {static_cast<float>(r.x()), static_cast<float>(r.y()), static_cast<float>(r.z()),
          bounded ? static_cast<float>(e) : std::numeric_limits<float>::infinity()};
}
struct NearCandidates {
  uint32_t considered, kept;
};
// box_edge: float(L).
using NearCandidatesKernel = NearCandidates (*)(const NearRecord* near, const uint32_t* ids, uint32_t count,
                                                uint32_t self, float box_edge, uint32_t* kept_self, uint32_t* kept);
// pair_times_at_now: tau[k] for probe kin[first[k]] and candidate kin[second[k]], k < count, all at
// one time: contact_times, bit for bit. tau needs room for count rounded up to a multiple of 4.
using PairTimesKernel = void (*)(const Kinematics* kin, const uint32_t* first, const uint32_t* second, uint32_t count,
                                 double box_edge, double* tau);

struct ContactKernels {
  const char* name;
  ContactTimesKernel times_at_now;                // all candidates at probe.now
  EarliestContactKernel earliest_after_free_flight;
  NearCandidatesKernel near_candidates;
  PairTimesKernel pair_times_at_now;
};
// The variant chosen for this CPU.
const ContactKernels& contact_kernels();
// Every variant this CPU can run (for tests).
std::vector<ContactKernels> available_contact_kernels();

}  // namespace edbd
