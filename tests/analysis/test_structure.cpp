// Static structure: g(r) and S(k) of configurations whose answers are exact (a perfect FCC
// lattice), the FFT estimator of S(k) against the direct sum, and a simulated phi = 0.3
// hard-sphere fluid against Verlet-Weis / Percus-Yevick / Carnahan-Starling.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "analysis/rdf.hpp"
#include "analysis/structure_factor.hpp"
#include "core/initial_state.hpp"
#include "core/simulation.hpp"
#include "support/systems.hpp"
#include "theory/hard_sphere_theory.hpp"

using namespace edbd;

namespace {


// All integer vectors with 0 < |n| < n_bound in the half space (n and -n give the same S).
std::vector<std::array<int, 3>> half_space_vectors(int n_bound) {
  std::vector<std::array<int, 3>> v;
  for (int x = -n_bound; x <= n_bound; ++x)
    for (int y = -n_bound; y <= n_bound; ++y)
      for (int z = 0; z <= n_bound; ++z) {
        if (z == 0 && (y < 0 || (y == 0 && x <= 0))) continue;
        if (x * x + y * y + z * z < n_bound * n_bound) v.push_back({x, y, z});
      }
  return v;
}

// Shell-volume average of f over [lo, hi] (Gauss-Legendre, 8 points; f smooth inside the bin).
template <class F>
double shell_average(F&& f, double lo, double hi) {
  static const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                              0.9602898564975363};
  static const double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                              0.1012285362903763};
  const double mid = 0.5 * (lo + hi), hw = 0.5 * (hi - lo);
  double s = 0.0;
  for (int i = 0; i < 4; ++i)
    for (double sgn : {-1.0, 1.0}) {
      const double r = mid + sgn * hw * x[i];
      s += w[i] * hw * f(r) * r * r;
    }
  return s / ((hi * hi * hi - lo * lo * lo) / 3.0);
}

// The simulated phi = 0.3 fluid shared by the fluid tests: N = 2048 smooth elastic Newtonian
// spheres (a = 0.7, m = 1.3, kT = 0.8: nothing is 1), melted from FCC for 40 collisions per
// particle (the FCC order is gone after a few; Q6 tests elsewhere), then `frames` snapshots
// 4 collisions per particle apart (local structure decorrelates within about one collision time).
struct Fluid {
  double radius = 0.7, phi = 0.3;
  Box box{1.0};
  std::vector<std::vector<Vec3>> frames;
};

const Fluid& fluid() {
  static const Fluid f = [] {
    Fluid out;
    const std::size_t n = 2048;
    ParticleState s = ParticleState::uniform(n, out.radius, 1.3, 0.4);
    out.box = test_support::fcc_start(s, out.phi, 0.8, 20240605);
    SimulationOptions opt;
    opt.rule = SmoothRule{};
    Simulation sim(std::move(s), out.box, opt);
    sim.run_collisions(18 * n);
    const double t0 = sim.time();
    sim.run_collisions(2 * n);
    // Frames at fixed times, not at collision instants: a frame taken right at a collision holds
    // one pair exactly at contact, +1 pair per frame in the first g(r) bin (a +0.7 % bias of the
    // contact value for bins of sigma/100).
    const double dt = sim.time() - t0;  // ~ 4 collisions per particle
    const int frames = 120;
    for (int f = 0; f < frames; ++f) {
      sim.run_until(sim.time() + dt);
      std::vector<Vec3> r(n);
      for (uint32_t i = 0; i < n; ++i) r[i] = sim.position(i);
      out.frames.push_back(std::move(r));
    }
    return out;
  }();
  return f;
}

}  // namespace

