// State files and atomic output: bitwise round trips, a bitwise resume through a file, and a clear
// IoError (and no damage to existing outputs) for every kind of bad file.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

#include "core/initial_state.hpp"
#include "core/simulation.hpp"
#include "core/version.hpp"
#include "io/atomic_file.hpp"
#include "io/state_file.hpp"
#include "support/compare.hpp"
#include "support/systems.hpp"
#include "support/temp_dir.hpp"

using namespace edbd;
using namespace edbd::io;
using edbd::test_support::brownian_rough_options;
using edbd::test_support::fcc_start;
using edbd::test_support::newtonian_rough_options;
using edbd::test_support::require_identical;
namespace fs = std::filesystem;

namespace {

struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("edbd-test-io-") {}
};

ParticleState make_particles(std::size_t n = 108) {
  ParticleState s = ParticleState::uniform(n, 0.8, 1.7, 0.3);
  for (uint32_t i = 0; i < s.size(); i += 3) s.radius[i] = 0.6, s.mass[i] = 1.1, s.inertia[i] = 0.35 * 1.1 * 0.36;
  fcc_start(s, 0.3, 0.7, 5);
  std::mt19937_64 rng(8);
  for (uint32_t i = 0; i < s.size(); ++i) {
    s.image[i] = {static_cast<int32_t>(rng() % 7) - 3, static_cast<int32_t>(rng() % 5) - 2, -static_cast<int32_t>(i)};
    s.spin[i] = Vec3(std::ldexp(1.0, -30) * i, -0.1 * i, 1.0 / 3.0);
    s.local_time[i] = 0.125 * i + 1e-17;
  }
  return s;
}

Provenance make_provenance() {
  Provenance p;
  p.program = "edbd-test";
  p.config_yaml = "phi: 0.3\nrule: smooth\nlist: [1, 2, 3]\n";
  p.command_line = "edbd-test --seed 42 'a b'";
  p.seed = 0xFFFFFFFFFFFFFFF1ull;
  return p;
}

