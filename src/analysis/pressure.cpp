#include "analysis/pressure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/mechanics.hpp"

namespace edbd::analysis {

namespace {

// Frames ending n_blocks equal-time blocks: the frames nearest to the block boundaries.
std::vector<std::size_t> block_ends(const std::vector<double>& times, int n_blocks) {
  if (times.size() < 2) throw std::invalid_argument("pressure: need at least two frames");
  if (n_blocks < 2) throw std::invalid_argument("pressure: need at least two blocks");
  const double t0 = times.front(), t1 = times.back();
  std::vector<std::size_t> ends{0};
  for (int b = 1; b <= n_blocks; ++b) {
    const double target = t0 + (t1 - t0) * b / n_blocks;
    const auto it = std::lower_bound(times.begin(), times.end(), target);
    std::size_t f = static_cast<std::size_t>(it - times.begin());
    if (f > 0 && (f == times.size() || target - times[f - 1] < times[f] - target)) --f;
    if (f > ends.back()) ends.push_back(f);
  }
  return ends;
}

// Mean of the block values and its standard error from their spread.
BlockEstimate block_mean(const std::vector<double>& values) {
  BlockEstimate out;
  out.blocks = static_cast<int>(values.size());
  for (double v : values) out.mean += v / static_cast<double>(values.size());
  if (values.size() > 1) {
    double var = 0.0;
    for (double v : values) var += (v - out.mean) * (v - out.mean);
    out.error = std::sqrt(var / static_cast<double>(values.size() - 1) / static_cast<double>(values.size()));
  }
  return out;
}

}  // namespace

BlockEstimate compressibility_factor(const std::vector<double>& times, const std::vector<double>& virial,
                                     const std::vector<double>& kT, double n_particles, int n_blocks) {
  if (times.size() != virial.size() || times.size() != kT.size() || times.size() < 2)
    throw std::invalid_argument("pressure: need at least two frames of time, virial and kT");
  const std::vector<std::size_t> ends = block_ends(times, n_blocks);
  std::vector<double> z;
  for (std::size_t b = 1; b < ends.size(); ++b) {
    const std::size_t a = ends[b - 1], e = ends[b];
    double kT_mean = 0.0;
    for (std::size_t f = a; f <= e; ++f) kT_mean += kT[f] / static_cast<double>(e - a + 1);
    z.push_back(virial_compressibility_factor(virial[e] - virial[a], n_particles, kT_mean, times[e] - times[a]));
  }
  return block_mean(z);
}

BlockEstimate collision_rate(const std::vector<double>& times, const std::vector<double>& collisions,
                             double n_particles, int n_blocks) {
  if (times.size() != collisions.size() || times.size() < 2)
    throw std::invalid_argument("collision rate: need at least two frames of time and collision count");
  const std::vector<std::size_t> ends = block_ends(times, n_blocks);
  std::vector<double> rate;
  for (std::size_t b = 1; b < ends.size(); ++b) {
    const std::size_t a = ends[b - 1], e = ends[b];
    rate.push_back(2.0 * (collisions[e] - collisions[a]) / (n_particles * (times[e] - times[a])));
  }
  return block_mean(rate);
}

}  // namespace edbd::analysis
