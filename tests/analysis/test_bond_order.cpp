// Bond-orientational order: exact values for perfect lattices, and disorder for a random gas.
#include <catch2/catch.hpp>

#include <random>

#include "analysis/bond_order.hpp"
#include "analysis/displacements.hpp"
#include "support/systems.hpp"
#include "theory/hard_sphere_theory.hpp"

using namespace edbd;

TEST_CASE("analysis: Q6 of perfect FCC and simple cubic lattices", "[analysis]") {
  // Exact Q6 of the 12-neighbour FCC shell: 13/(16 sqrt 2) = 0.574524 (theory::fcc_q6);
  // 6-neighbour simple cubic: 0.353553 (= sqrt(1/8)).
  const double lattice = 1.7;
  const auto r = test_support::fcc_sites(5, lattice);
  const double nn = lattice / std::sqrt(2.0);
  const auto q = analysis::bond_order_q6(r, Box(5 * lattice), 1.2 * nn);
  CHECK(q.global_q6 == Approx(theory::fcc_q6()).epsilon(1e-12));
  CHECK(q.mean_local_q6 == Approx(theory::fcc_q6()).epsilon(1e-12));
  CHECK(q.solid_fraction == 1.0);
  std::vector<Vec3> sc;
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 6; ++x) sc.emplace_back(0.9 * Vec3(x, y, z));
  const auto qs = analysis::bond_order_q6(sc, Box(5.4), 1.1 * 0.9);
  CHECK(qs.global_q6 == Approx(std::sqrt(1.0 / 8.0)).epsilon(1e-9));
}

TEST_CASE("analysis: Q6 in a box too small for a cell list of the cutoff (all pairs)", "[analysis]") {
  // 108 FCC sites in a box of 3 lattice constants: L = 3.54 cutoffs, below the 4 a cell list needs.
  const double lattice = 1.7;
  const auto r = test_support::fcc_sites(3, lattice);
  const double cutoff = 1.2 * lattice / std::sqrt(2.0);
  REQUIRE(3 * lattice < 4.0 * cutoff);
  const auto q = analysis::bond_order_q6(r, Box(3 * lattice), cutoff);
  CHECK(q.global_q6 == Approx(theory::fcc_q6()).epsilon(1e-12));
  CHECK(q.solid_fraction == 1.0);
  CHECK_THROWS(analysis::bond_order_q6(r, Box(3 * lattice), 0.51 * 3 * lattice));
}

TEST_CASE("analysis: Q6 of a random gas is small and finds no solid", "[analysis]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 20.0);
  std::vector<Vec3> r(4000);
  for (auto& x : r) x = Vec3(u(rng), u(rng), u(rng));
  const auto q = analysis::bond_order_q6(r, Box(20.0), 1.6);
  // Random bond directions: |Q6|^2 ~ 1/N_bonds; N_bonds ~ 4000 * 0.5 * (4/3 pi 1.6^3) * 0.5 = 34000
  CHECK(q.global_q6 < 5.0 / std::sqrt(34000.0));
  CHECK(q.global_q6 < 4.0 * q.random_q6);  // the reference scale the equilibration criterion uses
  CHECK(q.solid_fraction < 0.01);
}

TEST_CASE("analysis: MSD and isotropic F_s of a known displacement", "[analysis]") {
  const std::vector<Vec3> a{Vec3(0, 0, 0), Vec3(1, 1, 1)};
  const std::vector<Vec3> b{Vec3(0.3, 0.4, 0.0), Vec3(1, 1, 2)};
  CHECK(analysis::mean_squared_displacement(a, b) == Approx((0.25 + 1.0) / 2));
  const double k = 7.0;
  CHECK(analysis::self_intermediate_scattering(a, b, k) ==
        Approx((std::sin(k * 0.5) / (k * 0.5) + std::sin(k) / k) / 2));
  CHECK(analysis::self_intermediate_scattering(a, a, k) == 1.0);
  CHECK_THROWS(analysis::mean_squared_displacement(a, {}));
}
