// Bitwise comparison of two simulations, for resume / checkpoint tests. Header-only.
#pragma once

#include <catch2/catch.hpp>

#include <cstdint>

#include "core/simulation.hpp"

namespace edbd::test_support {

// REQUIREs that a and b are at the same time with the same collision count and virial, and that
// every particle has bitwise the same unwrapped position, velocity, spin and orientation.
inline void require_identical(const Simulation& a, const Simulation& b) {
  REQUIRE(a.time() == b.time());
  REQUIRE(a.counters().collisions == b.counters().collisions);
  REQUIRE(a.counters().virial == b.counters().virial);
  for (uint32_t i = 0; i < a.size(); ++i) {
    REQUIRE(a.unwrapped_position(i) == b.unwrapped_position(i));
    REQUIRE(a.velocity(i) == b.velocity(i));
    REQUIRE(a.spin(i) == b.spin(i));
    REQUIRE(a.orientation(i).coeffs() == b.orientation(i).coeffs());
  }
}

}  // namespace edbd::test_support