TEST_CASE("analysis: g(r) of a perfect FCC lattice: shell distances and coordination numbers",
          "[analysis][structure]") {
  // Nearest-neighbour distance d = a0/sqrt(2); FCC shells at d sqrt(s), s = 1 .. 12 (all
  // integers up to 13 occur), coordination numbers 12, 6, 24, 12, 24, 8, 48, 6, 36, 24, 24, 24.
  // The bin width d/47.3 keeps every shell distance >= 0.07 bin widths from a bin edge, so each
  // shell falls into exactly one bin and every other bin is exactly empty.
  const double a0 = 1.9;
  const int cells = 5;
  const auto r = test_support::fcc_sites(cells, a0);
  const Box box(cells * a0);
  const double d = a0 / std::sqrt(2.0);
  const double w = d / 47.3;
  analysis::RdfAccumulator rdf(0.5 * box.edge, w);
  rdf.add_frame(r, box);
  rdf.add_frame(r, box);  // two identical frames: the average must not change anything
  const int z[12] = {12, 6, 24, 12, 24, 8, 48, 6, 36, 24, 24, 24};
  const auto g = rdf.g();
  const auto lo = rdf.r_lo(), hi = rdf.r_hi();
  const double N = static_cast<double>(r.size());
  std::vector<int> shell_of(rdf.bins(), 0);
  for (int s = 1; s <= 12; ++s) {
    const double rs = d * std::sqrt(static_cast<double>(s));
    const auto b = static_cast<std::size_t>(rs / w);
    REQUIRE(b < rdf.bins());
    shell_of[b] = s;
    INFO("shell s = " << s << " at r = " << rs);
    // Coordination number from the accumulated counts, and from the normalised g:
    // ((N - 1)/V) g_b V_shell = z exactly (the N(N-1) normalisation).
    CHECK(rdf.coordination_number(lo[b], hi[b]) == Approx(z[s - 1]).epsilon(1e-12));
    const double shell = 4.0 / 3.0 * pi * (hi[b] * hi[b] * hi[b] - lo[b] * lo[b] * lo[b]);
    CHECK((N - 1.0) / box.volume() * g[b] * shell == Approx(z[s - 1]).epsilon(1e-12));
    CHECK(g[b] > 1.0);
  }
  // Every bin without a shell is empty; the total count is N/2 times the sum of the z.
  for (std::size_t b = 0; b < rdf.bins(); ++b)
    if (shell_of[b] == 0) {
      INFO("bin " << b);
      CHECK(rdf.pair_counts()[b] == 0);
    }
  // The cell search (r_max <= L/3: here L/r_max = 3.2, 3^3 cells) gives the same counts as the
  // all-pairs search (r_max = L/2).
  analysis::RdfAccumulator near(2.2 * d, w);
  near.add_frame(r, box);
  near.add_frame(r, box);
  for (std::size_t b = 0; b < near.bins(); ++b) CHECK(near.pair_counts()[b] == rdf.pair_counts()[b]);
  CHECK_THROWS(analysis::RdfAccumulator(0.51 * box.edge, w).add_frame(r, box));
}

