#pragma once
// Free rotation of a sphere (physics.md sec. 1) and the sweeps of the Brownian bath (sec. 4):
// at every rotational redraw time k dt_r every particle is brought there (free flight and free
// rotation) and gets the spin w = sqrt(kT/I) (z_0, z_1, z_2), z the first three normals of the
// stream (seed, rotational redraw k, particle id); at every translational redraw every particle
// is brought there the same way, spins kept. The sweeps run eight particles per step (two groups
// of four vector lanes) with exactly the operations of the scalar code (same bits on every
// instruction set); particles they cannot take (the rare rotation by more than 0.06 rad, which
// needs sin and cos, or none at all) go through the scalar code.
#include <cstdint>

#include "core/contact_kernel.hpp"
#include "core/vec.hpp"

namespace edbd {

// q <- exp(w dt / 2) (x) q for the space-frame angular velocity w, renormalised.
void rotate_free(Quat& q, const Vec3& w, double dt);

// The particles' arrays a sweep works on (index i of each is particle i).
struct SpinRedrawSweep {
  Kinematics* kin;
  Quat* orientation;
  Vec3* spin;
  uint64_t* epoch;         // index of the last rotational redraw applied (null: no bath)
  const double* inertia;
  const double* normals;   // 3 per particle: the redraw's normals
  double kT;
  double time;             // the redraw time, index * dt_r
  uint64_t index;          // the redraw index
};

// For every particle i < n whose last redraw is index - 1 (at a local time <= time): free flight
// and free rotation to `time`, then the redrawn spin, epoch = index, local time = time. As the
// engine's lazy advance() would do, bit for bit. Particles in any other state are untouched.
void sweep_spin_redraw(const SpinRedrawSweep& s, uint32_t n);
// The same by the scalar code only (for tests).
void sweep_spin_redraw_scalar(const SpinRedrawSweep& s, uint32_t n);

// Free flight and free rotation of every particle i < n that has had every redraw up to
// `index` (epoch == index; every particle when epoch is null, i.e. without a rotational bath)
// to `time` (no redraw may lie in between): advance(i, time) without redraws, bit for bit and in
// the same lanes as sweep_spin_redraw. Spins and epochs stay; inertia, normals and kT are not
// read. Particles in any other state are untouched.
void sweep_free_motion(const SpinRedrawSweep& s, uint32_t n);
// The same by the scalar code only (for tests).
void sweep_free_motion_scalar(const SpinRedrawSweep& s, uint32_t n);

}  // namespace edbd