template <class T>
bool bitwise_equal(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void require_same_particles(const ParticleState& a, const ParticleState& b) {
  REQUIRE(a.size() == b.size());
  CHECK(bitwise_equal(a.position, b.position));
  CHECK(bitwise_equal(a.velocity, b.velocity));
  CHECK(bitwise_equal(a.local_time, b.local_time));
  CHECK(bitwise_equal(a.image, b.image));
  CHECK(bitwise_equal(a.radius, b.radius));
  CHECK(bitwise_equal(a.mass, b.mass));
  CHECK(bitwise_equal(a.inertia, b.inertia));
  CHECK(bitwise_equal(a.spin, b.spin));
  for (std::size_t i = 0; i < a.size(); ++i) REQUIRE(a.orientation[i].coeffs() == b.orientation[i].coeffs());
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Rewrites one thing in a valid state file with the raw HDF5 API.
template <class Edit>
void edit_file(const fs::path& p, Edit&& edit) {
  H5File f = H5File::open(p, H5File::Mode::read_write);
  edit(f);
  f.close();
}

}  // namespace

TEST_CASE("io: state file round trip is bitwise", "[io][state]") {
  TempDir dir;
  const fs::path file = dir / "state.h5";
  const ParticleState s = make_particles();
  const Provenance prov = make_provenance();
  const std::map<std::string, double> obs{{"msd", 4.25}, {"q6", 0.3125}, {"fs_decay", 1e-300}};
  const std::map<std::string, std::vector<double>> arrays{{"fs_curve", {1.0, 0.5, 0.25}}};
  write_state_file(file, s, 7.5, 12.25, prov, nullptr, obs, arrays);
  REQUIRE(dir.entries() == 1);  // no temporary left behind

  const StateFile r = read_state_file(file);
  require_same_particles(s, r.particles);
  CHECK(r.box_edge == 7.5);
  CHECK(r.time == 12.25);
  CHECK_FALSE(r.engine.has_value());
  CHECK(r.observables == obs);
  CHECK(r.observable_arrays == arrays);
  CHECK(r.provenance.program == prov.program);
  CHECK(r.provenance.version == std::string(edbd::version));
  CHECK(r.provenance.config_yaml == prov.config_yaml);
  CHECK(r.provenance.command_line == prov.command_line);
  CHECK(r.provenance.seed == prov.seed);
  CHECK(r.provenance.created_utc.size() == 20);
  CHECK(r.provenance.created_utc.back() == 'Z');

  // Layout seen through the raw API: root attributes and shapes.
  H5File f = H5File::open(file);
  CHECK(f.read_string_attribute("/", "format") == "edbd-state");
  CHECK(f.read_attribute<int32_t>("/", "schema_version") == 1);
  CHECK(f.shape("/particles/orientation") == std::vector<hsize_t>{s.size(), 4});
  CHECK(f.shape("/particles/image") == std::vector<hsize_t>{s.size(), 3});
  // Orientation is stored (w, x, y, z).
  const std::vector<double> q = f.read_dataset<double>("/particles/orientation", {s.size(), 4});
  CHECK(q[0] == s.orientation[0].w());
  CHECK(q[1] == s.orientation[0].x());
  CHECK(q[3] == s.orientation[0].z());
}

TEST_CASE("io: a checkpoint through a state file resumes bitwise", "[io][state][checkpoint]") {
  SimulationOptions brownian_rough = brownian_rough_options();
  brownian_rough.tc_time = 1e-3;
  const SimulationOptions newtonian_rough = newtonian_rough_options();
  for (const auto& options : {SimulationOptions{}, newtonian_rough, brownian_rough}) {
    auto make = [&] {
      ParticleState s = make_particles(256);
      for (auto& im : s.image) im = {0, 0, 0};
      for (auto& t : s.local_time) t = 0.0;
      for (auto& w : s.spin) w = Vec3::Zero();
      const Box box = place_on_fcc_lattice(s, 0.4, 11);
      assign_maxwell_boltzmann(s, 0.65, 12);
      return Simulation(std::move(s), box, options);
    };
    Simulation straight = make();
    straight.run_until(2.5);
    Simulation first = make();
    first.run_until(1.234);
    TempDir dir;
    const fs::path file = dir / "checkpoint.h5";
    const EngineState saved = first.checkpoint();
    write_state_file(file, first.lazy_state(), first.box().edge, first.time(), make_provenance(), &saved,
                     {{"collisions", double(first.counters().collisions)}});
    StateFile r = read_state_file(file);
    REQUIRE(r.engine.has_value());
    const EngineState& e = *r.engine;
    require_same_particles(saved.particles, e.particles);
    CHECK(bitwise_equal(saved.list_centre, e.list_centre));
    CHECK(saved.neighbour_ids == e.neighbour_ids);
    CHECK(bitwise_equal(saved.event_time, e.event_time));
    CHECK(bitwise_equal(saved.last_collision, e.last_collision));
    CHECK(saved.spin_epoch == e.spin_epoch);
    CHECK(saved.counters.pair_checks == e.counters.pair_checks);
    CHECK(saved.counters.virial == e.counters.virial);
    Simulation resumed = Simulation::resume(std::move(*r.engine), options);
    resumed.run_until(2.5);
    REQUIRE(straight.counters().collisions > 300);
    require_identical(resumed, straight);
  }
}

TEST_CASE("io: bad state files give one clear IoError", "[io][state][errors]") {
  TempDir dir;
  const fs::path good = dir / "good.h5";
  ParticleState s = ParticleState::uniform(108, 0.8, 1.7, 0.3);
  const Box box = place_on_fcc_lattice(s, 0.3, 5);
  assign_maxwell_boltzmann(s, 0.7, 6);
  Simulation sim(s, box, SimulationOptions{});
  sim.run_until(0.1);
  const EngineState engine = sim.checkpoint();
  write_state_file(good, engine.particles, box.edge, sim.time(), make_provenance(), &engine);
  REQUIRE_NOTHROW(read_state_file(good));
  auto copy = [&](const std::string& name) {
    const fs::path p = dir / name;
    fs::copy_file(good, p, fs::copy_options::overwrite_existing);
    return p;
  };
  auto message = [](const fs::path& p) -> std::string {
    try {
      read_state_file(p);
    } catch (const IoError& e) {
      return e.what();
    }
    return "no error";
  };
  auto single_line = [](const std::string& m) { return m.find('\n') == std::string::npos; };

  SECTION("schema version mismatch") {
    const fs::path p = copy("v2.h5");
    edit_file(p, [](H5File& f) { f.write_attribute<int32_t>("/", "schema_version", 2); });
    const std::string m = message(p);
    CHECK_THAT(m, Catch::Contains("v2.h5") && Catch::Contains("schema version 2, this program reads 1"));
    CHECK(single_line(m));
  }
  SECTION("wrong format string") {
    const fs::path p = copy("format.h5");
    edit_file(p, [](H5File& f) { f.write_string_attribute("/", "format", "something-else"); });
    CHECK_THAT(message(p), Catch::Contains("format.h5") && Catch::Contains("format 'something-else', expected 'edbd-state'"));
  }
  SECTION("no format attribute (another kind of HDF5 file)") {
    const fs::path p = dir / "other.h5";
    H5File f = H5File::create(p);
    f.create_group("/data");
    f.close();
    CHECK_THAT(message(p), Catch::Contains("not an edbd state file"));
  }
  SECTION("truncated file") {
    const fs::path p = copy("truncated.h5");
    fs::resize_file(p, fs::file_size(p) / 2);
    const std::string m = message(p);
    CHECK_THAT(m, Catch::Contains("truncated.h5: ") && Catch::Contains("truncated"));
    CHECK(single_line(m));
  }
  SECTION("random garbage") {
    const fs::path p = dir / "garbage.h5";
    std::ofstream out(p, std::ios::binary);
    std::mt19937 rng(1);
    for (int i = 0; i < 10000; ++i) out.put(static_cast<char>(rng()));
    out.close();
    CHECK_THAT(message(p), Catch::Contains("garbage.h5: not an HDF5 file"));
  }
  SECTION("missing file") {
    CHECK_THAT(message(dir / "absent.h5"), Catch::Contains("absent.h5: no such file"));
  }
  SECTION("missing dataset") {
    const fs::path p = copy("missing.h5");
    edit_file(p, [](H5File& f) { H5Ldelete(f.id(), "/particles/velocity", H5P_DEFAULT); });
    CHECK_THAT(message(p), Catch::Contains("missing.h5: dataset /particles/velocity: missing"));
  }
  SECTION("missing engine dataset") {
    const fs::path p = copy("missing_engine.h5");
    edit_file(p, [](H5File& f) { H5Ldelete(f.id(), "/engine/event_time", H5P_DEFAULT); });
    CHECK_THAT(message(p), Catch::Contains("dataset /engine/event_time: missing"));
  }
  SECTION("wrong length") {
    const fs::path p = copy("length.h5");
    edit_file(p, [&](H5File& f) {
      const std::vector<double> m(s.size() - 1, 1.0);
      f.write_dataset<double>("/particles/mass", m.data(), {m.size()});
    });
    CHECK_THAT(message(p), Catch::Contains("dataset /particles/mass: shape [107], expected [108]"));
  }
  SECTION("wrong shape") {
    const fs::path p = copy("shape.h5");
    edit_file(p, [&](H5File& f) {
      const std::vector<double> q(3 * s.size(), 0.5);
      f.write_dataset<double>("/particles/orientation", q.data(), {s.size(), 3});
    });
    CHECK_THAT(message(p), Catch::Contains("dataset /particles/orientation: shape [108][3], expected [108][4]"));
  }
  SECTION("wrong type") {
    const fs::path p = copy("type.h5");
    edit_file(p, [&](H5File& f) {
      const std::vector<int32_t> r(s.size(), 1);
      f.write_dataset<int32_t>("/particles/radius", r.data(), {r.size()});
    });
    CHECK_THAT(message(p), Catch::Contains("dataset /particles/radius: wrong type"));
  }
  SECTION("NaN values") {
    const fs::path p = copy("nan.h5");
    edit_file(p, [&](H5File& f) {
      std::vector<double> v = f.read_dataset<double>("/particles/velocity", {s.size(), 3});
      v[3 * 5 + 1] = std::nan("");
      f.write_dataset<double>("/particles/velocity", v.data(), {s.size(), 3});
    });
    CHECK_THAT(message(p), Catch::Contains("nan.h5: dataset /particles/velocity: particle 5: not finite"));
  }
  SECTION("non-positive radius") {
    const fs::path p = copy("radius.h5");
    edit_file(p, [&](H5File& f) {
      std::vector<double> r(s.size(), 0.8);
      r[7] = 0.0;
      f.write_dataset<double>("/particles/radius", r.data(), {r.size()});
    });
    CHECK_THAT(message(p), Catch::Contains("dataset /particles/radius: particle 7: must be positive"));
  }
}

TEST_CASE("io: failed writes leave existing outputs untouched and no temporary", "[io][atomic]") {
  TempDir dir;
  const fs::path file = dir / "out.h5";
  const ParticleState s = make_particles();
  write_state_file(file, s, 20.0, 1.0, make_provenance());
  const std::string before = read_bytes(file);
  REQUIRE(dir.entries() == 1);

  SECTION("a throw inside the write callback") {
    CHECK_THROWS_WITH(write_atomically(file,
                                       [&](const fs::path& tmp) {
                                         H5File f = H5File::create(tmp, file.string());
                                         f.create_group("/half");
                                         f.close();
                                         REQUIRE(fs::exists(tmp));
                                         throw std::runtime_error("simulated failure midway");
                                       }),
                      "simulated failure midway");
  }
  SECTION("a failure midway through write_state_file") {
    // An observable name with '/' cannot be created after the particles are written.
    CHECK_THROWS_WITH(write_state_file(file, s, 20.0, 2.0, make_provenance(), nullptr, {{"no/such/group", 1.0}}),
                      Catch::Contains("out.h5: dataset /observables/no/such/group: cannot create"));
  }
  SECTION("invalid data is rejected before anything is written") {
    ParticleState bad = s;
    bad.position[3][2] = std::nan("");
    CHECK_THROWS_WITH(write_state_file(file, bad, 20.0, 2.0, make_provenance()),
                      Catch::Contains("out.h5: cannot write particles/position: particle 3: not finite"));
    bad = s;
    bad.mass.pop_back();
    CHECK_THROWS_WITH(write_state_file(file, bad, 20.0, 2.0, make_provenance()),
                      Catch::Contains("mass: length 107, expected 108"));
  }
  SECTION("an unwritable temporary") {
    const fs::path tmp = dir / ("out.h5.tmp-" + std::to_string(::getpid()));
    fs::create_directories(tmp / "occupied");
    CHECK_THROWS_WITH(write_state_file(file, s, 20.0, 2.0, make_provenance()),
                      Catch::Contains("out.h5: cannot create HDF5 file"));
    fs::remove_all(tmp);
  }
  CHECK(read_bytes(file) == before);
  CHECK(dir.entries() == 1);
  CHECK(read_state_file(file).time == 1.0);
}

TEST_CASE("io: AtomicOutputFile commits by rename and cleans up", "[io][atomic]") {
  TempDir dir;
  const fs::path file = dir / "x.txt";
  {
    AtomicOutputFile out(file);
    CHECK(out.temporary().parent_path() == file.parent_path());
    CHECK(out.temporary().filename().string() == "x.txt.tmp-" + std::to_string(::getpid()));
    std::ofstream(out.temporary()) << "new";
    CHECK_FALSE(fs::exists(file));
    out.commit();
    CHECK(out.committed());
  }
  CHECK(read_bytes(file) == "new");
  {
    AtomicOutputFile out(file);
    std::ofstream(out.temporary()) << "abandoned";
  }  // not committed
  CHECK(read_bytes(file) == "new");
  CHECK(dir.entries() == 1);
  {
    AtomicOutputFile out(file);
    CHECK_THROWS_WITH(out.commit(), Catch::Contains("nothing was written"));
  }
}

TEST_CASE("io: unwritable output locations are reported before any work", "[io][atomic]") {
  TempDir dir;
  CHECK_THROWS_WITH(check_output_writable(dir / "no_such_dir" / "out.h5"),
                    Catch::Contains("out.h5: cannot write: directory") && Catch::Contains("does not exist"));
  std::ofstream(dir / "plain_file") << "x";
  CHECK_THROWS_WITH(check_output_writable(dir / "plain_file" / "out.h5"), Catch::Contains("is not a directory"));
  fs::create_directories(dir / "adir");
  CHECK_THROWS_WITH(check_output_writable(dir / "adir"), Catch::Contains("a directory of that name exists"));
  CHECK_THROWS_AS(AtomicOutputFile(dir / "no_such_dir" / "out.h5"), IoError);
  CHECK_THROWS_AS(write_state_file(dir / "no_such_dir" / "out.h5", make_particles(), 20.0, 0.0, make_provenance()),
                  IoError);
  CHECK_NOTHROW(check_output_writable(dir / "fine.h5"));
  CHECK(dir.entries() == 2);  // the probe file is gone
  if (::geteuid() != 0) {  // root ignores permission bits
    fs::create_directories(dir / "ro");
    fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    CHECK_THROWS_WITH(check_output_writable(dir / "ro" / "out.h5"), Catch::Contains("cannot write in directory"));
    fs::permissions(dir / "ro", fs::perms::owner_all);
  }
}

TEST_CASE("io: join_command_line quotes what the shell would split", "[io][provenance]") {
  const char* argv[] = {"edbd-init", "--phi", "0.494", "--name", "two words", "it's"};
  CHECK(join_command_line(6, argv) == "edbd-init --phi 0.494 --name 'two words' 'it'\\''s'");
}