TEST_CASE("analysis: S(k) of a perfect FCC lattice: Bragg peaks S = N, zero elsewhere",
          "[analysis][structure]") {
  // k = 2 pi n / L, L = c a0: the reciprocal lattice vectors of FCC, G = (2 pi / a0)(h, k, l) with
  // h, k, l all even or all odd, are n = c (h, k, l); there S = N exactly, at every other n the
  // lattice sum vanishes (S = 0 to rounding, ~ N eps^2 ~ 1e-29 here: bound 1e-16).
  const double a0 = 1.9;
  const int c = 5;
  const auto r = test_support::fcc_sites(c, a0);
  const Box box(c * a0);
  const double N = static_cast<double>(r.size());
  const auto vectors = half_space_vectors(16);  // |n| < 16: (111), (200), (220) families
  const auto S = analysis::structure_factor_at(r, box, vectors);
  int bragg = 0;
  for (std::size_t v = 0; v < vectors.size(); ++v) {
    const auto& n = vectors[v];
    const bool multiple = n[0] % c == 0 && n[1] % c == 0 && n[2] % c == 0;
    const int h = n[0] / c, k = n[1] / c, l = n[2] / c;
    const bool same_parity = multiple && ((h - k) % 2 == 0) && ((k - l) % 2 == 0);
    INFO("n = (" << n[0] << ", " << n[1] << ", " << n[2] << ")");
    if (same_parity) {
      ++bragg;
      CHECK(S[v] == Approx(N).epsilon(1e-12));
    } else {
      CHECK(S[v] < 1e-16);
    }
  }
  CHECK(bragg == (8 + 6 + 12) / 2);  // half space
  // The binned direct sum: a bin containing |G_111| holds its 8 vectors at S = N plus only zeros.
  const double unit = 2.0 * pi / box.edge;
  analysis::DirectStructureFactor direct(15.5 * unit, 0.5 * unit);
  direct.add_frame(r, box);
  const auto res = direct.result();
  const double k111 = unit * c * std::sqrt(3.0), k200 = unit * c * 2.0;
  for (std::size_t b = 0; b < res.S.size(); ++b) {
    double expected = 0.0;
    if (res.k_lo[b] <= k111 && k111 < res.k_hi[b]) expected = 8.0 * N / res.count[b];
    if (res.k_lo[b] <= k200 && k200 < res.k_hi[b]) expected = 6.0 * N / res.count[b];
    if (res.k_lo[b] <= std::sqrt(8.0) * c * unit && std::sqrt(8.0) * c * unit < res.k_hi[b])
      expected = 12.0 * N / res.count[b];
    INFO("bin " << b << " k = [" << res.k_lo[b] << ", " << res.k_hi[b] << ")");
    CHECK(res.S[b] == Approx(expected).epsilon(1e-12).margin(1e-16));
  }
  // The FFT estimator on the lattice: no alias of a Bragg vector is a Bragg vector for M = 64
  // (n + 64 m is no multiple of 5), so S = N up to the alias correction (< 1e-6 here).
  analysis::FftStructureFactor fft(15.5 * unit, 0.5 * unit, {64, 5, true, true, false});
  fft.add_frame(r, box);
  CHECK(fft.last_frame_value(c, c, c) == Approx(N).epsilon(1e-6));
  CHECK(fft.last_frame_value(-2 * c, 0, 0) == Approx(N).epsilon(1e-6));
  CHECK(std::abs(fft.last_frame_value(3, 1, 2)) < 1e-5);
  // Refusals: a different box, k_max at or beyond the Nyquist wave number pi M / L.
  CHECK_THROWS(fft.add_frame(r, Box(box.edge * 1.01)));
  analysis::FftStructureFactor coarse(pi * 16 / box.edge, unit, {16, 3, true, true, false});
  CHECK_THROWS(coarse.add_frame(r, box));
}

namespace {

// Per-vector and per-bin comparison of the FFT estimator with the direct sum for one
// configuration, over |k| < half the Nyquist wave number.
void compare_fft_with_direct(const std::vector<Vec3>& r, const Box& box, int grid, const char* what) {
  const double kmax = analysis::FftStructureFactor::valid_k_max(grid, box);
  const double unit = 2.0 * pi / box.edge;
  analysis::FftOptions opt;
  opt.grid = grid;
  analysis::FftStructureFactor fft(kmax, unit, opt);
  analysis::DirectStructureFactor direct(kmax, unit);
  fft.add_frame(r, box);
  direct.add_frame(r, box);
  const auto vectors = half_space_vectors(grid / 4);  // |n| < M/4 <=> |k| < k_N/2
  const auto S = analysis::structure_factor_at(r, box, vectors);
  double worst = 0.0, worst_abs = 0.0;
  for (std::size_t v = 0; v < vectors.size(); ++v) {
    const auto& n = vectors[v];
    const double s = fft.last_frame_value(n[0], n[1], n[2]);
    worst = std::max(worst, std::abs(s - S[v]) / std::max(1.0, S[v]));
    worst_abs = std::max(worst_abs, std::abs(s - S[v]));
  }
  const auto a = fft.result(), b = direct.result();
  REQUIRE(a.S.size() == b.S.size());
  double worst_bin = 0.0;
  for (std::size_t i = 0; i < a.S.size(); ++i) {
    REQUIRE(a.count[i] == b.count[i]);
    if (a.count[i] == 0) continue;
    CHECK(a.k_mean[i] == Approx(b.k_mean[i]).epsilon(1e-12));
    worst_bin = std::max(worst_bin, std::abs(a.S[i] - b.S[i]) / std::max(1.0, b.S[i]));
  }
  std::printf("[structure] %s: FFT (M = %d, p = %d, interlaced) vs direct, %zu vectors: max "
              "|dS|/max(1,S) = %.2e (max |dS| = %.2e), bins %.2e\n",
              what, grid, opt.window_order, vectors.size(), worst, worst_abs, worst_bin);
  INFO(what);
  CHECK(worst < 1e-3);
  CHECK(worst_bin < 1e-3);
}

}  // namespace

