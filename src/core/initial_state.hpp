#pragma once
// Initial configurations (physics.md section 5). Radii, masses and inertia are taken from the
// given state; only positions, velocities, spins and orientations are set.
#include <array>
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace edbd {

// Total sphere volume sum (4/3) pi a_i^3.
double sphere_volume(const ParticleState& s);

// FCC lattice of N = 4 n^3 sites in the cubic box of packing fraction phi, each particle
// displaced uniformly inside a ball of radius f (r_max - a_max), r_max = half the
// nearest-neighbour distance and f = displacement_fraction in [0, 1], which can never overlap.
// Throws for N not of the form 4 n^3 or phi above what the lattice holds for these radii.
Box place_on_fcc_lattice(ParticleState& s, double phi, uint64_t seed,
                         double displacement_fraction = 1.0);

// Random sequential insertion in the box of packing fraction phi; throws when a particle cannot
// be placed within max_attempts tries (insertion jams near phi ~ 0.38; use it below ~0.3).
Box place_randomly(ParticleState& s, double phi, uint64_t seed, uint64_t max_attempts = 1000000);

// Renumbers the particles along a Z-curve of the cells of a cell list of one largest contact
// distance (CellList::z_curve_order: particles of one cell keep their order), each with all its
// data, so that neighbours get nearby ids and share cache lines and pages. Random insertion and
// compression leave ids in random order in space, which costs large systems per collision (README).
void sort_along_z_curve(ParticleState& s, const Box& box);

// Particle k of the result is particle order[k] of s, with all its data (order: a permutation).
void renumber_particles(ParticleState& s, const std::vector<uint32_t>& order);

// Maxwell-Boltzmann velocities N(0, kT/m_i) with zero total momentum, rescaled so that the
// translational kinetic energy is exactly (3/2)(N - 1) kT; spins N(0, kT/I_i), rescaled so that
// the rotational kinetic energy is exactly (3/2) N kT.
void assign_maxwell_boltzmann(ParticleState& s, double kT, uint64_t seed);

// Uniformly random orientations (Haar measure on the unit quaternions).
void assign_random_orientations(ParticleState& s, uint64_t seed);

}  // namespace edbd
