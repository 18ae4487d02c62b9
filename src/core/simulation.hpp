#pragma once
// The Simulation owns the particle state and runs the event loop: exact hard-sphere collisions,
// near-neighbour list updates, and (optionally) Brownian velocity redraws (physics.md sections 1-4).
//
// Neighbour scheme (near-neighbour lists, after Donev, Torquato and Stillinger 2005): each
// particle owns a list centre c_i; i and j are listed as neighbours when |c_i - c_j| < a_i + a_j
// + skin. A particle is never further than skin/2 from its centre (its "list exit" is an event),
// so unlisted pairs cannot touch. On exit the particle's centre moves to its position and its
// list is rebuilt from a cell list of the centres (centres move only then: no cell crossings).
//
// Event scheme: each particle holds exactly one pending event, its earliest collision or list
// exit, in a bucket calendar ordered by (time, particle id) (event_calendar.hpp). A collision
// event stores the partner's collision counter at prediction time; if the partner collided since,
// the event is stale and the particle is simply re-predicted (it is never executed). Free flight
// is lazy: a particle's position is valid at its own local time and is advanced only when it
// takes part in an event. Predictions run batched over a particle's list (contact_kernel.hpp);
// each particle's data for them is one 64-byte record, the rest is kept apart.
//
// Brownian mode: every dt_t all particles are brought to the redraw time, all velocities are
// redrawn and all events re-predicted; predictions never look past the next redraw (the
// horizon). Rotational redraws every dt_r: all particles are brought to the redraw time and
// their spins redrawn (rotation.hpp); events stay valid (spins do not move centres). The normals
// come from a counter-based generator (seed, redraw index, particle id), drawn in batches
// (random_batch.hpp), so any restart reproduces the same draws.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/box.hpp"
#include "core/cell_list.hpp"
#include "core/collision_rules.hpp"
#include "core/contact_kernel.hpp"
#include "core/event_calendar.hpp"
#include "core/gap_list.hpp"
#include "core/image_counters.hpp"
#include "core/neighbour_lists.hpp"
#include "core/particle_property.hpp"
#include "core/particles.hpp"

namespace edbd {

struct SimulationOptions {
  CollisionRule rule = SmoothRule{};
  double kT = 1.0;                                   // thermal energy of the Brownian bath
  double translational_redraw_interval = infinity;   // dt_t; infinity = Newtonian
  double rotational_redraw_interval = infinity;      // dt_r; infinity = no rotational bath
  double tc_time = 0.0;  // TC model: a collision within tc_time of a particle's last one is elastic
  uint64_t seed = 0;     // seeds the Brownian redraws
  // Minimum near-neighbour list skin, in largest contact distances: 0.55 is the fastest for the
  // Newtonian liquid at phi = 0.494 (N = 1372; 0.4 rebuilt twice as often, 0.6 and 0.7 no faster).
  double neighbour_skin = 0.55;
};

struct SimulationCounters {
  uint64_t collisions = 0;
  uint64_t list_rebuilds = 0;       // near-neighbour list rebuilds of one particle
  uint64_t stale_events = 0;        // invalidated predictions popped and re-predicted
  uint64_t elastic_tc_collisions = 0;
  uint64_t translational_redraws = 0;
  uint64_t predictions = 0;         // full re-predictions of one particle
  uint64_t pair_checks = 0;         // pairs considered by them (predict_all: all listed pairs)
  double virial = 0.0;              // sum over collisions of r_ij . dp_ij (physics.md sec. 6)
  double energy_change = 0.0;       // kinetic energy change summed over collisions
};

// Everything a Simulation needs to continue bit for bit: the lazy particle state and the
// engine's own bookkeeping (a checkpoint). Produced by Simulation::checkpoint(), consumed by
// Simulation::resume(); the I/O layer stores it verbatim.
struct EngineState {
  ParticleState particles;                 // positions at each particle's local time
  double box_edge = 0.0;
  double time = 0.0;
  double horizon = infinity;
  uint64_t next_redraw_index = 1;
  double orientation_reference = 0.0;
  double skin = 0.0;
  std::vector<Vec3> list_centre;
  std::vector<uint32_t> neighbour_count;   // per particle
  std::vector<uint32_t> neighbour_ids;     // concatenated lists, in their exact order
  std::vector<double> event_time;
  std::vector<uint32_t> event_partner;
  std::vector<uint32_t> partner_count;
  std::vector<uint32_t> collision_count;
  std::vector<double> last_collision;      // empty without the TC model
  std::vector<uint64_t> spin_epoch;        // empty without rotational redraws
  SimulationCounters counters;
};

class Simulation {
 public:
  Simulation(ParticleState particles, Box box, SimulationOptions options);
  // Continues a checkpointed run; the options must be those of the run that wrote it (checked
  // where the state shows them). Throws std::invalid_argument for an inconsistent state.
  static Simulation resume(EngineState state, SimulationOptions options);
  EngineState checkpoint() const;

  // Executes every event before t_end (and a redraw falling exactly on t_end) and sets time() =
  // t_end. Splitting a run into several calls gives bitwise the same trajectory.
  void run_until(double t_end);
  // As run_until, but also stops right after max_collisions collisions (time() is then that
  // collision's time); true when t_end was reached. Chunked calls give the same trajectory.
  bool run_until(double t_end, uint64_t max_collisions);
  // Executes events until `count` more collisions have happened; time() is then the time of the
  // last one.
  void run_collisions(uint64_t count);

  double time() const { return now_; }
  std::size_t size() const { return kin_.size(); }
  const Box& box() const { return box_; }
  const SimulationOptions& options() const { return options_; }
  const SimulationCounters& counters() const { return counters_; }
  double neighbour_skin() const { return skin_; }  // in length units
  void reset_counters() { counters_ = SimulationCounters{}; }