TEST_CASE("analysis: FFT S(k) equals the direct sum below half the Nyquist wave number",
          "[analysis][structure]") {
  // Tolerance 1e-3 in S/max(1, S) per wave vector and per bin (the brief's requirement). Expected:
  // the surviving alias amplitude at |k| <= k_N/2 is <= 0.143^5 + 0.111^5 = 8e-5 (p = 5,
  // interlaced), giving |dS| ~ 2 * 8e-5 |rho(k) rho(k')|/N, a few 1e-4 at most over thousands of
  // vectors.
  SECTION("ideal gas") {
    std::mt19937_64 rng(11);
    const Box box(13.7);
    std::uniform_real_distribution<double> u(0.0, box.edge);
    std::vector<Vec3> r(1500);
    for (auto& x : r) x = Vec3(u(rng), u(rng), u(rng));
    compare_fft_with_direct(r, box, 64, "ideal gas N = 1500");
  }
  SECTION("random insertion at phi = 0.3") {
    ParticleState s = ParticleState::uniform(1372, 0.7, 1.3, 0.4);
    const Box box = place_randomly(s, 0.3, 77);
    compare_fft_with_direct(s.position, box, 64, "random insertion phi = 0.3, N = 1372");
  }
  SECTION("simulated hard-sphere fluid at phi = 0.3") {
    compare_fft_with_direct(fluid().frames.back(), fluid().box, 48, "simulated fluid phi = 0.3, N = 2048");
  }
  SECTION("without interlacing the aliases are visible") {
    // A check that the comparison can fail: TSC without interlacing has alias amplitudes
    // (sinc(3 pi/4)/sinc(pi/4))^3 = 0.037 at k_N/2, i.e. |dS| of order 0.05.
    std::mt19937_64 rng(12);
    const Box box(11.0);
    std::uniform_real_distribution<double> u(0.0, box.edge);
    std::vector<Vec3> r(1000);
    for (auto& x : r) x = Vec3(u(rng), u(rng), u(rng));
    analysis::FftStructureFactor fft(analysis::FftStructureFactor::valid_k_max(32, box), 1.0,
                                     {32, 3, false, true, false});
    fft.add_frame(r, box);
    const auto vectors = half_space_vectors(8);
    const auto S = analysis::structure_factor_at(r, box, vectors);
    double worst = 0.0;
    for (std::size_t v = 0; v < vectors.size(); ++v)
      worst = std::max(worst, std::abs(fft.last_frame_value(vectors[v][0], vectors[v][1], vectors[v][2]) - S[v]));
    CHECK(worst > 1e-2);
  }
}

