#pragma once
// Runs a simulation to t_end in chunks of collisions, calling `between` after each chunk (for
// progress lines and checkpoints); the trajectory is the same as one run_until(t_end).
#include "core/simulation.hpp"

namespace edbd::pipeline {

template <class F>
void run_chunked(Simulation& sim, double t_end, F&& between) {
  const uint64_t chunk = 100 * sim.size() + 1000;
  while (!sim.run_until(t_end, chunk)) between();
  between();
}

}  // namespace edbd::pipeline
