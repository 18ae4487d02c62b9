// H5MD trajectories (layout, flushing, reopen/append, reader) and the extended XYZ export.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/version.hpp"
#include "io/extxyz.hpp"
#include "io/h5md.hpp"
#include "io/state_file.hpp"
#include "support/temp_dir.hpp"

using namespace edbd;
using namespace edbd::io;
namespace fs = std::filesystem;

namespace {

struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("edbd-test-h5md-") {}
};

// Deterministic frame data: frame f of N particles.
struct FrameData {
  std::vector<Vec3> position, velocity;
  std::vector<std::array<int32_t, 3>> image;
  std::vector<Quat> orientation;
  H5mdFrame frame;
  FrameData(std::size_t n, int f) {
    for (std::size_t i = 0; i < n; ++i) {
      position.emplace_back(0.5 + static_cast<double>(i % 9), 1.0 + 0.25 * f, 2.0 + 1.0 / 3.0);  // in the box
      velocity.emplace_back(0.1 * i, -0.2 * f, 1e-9);
      image.push_back({f, -static_cast<int32_t>(i), 2});
      orientation.push_back(Quat(Eigen::AngleAxisd(0.1 * i + 0.01 * f, Vec3(1, 2, 3).normalized())));
    }
    frame.step = 100 * f;
    frame.time = 0.5 * f;
    frame.box_edge = 10.0 + f;
    frame.position = position;
    frame.image = image;
    frame.velocity = velocity;
    frame.orientation = orientation;
    frame.translational_kinetic_energy = 1.5 + f;
    frame.rotational_kinetic_energy = 1.25 + f;
    frame.compressibility_factor = 3.0 + 0.1 * f;
  }
};

H5mdSetup make_setup(std::size_t n) {
  H5mdSetup s;
  for (std::size_t i = 0; i < n; ++i) {
    s.species.push_back(static_cast<int32_t>(i % 2));
    s.radius.push_back(i % 2 ? 0.6 : 0.8);
    s.mass.push_back(i % 2 ? 1.1 : 1.7);
  }
  s.provenance.program = "edbd-produce";
  s.provenance.config_yaml = "frames: 3\n";
  s.provenance.seed = 42;
  return s;
}

void write_frames(const fs::path& p, std::size_t n, int frames, const H5mdSetup& setup) {
  H5mdWriter w(p, setup);
  for (int f = 0; f < frames; ++f) w.write_frame(FrameData(n, f).frame);
  w.close();
}

