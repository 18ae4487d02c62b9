// Ensemble tables and the block estimate of the compressibility factor.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "analysis/ensemble_table.hpp"
#include "analysis/pressure.hpp"

using namespace edbd::analysis;
using edbd::Table;

TEST_CASE("analysis: ensemble table gives mean and standard error across systems", "[analysis]") {
  Table a{"msd", {}, {}}, b{"msd", {}, {}}, c{"msd", {}, {}};
  a.add_column("lag", {1, 2}), a.add_column("msd", {1.0, 4.0});
  b.add_column("lag", {1, 2}), b.add_column("msd", {2.0, 5.0});
  c.add_column("lag", {1, 2}), c.add_column("msd", {3.0, 9.0});
  const Table e = ensemble_table({a, b, c});
  CHECK(e.columns == std::vector<std::string>{"lag", "msd", "msd_se"});
  CHECK(e.column("msd")[0] == Approx(2.0));
  CHECK(e.column("msd_se")[0] == Approx(std::sqrt(1.0 / 3.0)));  // sample sd 1, / sqrt(3)
  CHECK(e.column("msd")[1] == Approx(6.0));
  CHECK(e.column("msd_se")[1] == Approx(std::sqrt(7.0 / 3.0)));  // sd^2 = (4 + 1 + 9) / 2 = 7
  CHECK(ensemble_table({a}).column("msd_se")[1] == 0.0);
  a.add_column("msd_err", {0.3, 0.4}), b.add_column("msd_err", {0.4, 0.0}), c.add_column("msd_err", {0.0, 0.0});
  const Table with_errors = ensemble_table({a, b, c});
  CHECK(with_errors.column("msd_err")[0] == Approx(0.5 / 3.0));  // sqrt(0.09 + 0.16) / 3
  CHECK_THROWS(with_errors.column("msd_err_se"));
  Table other{"msd", {}, {}};
  other.add_column("lag", {1, 3}), other.add_column("msd", {1.0, 4.0});
  CHECK_THROWS_WITH(ensemble_table({a, other}), Catch::Contains("abscissa"));
  // Rounding of times since the start of production (1e-15 relative) is the same abscissa; 1e-6 is not.
  Table exact{"msd", {}, {}}, rounded{"msd", {}, {}}, shifted{"msd", {}, {}};
  exact.add_column("lag", {1.0, 2.0}), exact.add_column("msd", {2.0, 5.0});
  rounded.add_column("lag", {1.0 + 4e-16, 2.0 - 4e-16}), rounded.add_column("msd", {1.0, 4.0});
  shifted.add_column("lag", {1.0, 2.0 + 2e-6}), shifted.add_column("msd", {1.0, 4.0});
  CHECK(ensemble_table({exact, rounded}).column("msd")[1] == Approx(4.5));
  CHECK_THROWS_WITH(ensemble_table({exact, shifted}), Catch::Contains("abscissa"));
}

TEST_CASE("analysis: compressibility factor from a cumulative virial", "[analysis]") {
  // A virial growing exactly as 3 N kT (Z - 1) t gives Z exactly, with zero block spread.
  const double n = 500, kT = 0.65, z = 4.2;
  std::vector<double> t, w, temperature;
  for (int f = 0; f <= 200; ++f) {
    t.push_back(0.37 * f);
    w.push_back(3.0 * n * kT * (z - 1.0) * t.back());
    temperature.push_back(kT);
  }
  const BlockEstimate exact = compressibility_factor(t, w, temperature, n);
  CHECK(exact.mean == Approx(z).epsilon(1e-12));
  CHECK(exact.error == Approx(0.0).margin(1e-9));
  CHECK(exact.blocks == 10);
  // Independent block increments with known scatter: the SE estimate follows sigma / sqrt(B).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  double errors = 0.0;
  const int trials = 400;
  int inside = 0;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> wn{0.0};
    for (int f = 1; f <= 200; ++f) wn.push_back(wn.back() + 3.0 * n * kT * (z - 1.0) * 0.37 + 50.0 * noise(rng));
    const BlockEstimate e = compressibility_factor(t, wn, temperature, n);
    errors += e.error / trials;
    inside += std::abs(e.mean - z) < 2.0 * e.error;
  }
  // Per block of 20 increments: sd of Z_b = 50 sqrt(20) / (3 N kT 20 * 0.37); SE = that / sqrt(10).
  const double expected_se = 50.0 * std::sqrt(20.0) / (3.0 * n * kT * 20.0 * 0.37) / std::sqrt(10.0);
  // The sample SD of 10 blocks is biased low by c4(10) = 0.9727 and scatters by ~24 % each:
  // the mean of 400 estimates has a 1.2 % standard error; allow 4 of them.
  CHECK(errors == Approx(0.9727 * expected_se).epsilon(0.048));
  CHECK(inside > 0.85 * trials);                       // t distribution, 9 dof: P(|t| < 2) = 0.92
}

TEST_CASE("analysis: collision rate per particle from a cumulative collision count", "[analysis]") {
  // C(t) = Gamma N t / 2 (two particles per collision) gives Gamma exactly, with zero spread.
  const double n = 1372, rate = 3.25;
  std::vector<double> t, c;
  for (int f = 0; f <= 100; ++f) {
    t.push_back(2.0 + 0.5 * f);
    c.push_back(1e6 + std::floor(0.5 * rate * n * (t.back() - 2.0)));
  }
  const BlockEstimate exact = collision_rate(t, c, n);
  CHECK(exact.mean == Approx(rate).epsilon(1e-5));  // up to the integer counts
  CHECK(exact.error < 1e-4);  // the integer counts' rounding, 1 / (N dt / 2) per block
  CHECK(exact.blocks == 10);
  // Poisson counts per block: the block SE follows sqrt(rate N dt / 2) / (N dt / 2) / sqrt(B).
  std::mt19937_64 rng(9);
  double errors = 0.0;
  const int trials = 400;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> cn{0.0};
    for (int f = 1; f <= 100; ++f) cn.push_back(cn.back() + std::poisson_distribution<int>(0.5 * rate * n * 0.5)(rng));
    errors += collision_rate(t, cn, n).error / trials;
  }
  const double block_counts = 0.5 * rate * n * 5.0;  // per block of 10 frames
  const double expected_se = std::sqrt(block_counts) / (0.5 * n * 5.0) / std::sqrt(10.0);
  CHECK(errors == Approx(0.9727 * expected_se).epsilon(0.048));  // c4(10), 4 SE of the mean of 400
  CHECK_THROWS(collision_rate({0.0}, {0.0}, n));
}
