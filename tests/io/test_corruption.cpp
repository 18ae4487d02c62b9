// Silent corruption (issue 11, item 5): every array of the edbd files carries HDF5's Fletcher-32
// checksum, so damaged bytes are a read error naming file and dataset, and readers reject values
// no run writes (non-finite, far outside the box, orientations that are not rotations), except
// NaN where it has a documented meaning.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>

#include "io/h5md.hpp"
#include "io/state_file.hpp"
#include "support/temp_dir.hpp"

using namespace edbd;
using namespace edbd::io;
namespace fs = std::filesystem;

namespace {

struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("edbd-test-corruption-") {}
};

const std::size_t n = 20;
const double edge = 10.0;

struct Frame {
  std::vector<Vec3> position, velocity;
  std::vector<std::array<int32_t, 3>> image;
  std::vector<Quat> orientation;
  H5mdFrame frame;
  explicit Frame(int f) {
    for (std::size_t i = 0; i < n; ++i) {
      position.emplace_back(0.25 + 0.4 * static_cast<double>(i), 1.0 + 0.5 * f, 3.0);
      velocity.emplace_back(0.1 * static_cast<double>(i), -0.2 * f, 0.5);
      image.push_back({0, 0, f});
      orientation.push_back(Quat(Eigen::AngleAxisd(0.1 * static_cast<double>(i) + 0.01 * f, Vec3(1, 2, 3).normalized())));
    }
    frame.step = f;
    frame.time = 0.5 * f;
    frame.box_edge = edge;
    frame.position = position;
    frame.image = image;
    frame.velocity = velocity;
    frame.orientation = orientation;
    frame.translational_kinetic_energy = 1.5;
    frame.rotational_kinetic_energy = 1.25;
    frame.compressibility_factor = f == 0 ? std::nan("") : 2.0;
    frame.extra_observables = {{"collisions", 10.0 * f}};
  }
};

H5mdSetup setup() {
  H5mdSetup s;
  s.species.assign(n, 0);
  s.radius.assign(n, 0.5);
  s.mass.assign(n, 1.0);
  s.provenance.program = "edbd-produce";
  s.extra_observables = {"collisions"};
  return s;
}

// Writes `frames` frames, the one numbered `edit_frame` changed by `edit`.
template <class Edit>
void write_trajectory(const fs::path& p, int frames, int edit_frame, Edit&& edit) {
  H5mdWriter w(p, setup());
  for (int f = 0; f < frames; ++f) {
    Frame fr(f);
    if (f == edit_frame) edit(fr);
    w.write_frame(fr.frame);
  }
  w.close();
}
void write_trajectory(const fs::path& p, int frames) {
  write_trajectory(p, frames, -1, [](Frame&) {});
}

// Offset in the file of the chunk of `dataset` that holds element `coord`.
haddr_t chunk_address(const fs::path& p, const std::string& dataset, std::vector<hsize_t> coord) {
  const H5File f = H5File::open(p);
  const DatasetId d = f.open_dataset(dataset);
  unsigned mask = 0;
  haddr_t address = HADDR_UNDEF;
  hsize_t size = 0;
  REQUIRE(H5Dget_chunk_info_by_coord(d.get(), coord.data(), &mask, &address, &size) >= 0);
  REQUIRE(address != HADDR_UNDEF);
  return address;
}

// Overwrites `count` bytes at `offset` with a pattern that no checksum survives.
void damage(const fs::path& p, haddr_t offset, std::size_t count) {
  std::fstream io(p, std::ios::binary | std::ios::in | std::ios::out);
  io.seekp(static_cast<std::streamoff>(offset));
  for (std::size_t k = 0; k < count; ++k) io.put(static_cast<char>(0xA5 ^ (k * 37)));
  REQUIRE(io.good());
}

}  // namespace

TEST_CASE("io: a damaged chunk of a trajectory is an error naming file and dataset", "[io][corruption]") {
  TempDir dir;
  const fs::path p = dir / "t.h5md";
  write_trajectory(p, 6);
  // Before: every frame reads. Then 16 bytes of frame 3's positions are overwritten.
  REQUIRE_NOTHROW(H5mdReader(p).positions(3));
  damage(p, chunk_address(p, "/particles/trajectory/position/value", {3, 0, 0}) + 40, 16);
  const H5mdReader r(p);
  CHECK_NOTHROW(r.positions(2));
  CHECK_THROWS_WITH(r.positions(3), Catch::Contains("t.h5md: dataset /particles/trajectory/position/value") &&
                                        Catch::Contains("Fletcher-32 checksum does not match"));
  // A damaged series of an observable (one chunk holds every frame).
  damage(p, chunk_address(p, "/observables/collisions/value", {0}) + 8, 8);
  CHECK_THROWS_WITH(r.observable("collisions"),
                    Catch::Contains("dataset /observables/collisions/value") && Catch::Contains("Fletcher-32"));
}