bool is_vlen_string_attribute(const H5File& f, const std::string& object, const std::string& name) {
  AttributeId a(H5Aopen_by_name(f.id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  DatatypeId t(H5Aget_type(a.get()));
  return t && H5Tget_class(t.get()) == H5T_STRING && H5Tis_variable_str(t.get()) > 0;
}

}  // namespace

TEST_CASE("io: H5MD writer produces the expected layout", "[io][h5md]") {
  TempDir dir;
  const fs::path p = dir / "traj.h5md";
  const std::size_t n = 10;
  H5mdSetup setup = make_setup(n);
  setup.units = {"nm", "ps", "nm ps-1", ""};
  write_frames(p, n, 3, setup);

  H5File f = H5File::open(p);
  CHECK(f.read_attribute_array<int32_t>("/h5md", "version") == std::vector<int32_t>{1, 1});
  CHECK(f.read_string_attribute("/h5md/author", "name") == "edbd");
  CHECK(f.read_string_attribute("/h5md/creator", "name") == "edbd-produce");
  CHECK(f.read_string_attribute("/h5md/creator", "version") == std::string(edbd::version));
  const std::string t = "/particles/trajectory";
  CHECK(f.read_attribute<int32_t>(t + "/box", "dimension") == 3);
  CHECK(f.read_string_array_attribute(t + "/box", "boundary") == std::vector<std::string>(3, "periodic"));
  CHECK(is_vlen_string_attribute(f, t + "/box", "boundary"));
  using D = std::vector<hsize_t>;
  CHECK(f.shape(t + "/box/edges/value") == D{3, 3, 3});
  CHECK(f.shape(t + "/position/value") == D{3, n, 3});
  CHECK(f.shape(t + "/image/value") == D{3, n, 3});
  CHECK(f.shape(t + "/velocity/value") == D{3, n, 3});
  CHECK(f.shape(t + "/orientation/value") == D{3, n, 4});
  for (const char* e : {"/box/edges", "/position", "/image", "/velocity", "/orientation"}) {
    CHECK(f.shape(t + e + "/step") == D{3});
    CHECK(f.shape(t + e + "/time") == D{3});
  }
  CHECK(f.shape(t + "/species") == D{n});
  CHECK(f.shape(t + "/radius") == D{n});
  CHECK(f.shape(t + "/mass") == D{n});
  for (const char* o : {"translational_kinetic_energy", "rotational_kinetic_energy", "compressibility_factor"}) {
    const std::string g = std::string("/observables/") + o;
    CHECK(f.shape(g + "/value") == D{3});
    CHECK(f.shape(g + "/step") == D{3});
    CHECK(f.shape(g + "/time") == D{3});
  }
  // Units as variable-length strings (what MDAnalysis compares with its unit tables).
  CHECK(f.read_string_attribute(t + "/position/value", "unit") == "nm");
  CHECK(is_vlen_string_attribute(f, t + "/position/value", "unit"));
  CHECK(f.read_string_attribute(t + "/position/time", "unit") == "ps");
  CHECK(f.read_string_attribute(t + "/velocity/value", "unit") == "nm ps-1");
  CHECK(f.read_string_attribute(t + "/box/edges/value", "unit") == "nm");
  CHECK_FALSE(f.has_attribute(t + "/orientation/value", "unit"));
  // Extendible, chunked datasets.
  DatasetId d = f.open_dataset(t + "/position/value");
  PropListId dcpl(H5Dget_create_plist(d.get()));
  CHECK(H5Pget_layout(dcpl.get()) == H5D_CHUNKED);
  DataspaceId space(H5Dget_space(d.get()));
  hsize_t dims[3], maxdims[3];
  H5Sget_simple_extent_dims(space.get(), dims, maxdims);
  CHECK(maxdims[0] == H5S_UNLIMITED);
  // Box edges diag(L, L, L); orientation (w, x, y, z).
  const std::vector<double> edges = f.read_dataset<double>(t + "/box/edges/value", {3, 3, 3});
  CHECK(edges[9 * 2 + 0] == 12.0);
  CHECK(edges[9 * 2 + 4] == 12.0);
  CHECK(edges[9 * 2 + 1] == 0.0);
  const FrameData f2(n, 2);
  const std::vector<double> q = f.read_dataset<double>(t + "/orientation/value", {3, n, 4});
  CHECK(q[2 * n * 4 + 4 * 3 + 0] == f2.orientation[3].w());
  CHECK(q[2 * n * 4 + 4 * 3 + 1] == f2.orientation[3].x());
  // Default: no unit attributes (reduced units).
  const fs::path plain = dir / "plain.h5md";
  write_frames(plain, n, 1, make_setup(n));
  H5File g = H5File::open(plain);
  CHECK_FALSE(g.has_attribute(t + "/position/value", "unit"));
  CHECK(read_provenance(g, "/provenance").seed == 42);
}

TEST_CASE("io: H5MD reader returns what the writer wrote", "[io][h5md]") {
  TempDir dir;
  const fs::path p = dir / "traj.h5md";
  const std::size_t n = 7;
  H5mdSetup setup = make_setup(n);
  setup.extra_observables = {"msd"};
  {
    H5mdWriter w(p, setup);
    for (int f = 0; f < 4; ++f) {
      FrameData d(n, f);
      d.frame.extra_observables["msd"] = 0.01 * f;
      w.write_frame(d.frame);
    }
    CHECK(w.frames() == 4);
    FrameData bad(n, 4);
    CHECK_THROWS_WITH(w.write_frame(bad.frame), Catch::Contains("extra observable"));
    bad.frame.extra_observables["msd"] = 0.0;
    bad.frame.position = bad.frame.position.subspan(1);
    CHECK_THROWS_WITH(w.write_frame(bad.frame), Catch::Contains("traj.h5md: frame 4: position, image"));
    w.close();
  }
  const H5mdReader r(p);
  REQUIRE(r.frames() == 4);
  REQUIRE(r.size() == n);
  CHECK(r.times() == std::vector<double>{0.0, 0.5, 1.0, 1.5});
  CHECK(r.steps() == std::vector<int64_t>{0, 100, 200, 300});
  CHECK(r.species() == setup.species);
  CHECK(r.radius() == setup.radius);
  CHECK(r.mass() == setup.mass);
  for (int f = 0; f < 4; ++f) {
    const FrameData d(n, f);
    CHECK(r.box_edge(f) == 10.0 + f);
    CHECK(r.positions(f) == d.position);
    CHECK(r.velocities(f) == d.velocity);
    CHECK(r.images(f) == d.image);
    const std::vector<Vec3> u = r.unwrapped_positions(f);
    const std::vector<Quat> q = r.orientations(f);
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) CHECK(u[i][k] == d.position[i][k] + d.image[i][k] * (10.0 + f));
      CHECK(q[i].coeffs() == d.orientation[i].coeffs());
    }
  }
  CHECK(r.observable("compressibility_factor") == std::vector<double>{3.0, 3.1, 3.2, 3.0 + 0.1 * 3});
  CHECK(r.observable("msd")[3] == 0.03);
  CHECK(r.observable_names().size() == 4);
  CHECK(r.provenance().program == "edbd-produce");
  CHECK_THROWS_WITH(r.positions(4), Catch::Contains("no frame 4"));
}

