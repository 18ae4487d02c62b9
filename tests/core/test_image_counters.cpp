// Image counters: 16-bit storage, exact beyond it (never wraps).
#include <catch2/catch.hpp>

#include "core/image_counters.hpp"

using namespace edbd;

TEST_CASE("image counters: crossings beyond 16 bits are counted exactly", "[engine]") {
  ImageCounters image({{0, 0, 0}, {40000, -40000, 5}, {INT16_MAX, INT16_MIN, -1}});
  CHECK(image[0] == ImageCounters::Image{0, 0, 0});
  CHECK(image[1] == ImageCounters::Image{40000, -40000, 5});
  CHECK(image[2] == ImageCounters::Image{INT16_MAX, INT16_MIN, -1});
  image.cross(2, 0, +1);
  image.cross(2, 1, -1);
  CHECK(image[2] == ImageCounters::Image{INT16_MAX + 1, INT16_MIN - 1, -1});
  for (int n = 0; n < 100000; ++n) image.cross(0, 0, +1), image.cross(0, 2, -1);
  image.cross(0, 1, -1);
  CHECK(image[0] == ImageCounters::Image{100000, -1, -100000});
  for (int n = 0; n < 100000; ++n) image.cross(0, 0, -1);
  CHECK(image[0] == ImageCounters::Image{0, -1, -100000});
  const std::vector<ImageCounters::Image> all = image.per_particle();
  REQUIRE(all.size() == 3);
  CHECK(all[1] == ImageCounters::Image{40000, -40000, 5});
  CHECK(ImageCounters(all).per_particle() == all);
}
