#pragma once
// A per-particle number (a mass, say) stored once when every particle has the same value, else
// one value per particle: systems of equal particles do not pay 8 bytes per particle for it,
// and unequal ones keep their own values.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace edbd {

class ParticleProperty {
 public:
  ParticleProperty() = default;
  explicit ParticleProperty(std::vector<double>&& values) : size_(values.size()) {
    const bool shared = !values.empty() &&
                        std::all_of(values.begin(), values.end(), [&](double v) { return v == values[0]; });
    values_ = shared ? std::vector<double>{values[0]} : std::move(values);
  }

  double operator[](std::size_t i) const { return values_[shared() ? 0 : i]; }
  bool shared() const { return values_.size() == 1; }  // one value for all
  // One value per particle again (what a particle state stores).
  std::vector<double> per_particle() const {
    return shared() ? std::vector<double>(size_, values_[0]) : values_;
  }
  std::size_t memory_bytes() const { return values_.capacity() * sizeof(double); }

 private:
  std::vector<double> values_;  // one shared value, or one per particle
  std::size_t size_ = 0;        // number of particles
};

}  // namespace edbd