TEST_CASE("io: H5MD frames are flushed: a killed writer leaves a readable file", "[io][h5md]") {
  TempDir dir;
  const fs::path p = dir / "killed.h5md";
  const std::size_t n = 50;
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    try {
      H5mdWriter w(p, make_setup(n));
      for (int f = 0; f < 5; ++f) w.write_frame(FrameData(n, f).frame);
      ::kill(::getpid(), SIGKILL);  // no close, no destructors, no exit handlers
    } catch (...) {
    }
    ::_exit(3);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(WTERMSIG(status) == SIGKILL);
  CHECK(h5md_frame_count(p) == 5);
  const H5mdReader r(p);
  CHECK(r.positions(4) == FrameData(n, 4).position);
  CHECK(r.observable("translational_kinetic_energy").back() == 1.5 + 4);
}

TEST_CASE("io: H5MD reopen truncates extra frames and appends", "[io][h5md]") {
  TempDir dir;
  const fs::path p = dir / "traj.h5md";
  const std::size_t n = 6;
  write_frames(p, n, 6, make_setup(n));
  {
    H5mdWriter w = H5mdWriter::reopen(p, 4);
    CHECK(w.frames() == 4);
    CHECK(h5md_frame_count(p) == 4);
    for (int f = 10; f < 12; ++f) w.write_frame(FrameData(n, f).frame);
    CHECK(w.frames() == 6);
  }  // destructor closes
  {
    const H5mdReader r(p);
    CHECK(r.frames() == 6);
    CHECK(r.times() == std::vector<double>{0.0, 0.5, 1.0, 1.5, 5.0, 5.5});
    CHECK(r.positions(4) == FrameData(n, 10).position);
    CHECK(r.observable("rotational_kinetic_energy").size() == 6);
  }
  CHECK_THROWS_WITH(H5mdWriter::reopen(p, 7), Catch::Contains("traj.h5md: has 6 complete frames, cannot keep 7"));
  // A frame half written by a killed run (one element longer than the rest) does not count.
  {
    H5File f = H5File::open(p, H5File::Mode::read_write);
    ExtendibleDataset d = ExtendibleDataset::open(f, "/particles/trajectory/position/value", H5T_NATIVE_DOUBLE, {n, 3});
    d.resize(7);
  }
  CHECK(h5md_frame_count(p) == 6);
  {
    H5mdWriter w = H5mdWriter::reopen(p, 6);
    w.write_frame(FrameData(n, 20).frame);
    w.close();
  }
  const H5mdReader r(p);
  CHECK(r.frames() == 7);
  CHECK(r.positions(6) == FrameData(n, 20).position);
  H5File f = H5File::open(p);
  CHECK(f.shape("/particles/trajectory/position/value") == std::vector<hsize_t>{7, n, 3});
}

TEST_CASE("io: H5MD reader rejects files that are not edbd trajectories", "[io][h5md][errors]") {
  TempDir dir;
  const fs::path state = dir / "state.h5";
  ParticleState s = ParticleState::uniform(4, 0.5, 1.0, 0.4);
  for (uint32_t i = 0; i < 4; ++i) s.position[i] = Vec3(i, 0, 0);
  write_state_file(state, s, 10.0, 0.0, Provenance{});
  CHECK_THROWS_WITH(H5mdReader(state), Catch::Contains("state.h5: not an edbd H5MD trajectory"));
  const fs::path traj = dir / "traj.h5md";
  write_frames(traj, 4, 3, make_setup(4));
  fs::resize_file(traj, fs::file_size(traj) / 2);
  CHECK_THROWS_WITH(H5mdReader(traj), Catch::Contains("traj.h5md: not an HDF5 file or truncated"));
  CHECK_THROWS_AS(H5mdWriter::reopen(traj, 1), IoError);
}

