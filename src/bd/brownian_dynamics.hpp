#pragma once
// Time-stepping overdamped Brownian dynamics of spheres with a pair potential, without
// hydrodynamic interactions (docs/physics.md section 8). No I/O.
//
// Translation, for particle i with diffusion coefficient D_i (mobility D_i/kT), step n -> n+1:
//   Euler-Maruyama (Ermak & McCammon 1978):
//     r_i <- r_i + (D_i/kT) F_i(r^n) dt + sqrt(2 D_i dt) xi_i^n
//   Leimkuhler-Matthews (Leimkuhler & Matthews 2013, "Rational construction of stochastic numerical
//   methods for molecular sampling", their Brownian limit of BAOAB):
//     r_i <- r_i + (D_i/kT) F_i(r^n) dt + sqrt(2 D_i dt) (xi_i^n + xi_i^(n+1)) / 2
//   Both are weak order 1 along trajectories; the configurational (canonical) averages of
//   Euler-Maruyama have an O(dt) error, those of Leimkuhler-Matthews O(dt^2). Same cost.
// Rotation (central forces exert no torque): every step the orientation turns by the rotation
// vector w = sqrt(2 D_r,i dt) eta_i^n (space frame), q <- exp(w/2) (x) q, so that
// <P_l(u(0).u(n dt))> = f_l(2 D_r dt)^n exactly (physics.md section 8).
//
// Random numbers: xi_i^n and eta_i^n are the first three and the next three normals of the
// counter-based stream (seed, brownian_displacement, step n), substream i (one Philox block pair per
// particle and step). No generator state exists (a resumed run draws the same numbers), and the
// noise of particle i does not depend on the other particles.
//
// Forces are summed over a Verlet list (skin) built from the engine's cell list, or from all
// pairs when the box is too small for one. Positions are folded into the box every step and
// each particle's force is accumulated over its partners in increasing id order, so the forces,
// and hence the trajectory, do not depend on when the list was rebuilt or on the skin: a
// checkpointed and resumed run is bitwise identical to an uninterrupted one.
#include <cstdint>
#include <optional>
#include <vector>

#include "bd/pair_potential.hpp"
#include "core/box.hpp"
#include "core/cell_list.hpp"
#include "core/particles.hpp"

namespace edbd::bd {

enum class Integrator { euler_maruyama, leimkuhler_matthews };

struct BrownianOptions {
  PairPotential potential;
  double kT = 1.0;
  double time_step = 1e-4;                       // dt
  Integrator integrator = Integrator::euler_maruyama;
  std::vector<double> translational_diffusion;   // D_t,i, one per particle (> 0)
  std::vector<double> rotational_diffusion;      // D_r,i, one per particle (>= 0); empty = no rotation
  uint64_t seed = 0;
  double neighbour_skin = 0.25;                  // Verlet skin in units of the largest sigma_ij
};

struct BrownianCounters {
  uint64_t steps = 0;          // steps taken since the counters were reset
  uint64_t list_rebuilds = 0;
  double virial_sum = 0.0;     // sum over those steps of W = sum_{i<j} r_ij . F_ij at the step's start
};

// Everything needed to continue bit for bit (a checkpoint): the particles are the full state.
struct BrownianState {
  ParticleState particles;  // positions folded into the box, image counters, orientations
  double box_edge = 0.0;
  double start_time = 0.0;  // time of step 0
  uint64_t step = 0;
  BrownianCounters counters;
};

// Configurational temperature terms (Rugh 1997; Jepps, Ayton, Evans, physics.md s8): in the
// canonical ensemble <sum_i |F_i|^2> = kT <sum_i laplacian_i U> exactly.
struct ConfigurationalTerms {
  double force_squared = 0.0;  // sum_i |F_i|^2
  double laplacian = 0.0;      // sum_i laplacian_i U = sum_{i<j} 2 (V'' + 2 V'/r)
};

// Diffusion coefficients of the event-driven Brownian bath (physics.md section 4), so that both
// methods describe the same colloids: D_t,i = kT dt_t / (2 m_i), D_r,i = kT dt_r / (2 I_i)
// (dt_r = infinity gives no rotation: an empty vector).
std::vector<double> event_driven_translational_diffusion(const ParticleState& s, double kT, double dt_t);
std::vector<double> event_driven_rotational_diffusion(const ParticleState& s, double kT, double dt_r);

class BrownianDynamics {
 public:
  // Starts at step 0 at start_time. Throws std::invalid_argument for inconsistent options, a box
  // shorter than twice the interaction range plus skin, or non-finite forces (overlapping cores).
  BrownianDynamics(ParticleState particles, Box box, BrownianOptions options, double start_time = 0.0);
  // Continues a checkpoint; the options must be those of the run that wrote it.
  static BrownianDynamics resume(BrownianState state, BrownianOptions options);
  BrownianState checkpoint() const;

