#pragma once
// Batched collision prediction of one particle against many (physics.md section 2): the
// engine's hot loop. The candidates' hot records are gathered into short arrays, then all
// contact times are computed in one branch-free loop that the compiler vectorises, then the
// caller takes the earliest. Every time is computed with exactly the operations, in exactly the
// order, of predict_collision() (prediction.hpp) on the separation given by Box::nearby_image:
// correctly rounded IEEE adds, multiplies, divisions and square roots only (no FMA), so every
// instruction set gives the same bits. The widest variant the CPU supports is chosen once at
// start-up (SSE2, the x86-64 baseline, AVX2, or AVX-512F: 8 candidates a vector for the contact
// times, the AVX2 pre-filter and redraw kernels); tests compare all variants bit for bit.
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
// The margins of the proofs (steps (1) and (7)), in one place for the scalar functions below and
// the kernels' lanes (contact_kernel.cpp), which must compute the same bits.
namespace near_margin {
inline constexpr double swept_up = 1.0 + 0x1p-40;  // swept_length rounded up
inline constexpr double reach_up = 1.0 + 0x1p-18;  // the reach's relative margin
inline constexpr double reach_absolute = 0x1p-20;  // and its absolute one, per (p + L/2)
inline constexpr double min_deadline = 0x1p-100, max_deadline = 0x1p100;  // bounded records only for
inline constexpr double max_length = 0x1p40, min_radius = 0x1p-40;          // these T, L, p, e and a
inline constexpr double budget_absolute = 0x1p-40;  // within_gap_budget's margin, per (P + L)
inline constexpr double budget_down = 1.0 - 0x1p-40;  // and its roundings down
}  // namespace near_margin

// The swept length s = |v| T (rounded up: the computed norm errs by less than 3 eps).
inline double swept_length(const Kinematics& k, double deadline) {
  return std::sqrt(k.velocity.squaredNorm()) * near_margin::swept_up * deadline;
}
// The record of one particle (radius > 0) for the deadline T and a swept length s >= |v| T, with
// the reach of the proof.
inline NearRecord near_record(const Kinematics& k, double swept, double deadline, double box_edge) {
  const Vec3& r = k.position;
  const double p = std::max({std::fabs(r.x()), std::fabs(r.y()), std::fabs(r.z())});
  const double s = swept, a = k.radius;
  using namespace near_margin;
  const double e = (a + s + s * s / (2.0 * a)) * reach_up + reach_absolute * (p + 0.5 * box_edge);
  const bool bounded = deadline >= min_deadline && deadline <= max_deadline && box_edge <= max_length &&
                       a >= min_radius && p <= max_length && e <= max_length;
  return {static_cast<float>(r.x()), static_cast<float>(r.y()), static_cast<float>(r.z()),
          bounded ? static_cast<float>(e) : std::numeric_limits<float>::infinity()};
}

// Second-level list of the bulk re-prediction (Simulation::predict_all, "gap list"). At a build
// time t_b every listed pair runs through the pre-filter with wide records: near_record with the
// swept length B_i = fl(s_i + h), s_i that of t_b and h > 0 a slack; the kept pairs form the gap
// list, and X_i(t_b) is kept as R_i. B_i is i's budget (infinity when its wide record is
// unbounded: then all its pairs are on the list). A pair linked later (a list rebuild of one of
// its ends) joins the list when these wide records of t_b keep it. At a later deadline T with
// swept lengths s_i, a pair off the list has tau >= T when both ends pass within_gap_budget: an
// unbounded budget, or a bounded record at T and s_i + delta_i + margins <= B_i, delta_i^2 =
// displacement2 = |nearby_image(X_i - R_i)|^2 as computed, extent = max |component| of X_i and R_i.
//
// Proof. D = the torus distance of the stored positions: positions lie within L/4 of the box,
// so D_x = min(|Delta_x|, ||Delta_x| - L|) of step (1) is its component. Y(s_i, s_j) = S + s_i + s_j
// + (s_i^2 / a_i + s_j^2 / a_j) / 2 (>= X0 of step (1) when s_i >= |v_i| T), k(P_i, P_j) = sqrt(3)
// 2^-50 (1 + 2^-20)(P_i + P_j + L), the kernel's error in step (1).
// (5) For a pair dropped by the wide records, step (1) at t_b shows, before it subtracts the
// kernel's error, D(t_b) > (1 + 2^-19) Y(B_i, B_j) + k: it uses only the s in the reach.
// (6) The torus distance is a metric: D(t) >= D(t_b) - Delta_i - Delta_j, Delta_i the torus
// distance of X_i(t) and R_i. The computed image difference d errs by at most 2 eps (|X_i| + |R_i| +
// L) a component, so Delta_i <= |d| + 2^-50 (P_i + P_R + L), P_R = max |component| of R_i.
// (7) within_gap_budget computes room = (B_i - 2^-40 (P + L))(1 - 2^-40) - s_i >= 0 and fl(|d|^2) <=
// fl(room^2 (1 - 2^-40)); with at most four roundings of 2^-53 on each side, |d| < room (1 - 2^-42)
// and room < B_i - s_i - 2^-41 (P + L), P = max(P_i, P_R) (B_i > 0). So B_i - s_i > Delta_i + (2^-41 -
// 2^-49)(P + L) >= Delta_i + sqrt(3) 2^-50 (1 + 2^-20)(P_i + L / 2) (> 0).
// Then (1 + 2^-19)(Y(B) - Y(s)) >= (B_i - s_i) + (B_j - s_j) (the squares only add), and D(t) >
// (1 + 2^-19) Y(s_i, s_j) + k(P_i(t), P_j(t)): the kernel separation at T has |d| > (1 + 2^-19)
// X0, the conclusion of step (1) with bounded records at T, and steps (2) - (4) give tau >= T.
inline bool within_gap_budget(double budget, double swept, double displacement2, double extent, bool bounded,
                              double box_edge) {
  if (!(budget < std::numeric_limits<double>::infinity())) return true;
  using namespace near_margin;
  const double room = (budget - budget_absolute * (extent + box_edge)) * budget_down - swept;
  return bounded && room >= 0.0 && displacement2 <= room * room * budget_down;
}
struct NearCandidates {
  uint32_t considered, kept;
};
// box_edge: float(L).
using NearCandidatesKernel = NearCandidates (*)(const NearRecord* near, const uint32_t* ids, uint32_t count,
                                                uint32_t self, float box_edge, uint32_t* kept_self, uint32_t* kept);