TEST_CASE("io: extended XYZ export for OVITO", "[io][extxyz]") {
  TempDir dir;
  const std::size_t n = 5;
  const FrameData a(n, 0), b(n, 1);
  const std::vector<double> radius{0.8, 0.6, 0.8, 0.6, 0.8};
  const std::vector<int32_t> species{0, 1, 0, 1, 0};
  const std::vector<ExtxyzFrame> frames{{10.0, 0.0, a.position, radius, a.orientation, species},
                                        {11.0, 0.5, b.position, radius, b.orientation, species}};
  const fs::path p = dir / "movie.xyz";
  write_extxyz(p, frames);
  std::ifstream in(p);
  std::string line;
  for (int f = 0; f < 2; ++f) {
    const FrameData& d = f ? b : a;
    std::getline(in, line);
    CHECK(line == "5");
    std::getline(in, line);
    const std::string L = f ? "11" : "10";
    CHECK_THAT(line, Catch::Contains("Lattice=\"" + L + " 0 0 0 " + L + " 0 0 0 " + L + "\""));
    CHECK_THAT(line, Catch::Contains("Properties=species:S:1:pos:R:3:radius:R:1:orientation:R:4"));
    CHECK_THAT(line, Catch::Contains("pbc=\"T T T\""));
    for (std::size_t i = 0; i < n; ++i) {
      std::getline(in, line);
      std::istringstream cols(line);
      std::string sp;
      double x, y, z, r, qx, qy, qz, qw;
      cols >> sp >> x >> y >> z >> r >> qx >> qy >> qz >> qw;
      CHECK(sp == std::string("T").append(std::to_string(species[i])));
      CHECK(Vec3(x, y, z) == d.position[i]);  // shortest round-trip formatting
      CHECK(r == radius[i]);
      // OVITO's column order: Orientation.X, .Y, .Z, .W (scalar part last).
      CHECK(qx == d.orientation[i].x());
      CHECK(qy == d.orientation[i].y());
      CHECK(qz == d.orientation[i].z());
      CHECK(qw == d.orientation[i].w());
    }
  }
  CHECK_FALSE(std::getline(in, line));
  // From an H5MD trajectory.
  const fs::path traj = dir / "traj.h5md";
  write_frames(traj, n, 3, make_setup(n));
  const fs::path xyz = dir / "traj.xyz";
  h5md_to_extxyz(traj, xyz);
  std::ifstream t(xyz);
  std::size_t lines = 0;
  while (std::getline(t, line)) ++lines;
  CHECK(lines == 3 * (n + 2));
}

// Writes the sample that tests/io/check_mdanalysis.py opens with MDAnalysis (to the path in
// $EDBD_H5MD_SAMPLE when set; the ".units.h5md" variant carries MDAnalysis-known units).
TEST_CASE("io: sample H5MD trajectory for MDAnalysis", "[io][h5md][mdanalysis]") {
  TempDir dir;
  const char* env = std::getenv("EDBD_H5MD_SAMPLE");
  const fs::path p = env && *env ? fs::path(env) : dir / "sample.h5md";
  const std::size_t n = 5;
  write_frames(p, n, 3, make_setup(n));
  H5mdSetup with_units = make_setup(n);
  with_units.units = {"nm", "ps", "nm ps-1", ""};
  fs::path pu = p;
  pu.replace_extension(".units.h5md");
  write_frames(pu, n, 3, with_units);
  CHECK(h5md_frame_count(p) == 3);
  CHECK(h5md_frame_count(pu) == 3);
  // What dynamics.method = brownian-dynamics writes: NaN kinetic energies (no velocities) in every
  // frame, and the compressibility factor NaN at the first frame (no time span yet).
  fs::path po = p;
  po.replace_extension(".overdamped.h5md");
  {
    H5mdWriter w(po, make_setup(n));
    for (int f = 0; f < 3; ++f) {
      FrameData d(n, f);
      d.frame.translational_kinetic_energy = std::nan("");
      d.frame.rotational_kinetic_energy = std::nan("");
      if (f == 0) d.frame.compressibility_factor = std::nan("");
      w.write_frame(d.frame);
    }
    w.close();
  }
  const H5mdReader r(po);
  CHECK(std::isnan(r.observable("translational_kinetic_energy")[2]));
  CHECK(std::isnan(r.observable("compressibility_factor")[0]));
  CHECK(r.observable("compressibility_factor")[1] == 3.1);
}
