// Short demonstration run of the engine: FCC start, Newtonian smooth elastic spheres.
#include <chrono>
#include <cstdio>
#include <exception>

#include "core/initial_state.hpp"
#include "core/mechanics.hpp"
#include "core/simulation.hpp"
#include "core/version.hpp"
#include "theory/hard_sphere_theory.hpp"


int main() try {
  using namespace edbd;
  const double radius = 1.0, mass = 1.0, kT = 1.0, phi = 0.45;
  ParticleState s = ParticleState::uniform(1372, radius, mass, 0.4);
  const Box box = place_on_fcc_lattice(s, phi, 1);
  assign_maxwell_boltzmann(s, kT, 2);
  assign_random_orientations(s, 3);
  Simulation sim(std::move(s), box, SimulationOptions{});
  std::printf("edbd %s demo: N = %zu, phi = %.3f, box edge %.4f\n", version, sim.size(), phi, box.edge);
  sim.run_collisions(20 * sim.size());  // lose the lattice
  sim.reset_counters();
  const double t0 = sim.time();
  const double e0 = sim.translational_kinetic_energy();
  const auto wall0 = std::chrono::steady_clock::now();
  sim.run_until(t0 + 100.0);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const auto& c = sim.counters();
  const double n = static_cast<double>(sim.size());
  const double kT_run = kinetic_temperature(sim.translational_kinetic_energy() / n);
  const double z = virial_compressibility_factor(c.virial, n, kT_run, sim.time() - t0);
  std::printf("ran t = %.1f: %llu collisions in %.2f s (%.3g collisions/s)\n", sim.time() - t0,
              static_cast<unsigned long long>(c.collisions), wall, c.collisions / wall);
  std::printf("pressure Z = %.4f (Carnahan-Starling %.4f), relative energy drift %.2e\n", z,
              theory::cs_compressibility_factor(phi),
              sim.translational_kinetic_energy() / e0 - 1.0);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "edbd-demo: error: %s\n", e.what());
  return 1;
}
