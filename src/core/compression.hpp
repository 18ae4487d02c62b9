#pragma once
// The former compression route, kept as the baseline of edbd-bench (case h_compress): short
// Newtonian smooth elastic runs alternate with affine shrinking of box and positions, each shrink
// stopping short of the closest pair (O(N^2) in all: the shrinks get smaller with N). The init
// stage compresses by event-driven growth instead (growth_compression.hpp).
// Radii, masses and velocities are kept (the radius is a physical parameter, not a knob).
#include <cstdint>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace edbd {

struct CompressionOptions {
  double collisions_per_particle = 0.5;  // between two shrinks
  double gap_fraction = 0.9;             // shrink by this fraction of the closest relative gap
  uint64_t max_steps = 200000;           // give up (jammed) after this many shrinks
};

struct CompressionResult {
  Box box;
  uint64_t steps = 0;
};

// s must be a valid (non-overlapping) configuration in `box` with velocities set; on return it
// holds the compressed configuration (all particles at one time, positions folded). Throws
// std::invalid_argument if phi_target is not above the current packing fraction's range
// (0, 0.74) or the compression stalls.
CompressionResult compress(ParticleState& s, const Box& box, double phi_target,
                           const CompressionOptions& options = {});

}  // namespace edbd