TEST_CASE("analysis: g(r) of a simulated phi = 0.3 fluid against Verlet-Weis and Carnahan-Starling",
          "[analysis][structure]") {
  const Fluid& f = fluid();
  const double sigma = 2.0 * f.radius;
  // L = 15.3 sigma: r_max = 5 sigma uses a 3^3 cell grid, 1.2 sigma a 10^3 grid; sigma is a bin edge.
  analysis::RdfAccumulator rdf(5.0 * sigma, sigma / 50.0);
  analysis::RdfAccumulator fine(1.2 * sigma, sigma / 100.0);
  for (const auto& r : f.frames) rdf.add_frame(r, f.box), fine.add_frame(r, f.box);
  {  // cell search = all-pairs search on a fluid frame
    analysis::RdfAccumulator all(0.5 * f.box.edge, sigma / 50.0), cells(5.0 * sigma, sigma / 50.0);
    all.add_frame(f.frames[0], f.box);
    cells.add_frame(f.frames[0], f.box);
    for (std::size_t b = 0; b < cells.bins(); ++b) REQUIRE(cells.pair_counts()[b] == all.pair_counts()[b]);
  }
  // Expected accuracy: Verlet-Weis g(r) is within about 1-2 % of simulation near contact and the
  // first peak at this density, better further out; finite-N effects are O(S(0)/N) ~ 5e-5. The
  // statistical error per bin (err, standard error over the 120 frames, which are nearly but not
  // fully independent: chi2 per bin ~ 1.3 measured) is 0.4 % at contact, 0.15 % at 5 sigma.
  // Tolerance per bin: 2 % of g_VW + 4 err. The theory is averaged over each bin's shell volume.
  const theory::VerletWeisRdf vw(f.phi, sigma, 6.0 * sigma);
  const auto g = rdf.g(), err = rdf.g_error(), lo = rdf.r_lo(), hi = rdf.r_hi();
  double worst = 0.0, chi2 = 0.0;
  int used = 0;
  for (std::size_t b = 0; b < rdf.bins(); ++b) {
    if (lo[b] < sigma * (1 - 1e-9)) {
      CHECK(g[b] == 0.0);  // no overlaps
      continue;
    }
    const double t = shell_average([&](double x) { return vw(x); }, lo[b], hi[b]);
    const double dev = g[b] - t;
    worst = std::max(worst, std::abs(dev) / t);
    chi2 += dev * dev / (err[b] * err[b]);
    ++used;
    INFO("r/sigma = " << lo[b] / sigma << " g = " << g[b] << " VW = " << t << " err = " << err[b]);
    CHECK(std::abs(dev) <= 0.02 * t + 4.0 * err[b]);
  }
  std::printf("[structure] g(r) fluid: %zu frames, max |g - g_VW|/g_VW = %.4f, chi2/bin = %.2f\n",
              f.frames.size(), worst, chi2 / used);
  // Contact value: quadratic fit over [sigma, 1.1 sigma] (10 bins of sigma/100). Its bias on the
  // VW shape (the same fit applied to exact VW bin averages) is < 1e-3 relative, a linear fit over
  // 0.05 sigma is biased by -0.1 %. CS is within 0.1-0.3 % of precise MD; the statistical error is
  // ~0.6 %. Tolerance: max(2 % of g_CS, 3 standard errors) (the brief's 2 %; 3 sigma is the larger
  // only with fewer frames).
  const auto c2 = fine.contact_value(sigma, 0.1 * sigma, 2);
  const auto c1 = fine.contact_value(sigma, 0.05 * sigma, 1);
  const double cs = theory::cs_contact_value(f.phi);
  // Method bias on the VW shape: the same fit applied to exact VW bin averages.
  std::vector<double> vlo = fine.r_lo(), vhi = fine.r_hi(), vg(vlo.size()), var(vlo.size(), 1.0);
  for (std::size_t b = 0; b < vlo.size(); ++b)
    vg[b] = vlo[b] < sigma * (1 - 1e-9) ? 0.0 : shell_average([&](double x) { return vw(x); }, vlo[b], vhi[b]);
  const auto bias2 = analysis::fit_contact_value(vlo, vhi, vg, var, sigma, 0.1 * sigma, 2);
  const auto bias1 = analysis::fit_contact_value(vlo, vhi, vg, var, sigma, 0.05 * sigma, 1);
  std::printf("[structure] contact: quadratic %.4f +- %.4f (chi2/dof %.2f), linear %.4f +- %.4f, CS %.4f, "
              "VW-shape bias quadratic %.2e linear %.2e\n",
              c2.value, c2.error, c2.chi2_per_dof, c1.value, c1.error, cs, bias2.value - cs, bias1.value - cs);
  CHECK(std::abs(c2.value - cs) <= std::max(0.02 * cs, 3.0 * c2.error));
}