  void run_steps(uint64_t n);
  // Steps until the next step would pass t_end (the time grid is start_time + n dt; a t_end within
  // 1e-9 dt of a grid point counts as reaching it). Never steps back.
  void run_until(double t_end);
  // The step index whose time is t (rounded as in run_until).
  uint64_t step_at(double t) const;

  uint64_t step() const { return step_; }
  double time() const { return start_time_ + static_cast<double>(step_) * options_.time_step; }
  double start_time() const { return start_time_; }
  std::size_t size() const { return state_.size(); }
  const Box& box() const { return box_; }
  const BrownianOptions& options() const { return options_; }
  const BrownianCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = BrownianCounters{}; }

  // Observation at time(): none of these change the trajectory.
  const Vec3& position(uint32_t i) const { return state_.position[i]; }  // folded
  Vec3 unwrapped_position(uint32_t i) const;
  const Quat& orientation(uint32_t i) const { return state_.orientation[i]; }
  const std::vector<Vec3>& forces() const { return force_; }  // F_i at time()
  double virial() const { return virial_; }                    // W at time()
  double potential_energy() const;
  ConfigurationalTerms configurational_terms() const;
  // min over interacting pairs of r_ij / (a_i + a_j) (infinity if none closer than the range).
  double min_separation_ratio() const;
  // The particle state at time() (local_time = time(), velocities and spins zero).
  ParticleState snapshot() const;
  const ParticleState& state() const { return state_; }

 private:
  struct ResumeTag {};
  BrownianDynamics(ResumeTag, BrownianState state, BrownianOptions options);
  void check_options() const;
  void prepare();                     // amplitudes, list, forces, noise cache
  void build_list();
  void compute_forces();              // force_ and virial_ at the current positions
  template <bool uniform, class Kernel>
  void accumulate_forces(const Kernel& kernel);
  template <class F>
  void for_each_interacting_pair(F&& f) const;  // f(i, j, d = r_i - r_j, r) within the cutoff
  void step_once();

  ParticleState state_;
  Box box_;
  BrownianOptions options_;
  double start_time_ = 0.0;
  uint64_t step_ = 0;
  BrownianCounters counters_;
  double max_sigma_ = 0.0;            // largest sigma_ij
  double list_radius_ = 0.0;          // cutoff * max_sigma + skin
  bool interacting_ = false;          // epsilon > 0 (else an ideal gas: no list, no forces)
  bool rotation_ = false;
  std::vector<double> drift_;         // D_i dt / kT
  std::vector<double> kick_;          // sqrt(2 D_i dt)
  std::vector<double> turn_;          // sqrt(2 D_r,i dt)
  bool uniform_ = false;              // all radii equal: one sigma for every pair
  std::optional<CellList> cells_;     // of the positions, kept between list builds
  std::vector<uint32_t> cell_;        // cell of each particle in cells_ (of its position at the last build)
  std::vector<uint32_t> list_start_;  // half Verlet list: partners j > i of i, increasing
  std::vector<uint32_t> list_ids_;
  std::vector<Vec3> list_origin_;     // positions at the last build
  std::vector<Vec3> force_;
  double virial_ = 0.0;
  std::vector<Vec3> xi_;              // translational noise of the step (Leimkuhler-Matthews: xi^step)
  std::vector<Vec3> next_xi_;         // Leimkuhler-Matthews: xi^(step + 1)
  std::vector<Vec3> eta_;             // rotational noise of the step (Leimkuhler-Matthews: eta^step)
  std::vector<Vec3> next_eta_;        // Leimkuhler-Matthews: eta^(step + 1)
};

}  // namespace edbd::bd