  // Observation at time(): none of these change the trajectory.
  Vec3 position(uint32_t i) const;            // folded into the box
  Vec3 unwrapped_position(uint32_t i) const;
  Vec3 velocity(uint32_t i) const { return kin_[i].velocity; }
  Vec3 spin(uint32_t i) const;
  Quat orientation(uint32_t i) const;
  double mass(uint32_t i) const { return mass_[i]; }
  double radius(uint32_t i) const { return kin_[i].radius; }
  double inertia(uint32_t i) const { return inertia_[i]; }
  double translational_kinetic_energy() const;
  double rotational_kinetic_energy() const;
  Vec3 total_momentum() const;
  // min over listed pairs of |r_ij| / (a_i + a_j) at time(); >= 1 for a valid state.
  double min_separation_ratio() const;
  // A copy of the particle state with every particle at time(): positions folded, spins and
  // orientations advanced (what a plain state file stores).
  ParticleState snapshot() const;
  // The lazy internal state (positions at local times), for checkpoints.
  ParticleState lazy_state() const;
  // Memory held by the engine, for the benchmark's bytes-per-particle figure.
  std::size_t memory_bytes() const;

 private:
  static constexpr uint32_t no_event = UINT32_MAX;
  struct ResumeTag {};
  Simulation(ResumeTag, EngineState state, SimulationOptions options);
  void take_particles(ParticleState&& s);            // into the hot/cold layout
  void initialise_flags();

  void advance(uint32_t i, double t);                 // free flight of i to time t
  void advance_rotation(uint32_t i, Quat& q, Vec3& w, uint64_t& epoch, double from,
                        double to) const;
  void predict(uint32_t i);                           // earliest event of i from now_
  // Starts loading the records predict(i) reads (i's list must be loaded or prefetched), so that
  // these cache misses overlap other work; no effect on results.
  void prefetch_neighbours(uint32_t i) const;
  double list_exit_time(uint32_t i) const;            // from now_, i advanced to now_
  Vec3 separation(uint32_t i, uint32_t j) const;      // r_i - r_j at now_, minimum image
  bool execute_next_event_before(double t_limit);     // false when no event before t_limit
  void execute_collision(uint32_t i, uint32_t j);
  void rebuild_list(uint32_t i);                      // centre of i to its position, new list
  // The cell of i's list centre (cell_list.hpp: a particle's cell is not stored).
  uint32_t centre_cell(uint32_t i) const { return cells_.cell_at(list_centre_[i].centre); }
  // Calls f(j) for every accepted j whose list centre is within reach of i's (list criterion).
  template <class Accept, class F>
  void for_each_centre_within_reach(uint32_t i, Accept accept, F&& f);
  void initialise_redraws();
  bool execute_redraw_until(double t_limit);          // the next global redraw, if <= t_limit
  void translational_redraw();
  void rotational_redraw();
  void predict_all();
  void build_gap_list(double deadline);               // from all listed pairs, at now_
  void relist_gap_pairs();                            // the pairs of relisted particles anew
  // Position of j in i's list (predict_all's tie-break, the order predict(i) takes them in).
  uint32_t list_position(uint32_t i, uint32_t j) const;
  void build_all_lists();
  void check_no_overlaps() const;

  // Particle data: the hot record (contact_kernel.hpp) and, apart, what events rarely read.
  std::vector<Kinematics> kin_;
  ImageCounters image_;                       // box crossings, for unwrapped positions
  ParticleProperty mass_;                     // one value where all masses are equal
  ParticleProperty inertia_;                  // one value where all moments of inertia are equal
  std::vector<double> bath_inertia_;          // per particle, only with a rotational bath (its sweep
                                              // loads I in vector lanes)
  std::vector<Vec3> spin_;                    // at local time
  std::vector<Quat> orientation_;             // at local time (or orientation_reference_)
  Box box_;
  SimulationOptions options_;
  double skin_;                               // in length units
  CellList cells_;                            // cells of the list centres
  std::vector<ListCentre> list_centre_;       // (contact_kernel.hpp)
  ParticleProperty radius_;                   // the list criterion's radii, one value where all are equal
                                              // (as in kin_: its candidates' records are not read)
  std::vector<uint32_t> within_reach_;        // scratch of for_each_centre_within_reach
  NeighbourLists neighbours_;
  std::vector<double> event_time_;
  std::vector<uint32_t> event_partner_;       // partner id, N for a list exit, or no_event
  std::vector<uint32_t> partner_count_;       // partner's collision counter at prediction
  std::vector<uint32_t> collision_count_;
  std::vector<double> last_collision_;        // only with the TC model
  std::vector<uint64_t> spin_epoch_;          // index of the last rotational redraw applied
  std::vector<double> redraw_normals_;        // Brownian redraws, 3 per particle
  std::vector<NearRecord> near_;              // predict_all's pre-filter, only with a translational bath
  GapList gap_;                               // and its second-level list
  EventCalendar calendar_;
  SimulationCounters counters_;
  double now_ = 0.0;
  double horizon_ = infinity;                 // predictions never reach past this time
  uint64_t next_redraw_index_ = 1;            // next translational redraw at index * dt_t
  uint64_t next_spin_redraw_ = 1;             // next rotational redraw at index * dt_r
  double spin_redraw_time_ = infinity;        // next_spin_redraw_ * dt_r
  bool rule_changes_spins_ = false;
  bool spins_change_ = false;                 // orientations tracked per particle
  double orientation_reference_ = 0.0;        // where spins never change: q valid here
};

}  // namespace edbd