TEST_CASE("analysis: S(k) of a simulated phi = 0.3 fluid against Verlet-Weis and Percus-Yevick",
          "[analysis][structure]") {
  const Fluid& f = fluid();
  const double sigma = 2.0 * f.radius;
  const int grid = 96;
  const double kmax = analysis::FftStructureFactor::valid_k_max(grid, f.box);
  const double unit = 2.0 * pi / f.box.edge;
  analysis::FftOptions opt;
  opt.grid = grid;
  analysis::FftStructureFactor fft(kmax, unit, opt);
  for (const auto& r : f.frames) fft.add_frame(r, f.box);
  const auto res = fft.result();
  const auto& kb = *fft.binning();
  // Expected accuracy: the Verlet-Weis S(k) (PY at phi_w = phi (1 - phi/16), k rescaled) is within
  // ~1-2 % of simulation at the peak, PY overshoots the peak by a few %; at small k, S_VW(0) =
  // 0.098 and S_PY(0) = 0.097 versus the accurate S_CS(0) = 0.102 (4-5 % low), and the lowest box
  // wave vectors carry finite-size effects. Tolerances: VW 3 % + 0.005 + 4 err, PY 5 % + 0.01 +
  // 4 err (err: standard error over frames of the bin mean); peak height within 3 % of VW.
  // Theory averaged over exactly the wave vectors of each bin.
  std::vector<double> vw(res.S.size(), 0.0), py(res.S.size(), 0.0);
  const int nm = kb.n_max();
  for (int x = -nm; x <= nm; ++x)
    for (int y = -nm; y <= nm; ++y)
      for (int z = -nm; z <= nm; ++z) {
        const long n2 = long(x) * x + long(y) * y + long(z) * z;
        const int b = kb.bin_of(n2);
        if (b < 0) continue;
        const double k = unit * std::sqrt(double(n2));
        vw[b] += theory::verlet_weis_structure_factor(k, f.phi, sigma) / res.count[b];
        py[b] += theory::py_structure_factor(k, f.phi, sigma) / res.count[b];
      }
  double worst_vw = 0.0, worst_py = 0.0, peak = 0.0, peak_vw = 0.0, peak_py = 0.0, peak_k = 0.0;
  for (std::size_t b = 0; b < res.S.size(); ++b) {
    if (res.count[b] == 0) continue;
    worst_vw = std::max(worst_vw, std::abs(res.S[b] - vw[b]));
    worst_py = std::max(worst_py, std::abs(res.S[b] - py[b]));
    if (res.S[b] > peak) peak = res.S[b], peak_vw = vw[b], peak_py = py[b], peak_k = res.k_mean[b];
    INFO("k sigma = " << res.k_mean[b] * sigma << " S = " << res.S[b] << " +- " << res.S_error[b]
                      << " VW = " << vw[b] << " PY = " << py[b] << " vectors " << res.count[b]);
    CHECK(std::abs(res.S[b] - vw[b]) <= 0.03 * vw[b] + 0.005 + 4.0 * res.S_error[b]);
    CHECK(std::abs(res.S[b] - py[b]) <= 0.05 * py[b] + 0.01 + 4.0 * res.S_error[b]);
  }
  std::printf("[structure] S(k) fluid (M = %d, k sigma < %.2f): peak %.4f at k sigma %.3f (VW %.4f, PY %.4f); "
              "max |S - S_VW| = %.4f, max |S - S_PY| = %.4f\n",
              grid, kmax * sigma, peak, peak_k * sigma, peak_vw, peak_py, worst_vw, worst_py);
  CHECK(peak == Approx(peak_vw).epsilon(0.03));
}