TEST_CASE("io: a damaged chunk of a state file is an error naming file and dataset", "[io][corruption]") {
  TempDir dir;
  const fs::path p = dir / "s.h5";
  ParticleState s = ParticleState::uniform(n, 0.5, 1.0, 0.4);
  for (std::size_t i = 0; i < n; ++i) s.position[i] = Vec3(0.25 + 0.4 * static_cast<double>(i), 1.0, 3.0);
  write_state_file(p, s, edge, 0.0, Provenance{});
  REQUIRE_NOTHROW(read_state_file(p));
  damage(p, chunk_address(p, "/particles/velocity", {0, 0}) + 24, 8);
  CHECK_THROWS_WITH(read_state_file(p), Catch::Contains("s.h5: dataset /particles/velocity") &&
                                            Catch::Contains("Fletcher-32 checksum does not match"));
}

TEST_CASE("io: impossible values in a trajectory are rejected, documented NaN is not", "[io][corruption]") {
  TempDir dir;
  const fs::path p = dir / "t.h5md";
  SECTION("a position far outside the box") {
    write_trajectory(p, 4, 2, [](Frame& f) { f.position[7] = Vec3(1.0, -1.08e233, 2.0); });
    const H5mdReader r(p);
    CHECK_NOTHROW(r.positions(1));
    CHECK_THROWS_WITH(r.positions(2), Catch::Contains("t.h5md: dataset /particles/trajectory/position/value: frame 2, "
                                                      "particle 7: position component -1.08e+233 is far outside the box"));
    CHECK_THROWS_AS(r.unwrapped_positions(2), IoError);
  }
  SECTION("a non-finite velocity") {
    write_trajectory(p, 4, 1, [](Frame& f) { f.velocity[3][2] = std::numeric_limits<double>::infinity(); });
    CHECK_THROWS_WITH(H5mdReader(p).velocities(1),
                      Catch::Contains("/particles/trajectory/velocity/value: frame 1, particle 3: velocity"));
  }
  SECTION("an orientation that is not a rotation") {
    write_trajectory(p, 4, 3, [](Frame& f) { f.orientation[0] = Quat(2.0, 0.0, 0.0, 0.0); });
    CHECK_THROWS_WITH(H5mdReader(p).orientations(3), Catch::Contains("frame 3, particle 0: orientation is not a unit"));
  }
  SECTION("NaN kinetic energy in one frame only, a negative one, an infinite collision count") {
    write_trajectory(p, 4, 2, [](Frame& f) { f.frame.translational_kinetic_energy = std::nan(""); });
    CHECK_THROWS_WITH(H5mdReader(p).observable("translational_kinetic_energy"),
                      Catch::Contains("/observables/translational_kinetic_energy/value: frame 2: value .nan is not finite"));
    write_trajectory(p, 4, 1, [](Frame& f) { f.frame.rotational_kinetic_energy = -0.5; });
    CHECK_THROWS_WITH(H5mdReader(p).observable("rotational_kinetic_energy"), Catch::Contains("frame 1: value -0.5 is negative"));
    write_trajectory(p, 4, 3, [](Frame& f) { f.frame.extra_observables["collisions"] = HUGE_VAL; });
    CHECK_THROWS_WITH(H5mdReader(p).observable("collisions"), Catch::Contains("frame 3: value .inf is not finite"));
  }
  SECTION("NaN compressibility factor after the first frame") {
    write_trajectory(p, 4, 2, [](Frame& f) { f.frame.compressibility_factor = std::nan(""); });
    CHECK_THROWS_WITH(H5mdReader(p).observable("compressibility_factor"), Catch::Contains("frame 2: value .nan"));
  }
  SECTION("overdamped dynamics: NaN kinetic energies in every frame, and Z at the first frame, are read") {
    H5mdWriter w(p, setup());
    for (int f = 0; f < 4; ++f) {
      Frame fr(f);
      fr.frame.translational_kinetic_energy = std::nan("");
      fr.frame.rotational_kinetic_energy = std::nan("");
      w.write_frame(fr.frame);
    }
    w.close();
    const H5mdReader r(p);
    for (const char* name : {"translational_kinetic_energy", "rotational_kinetic_energy"}) {
      const auto e = r.observable(name);
      CHECK(std::all_of(e.begin(), e.end(), [](double x) { return std::isnan(x); }));
    }
    const auto z = r.observable("compressibility_factor");
    CHECK(std::isnan(z[0]));
    CHECK(z[3] == 2.0);
  }
}

TEST_CASE("io: impossible values in a state file are rejected", "[io][corruption]") {
  TempDir dir;
  const fs::path p = dir / "s.h5";
  ParticleState s = ParticleState::uniform(n, 0.5, 1.0, 0.4);
  for (std::size_t i = 0; i < n; ++i) s.position[i] = Vec3(0.25 + 0.4 * static_cast<double>(i), 1.0, 3.0);
  SECTION("a position far outside the box") {
    s.position[5] = Vec3(5.0, 35.0, 1.0);
    write_state_file(p, s, edge, 0.0, Provenance{});
    CHECK_THROWS_WITH(read_state_file(p), Catch::Contains("s.h5: dataset /particles/position: particle 5: position "
                                                          "component 35.0 is far outside the box"));
  }
  SECTION("an orientation that is not a rotation") {
    s.orientation[4] = Quat(0.1, 0.0, 0.0, 0.0);
    write_state_file(p, s, edge, 0.0, Provenance{});
    CHECK_THROWS_WITH(read_state_file(p), Catch::Contains("s.h5: dataset /particles/orientation: particle 4"));
  }
}
