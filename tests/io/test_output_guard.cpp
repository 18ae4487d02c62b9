// Output guards (issue 11, items 1 and 3): the per-output lock of a run and the check that no
// output is one of the run's inputs.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iterator>

#include "io/hdf5.hpp"
#include "io/output_guard.hpp"
#include "support/temp_dir.hpp"

using namespace edbd::io;
namespace fs = std::filesystem;

namespace {

struct TempDir : edbd::test_support::TempDir {
  TempDir() : edbd::test_support::TempDir("edbd-test-guard-") {}
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST_CASE("io: a second lock on one output fails naming the holder, release removes the lock file",
          "[io][lock]") {
  TempDir dir;
  const fs::path out = dir / "t.h5md";
  {
    const OutputLock first(out, "edbd-produce");
    CHECK(first.path() == dir / "t.h5md.lock");
    const std::string line = read_text(first.path());
    CHECK(line.rfind("pid " + std::to_string(::getpid()) + " on ", 0) == 0);
    CHECK(line.find("edbd-produce") != std::string::npos);
    // Also within one process (open-file-description locks, not per-process POSIX locks).
    CHECK_THROWS_WITH(OutputLock(out, "edbd-produce"),
                      Catch::Contains(out.string() + ": in use by another run (pid " + std::to_string(::getpid())) &&
                          Catch::Contains("edbd-produce"));
    CHECK(read_text(first.path()) == line);  // the failed attempt touched nothing
    const OutputLock other(dir / "other.h5md", "edbd-produce");  // another output: independent
  }
  CHECK(dir.entries() == 0);  // both lock files removed
  CHECK_NOTHROW(OutputLock(out, "edbd-produce"));
}

TEST_CASE("io: the lock of a killed run is free again (released by the kernel)", "[io][lock]") {
  TempDir dir;
  const fs::path out = dir / "state.h5";
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    OutputLock lock(out, "edbd-init");
    char c = 'x';
    (void)!::write(ready[1], &c, 1);
    ::pause();  // until SIGKILL
    ::_exit(0);
  }
  char c = 0;
  REQUIRE(::read(ready[0], &c, 1) == 1);
  ::close(ready[0]);
  ::close(ready[1]);
  CHECK_THROWS_WITH(OutputLock(out, "edbd-init"), Catch::Contains("pid " + std::to_string(child)));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(fs::exists(lock_path(out)));  // left behind by the kill, but no longer locked
  CHECK_NOTHROW(OutputLock(out, "edbd-init"));
  CHECK_FALSE(fs::exists(lock_path(out)));
}

TEST_CASE("io: same_file compares resolved paths and file identity", "[io][lock]") {
  TempDir dir;
  const fs::path a = dir / "a.h5";
  std::ofstream(a) << "data";
  fs::create_directories(dir / "sub");
  fs::create_symlink(a, dir / "link.h5");
  fs::create_hard_link(a, dir / "hard.h5");
  std::ofstream(dir / "b.h5") << "data";
  CHECK(same_file(a, a));
  CHECK(same_file(a, dir / "sub" / ".." / "a.h5"));
  CHECK(same_file(a, dir / "link.h5"));
  CHECK(same_file(a, dir / "hard.h5"));
  CHECK_FALSE(same_file(a, dir / "b.h5"));
  CHECK(same_file(dir / "new.h5", dir / "sub" / ".." / "new.h5"));  // neither exists
  CHECK_FALSE(same_file(dir / "new.h5", a));
  const std::string clash = input_as_output({{"--output", dir / "x.h5"}, {"analysis table", dir / "link.h5"}},
                                            {{"--input", a}});
  CHECK(clash == "analysis table " + (dir / "link.h5").string() + " is the same file as --input " + a.string());
  CHECK(input_as_output({{"--output", dir / "x.h5"}}, {{"--input", a}}).empty());
}
