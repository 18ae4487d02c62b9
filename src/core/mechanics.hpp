#pragma once
// Closed forms that turn sphere parameters and the engine's counters into physical quantities,
// one home for each (docs/physics.md secs. 3 and 6).
namespace edbd {

// Moment of inertia of a sphere of mass m, radius a and inertia factor k: I = k m a^2 (solid
// sphere k = 2/5, thin shell 2/3).
inline double moment_of_inertia(double inertia_factor, double mass, double radius) {
  return inertia_factor * mass * radius * radius;
}

// Kinetic temperature from the mean translational kinetic energy per particle:
// kT = 2 <E_tr>/3 (equipartition, physics.md sec. 6).
inline double kinetic_temperature(double translational_energy_per_particle) {
  return 2.0 * translational_energy_per_particle / 3.0;
}

// Compressibility factor from the collision virial W = sum over collisions of r_ij.dp_ij,
// accumulated by N spheres over a time t at temperature kT (physics.md sec. 6):
// Z = PV/(N kT) = 1 + W/(3 N kT t).
inline double virial_compressibility_factor(double virial, double n_particles, double kT, double time) {
  return 1.0 + virial / (3.0 * n_particles * kT * time);
}

}  // namespace edbd