// pair_times_at_now: tau[k] for probe kin[first[k]] and candidate kin[second[k]], k < count, all at
// one time: contact_times, bit for bit. tau needs room for count rounded up to a multiple of 4.
// near_pairs: the pairs (first[k], second[k]), k < count, that near_candidates keeps, in order,
// into kept_first and kept_second (room for count + 7 entries each); returns how many.
using NearPairsKernel = uint32_t (*)(const NearRecord* near, const uint32_t* first, const uint32_t* second,
                                     uint32_t count, float box_edge, uint32_t* kept_first, uint32_t* kept_second);
using PairTimesKernel = void (*)(const Kinematics* kin, const uint32_t* first, const uint32_t* second, uint32_t count,
                                 double box_edge, double* tau);

// Per-particle part of the bulk re-prediction (Simulation::predict_all), every particle at `now`, for
// the deadline T = horizon - now: near[i] = near_record(kin[i], swept_length(kin[i], T), T, box_edge)
// (skipped when near is null); exit_time[i] = list_exit_time(position - centre[i].centre, velocity,
// exit_radius, T), or T with partner[i] = none where fl(now + exit) is not before the horizon, else
// partner[i] = exit_id. within_budget: near and reference are not null (then budget neither) and
// every particle passes within_gap_budget with its new record, displacement |nearby_image(X_i -
// R_i)|^2 and extent max |component| of X_i and R_i; latest = max(0, max_i exit_time[i]). 4
// particles per AVX2 vector, each lane with the scalar operations in their order.
// A near-neighbour list centre alone, 24 bytes: the list criterion's radii are one shared value
// where all are equal (Simulation::radius_), 8 bytes a particle less than a copy beside each centre.
struct ListCentre {
  Vec3 centre;
};
static_assert(sizeof(ListCentre) == sizeof(Vec3), "an array of centres is one of 3-vectors");

struct RedrawParticles {
  const Kinematics* kin;
  const ListCentre* centre;           // list centres
  const Vec3* reference;              // gap list's positions at its build, or null
  const double* budget;               // and its budgets
  double now, horizon, exit_radius, box_edge;
  uint32_t exit_id, none;             // partner of a list exit, of no event before the horizon
};
struct RedrawOutcome {
  double latest;
  bool within_budget;
};
using RedrawRecordsKernel = RedrawOutcome (*)(const RedrawParticles& p, uint32_t count, NearRecord* near,
                                              double* exit_time, uint32_t* partner);

struct ContactKernels {
  const char* name;
  ContactTimesKernel times_at_now;                // all candidates at probe.now
  EarliestContactKernel earliest_after_free_flight;
  NearCandidatesKernel near_candidates;
  NearPairsKernel near_pairs;
  PairTimesKernel pair_times_at_now;
  RedrawRecordsKernel redraw_records;
};
// The variant chosen for this CPU.
const ContactKernels& contact_kernels();
// Every variant this CPU can run (for tests).
std::vector<ContactKernels> available_contact_kernels();

}  // namespace edbd
