// Small statistics and timing helpers shared by the statistical core tests. Header-only.
#pragma once

#include <chrono>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <vector>

namespace edbd::test_support {

struct MeanSe {
  double mean = 0, se = 0;
  std::size_t n = 0;  // number of samples (or blocks)
};

// Mean and standard error sd / sqrt(n) of independent samples x.
inline MeanSe mean_se(const std::vector<double>& x) {
  MeanSe r;
  r.n = x.size();
  for (double v : x) r.mean += v;
  r.mean /= static_cast<double>(r.n);
  double var = 0.0;
  for (double v : x) var += (v - r.mean) * (v - r.mean);
  var /= static_cast<double>(r.n - 1);
  r.se = std::sqrt(var / static_cast<double>(r.n));
  return r;
}

// Mean and standard error of x[first, last) after merging `merge` consecutive entries into one
// block (blocks of equal weight).
inline MeanSe block_mean_se(const std::vector<double>& x, std::size_t first, std::size_t last,
                            std::size_t merge) {
  std::vector<double> b;
  for (std::size_t k = first; k + merge <= last; k += merge)
    b.push_back(std::accumulate(x.begin() + k, x.begin() + k + merge, 0.0) / merge);
  MeanSe r;
  r.n = b.size();
  const double n = static_cast<double>(b.size());
  r.mean = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double var = 0.0;
  for (double v : b) var += (v - r.mean) * (v - r.mean);
  var /= n - 1.0;
  r.se = std::sqrt(var / n);
  return r;
}

// The same over all of x.
inline MeanSe block_mean_se(const std::vector<double>& x, std::size_t merge) {
  return block_mean_se(x, 0, x.size(), merge);
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace edbd::test_support
