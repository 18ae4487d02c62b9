#pragma once
// Box crossings of every particle, for unwrapped positions: 16-bit counters (6 bytes a
// particle), and the rare counts beyond 16 bits carried exactly in a sparse table (a particle of
// a long run in a small box can cross it more than 32767 times). Never wraps.
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace edbd {

class ImageCounters {
 public:
  using Image = std::array<int32_t, 3>;

  ImageCounters() = default;
  explicit ImageCounters(const std::vector<Image>& image) : low_(image.size(), {0, 0, 0}) {
    for (uint32_t i = 0; i < image.size(); ++i)
      for (int k = 0; k < 3; ++k)
        if (image[i][k] >= INT16_MIN && image[i][k] <= INT16_MAX)
          low_[i][k] = static_cast<int16_t>(image[i][k]);
        else
          carry_[i][k] = image[i][k];
  }

  Image operator[](uint32_t i) const {
    Image image = {low_[i][0], low_[i][1], low_[i][2]};
    if (const auto c = carry_.find(i); c != carry_.end())
      for (int k = 0; k < 3; ++k) image[k] += c->second[k];
    return image;
  }
  // Particle i crossed the box along axis k, upwards (step +1) or downwards (step -1).
  void cross(uint32_t i, int k, int step) {
    int16_t& low = low_[i][k];
    if (low == (step > 0 ? INT16_MAX : INT16_MIN)) carry_[i][k] += low, low = 0;
    low = static_cast<int16_t>(low + step);
  }

  std::vector<Image> per_particle() const {
    std::vector<Image> image(low_.size());
    for (uint32_t i = 0; i < low_.size(); ++i) image[i] = (*this)[i];
    return image;
  }
  std::size_t memory_bytes() const {
    return low_.capacity() * sizeof(low_[0]) + carry_.bucket_count() * sizeof(void*) +
           carry_.size() * (sizeof(std::pair<const uint32_t, Image>) + 2 * sizeof(void*));
  }

 private:
  std::vector<std::array<int16_t, 3>> low_;
  std::unordered_map<uint32_t, Image> carry_;  // zero-initialised on first use
};

}  // namespace edbd
