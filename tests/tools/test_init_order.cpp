// edbd-init numbers the particles of random and compressed starts along a Z-curve (the lattice
// start is built in that order), so that large systems keep neighbours' data together.
#include "core/initial_state.hpp"
#include "io/state_file.hpp"
#include "tool_runner.hpp"

using namespace tools_test;

TEST_CASE("edbd-init writes random and compressed starts in Z-curve order", "[tools][init]") {
  TempDir work("init-order");
  for (const char* method : {"random", "compress"}) {
    const fs::path state = work / (std::string(method) + ".h5");
    const Result w = run(init_program,
                         cat(sets({"system.n_particles=500", "system.packing_fraction=0.25",
                                   std::string("init.method=") + method, "init.compress_initial_packing_fraction=0.2"}),
                             {"-q", "--output", state.string()}),
                         work.path());
    INFO(method << ": " << describe(w));
    REQUIRE(w.status == 0);
    const edbd::io::StateFile s = edbd::io::read_state_file(state);
    edbd::ParticleState sorted = s.particles;
    edbd::sort_along_z_curve(sorted, edbd::Box(s.box_edge));
    CHECK(same_bits(sorted.position, s.particles.position));  // already in that order
  }
}
