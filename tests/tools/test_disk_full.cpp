// A full disk (issue 11, item 2): at every size of a small tmpfs, a stage program either succeeds
// or exits 1 with one error line naming the output and the full disk (not a crash in HDF5's exit
// handler), and leaves nothing but a checkpoint that --resume continues once there is room.
// Mounting needs CAP_SYS_ADMIN (root in a container that allows it); elsewhere the cases are
// skipped with a message (Catch2 2 has no SKIP: the message starts "skipped:").
#include <sys/mount.h>

#include <cerrno>
#include <cstring>

#include "resume_fixture.hpp"

using namespace tools_test;

namespace {

// A tmpfs of a given size mounted on a fresh directory, unmounted on destruction.
class SmallDisk {
 public:
  explicit SmallDisk(const fs::path& dir) : dir_(dir) {
    fs::create_directories(dir_);
    mounted_ = ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, "size=64k") == 0;
    if (!mounted_) why_ = std::strerror(errno);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  ~SmallDisk() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  const fs::path& dir() const { return dir_; }
  // Empties the disk and gives it `size` (tmpfs syntax: "300k", "2m").
  void reset(const std::string& size) {
    for (const auto& e : fs::directory_iterator(dir_)) fs::remove_all(e.path());
    resize(size);
  }
  void resize(const std::string& size) {
    const std::string options = "size=" + size;
    REQUIRE(::mount(nullptr, dir_.c_str(), nullptr, MS_REMOUNT | MS_NOSUID | MS_NODEV, options.c_str()) == 0);
  }

 private:
  fs::path dir_;
  bool mounted_ = false;
  std::string why_;
};

// The error line of a run that hit the full disk.
void check_disk_full_error(const Result& r, const std::string& program, const fs::path& dir) {
  INFO(describe(r));
  REQUIRE(r.exited);  // not killed (SIGSEGV in HDF5's exit handler, before the fix)
  CHECK(r.status == 1);
  check_one_error_line(r, program);
  CHECK(r.err.find(dir.string()) != std::string::npos);  // names the output
  CHECK(r.err.find("No space left on device") != std::string::npos);
  CHECK(r.err.find("disk full: the file system of " + dir.string()) != std::string::npos);
}

const std::vector<std::string> sizes{"16k", "64k", "128k", "256k", "512k", "1m", "2m"};

}  // namespace

TEST_CASE("a full disk: edbd-init exits 1 with one line and leaves nothing", "[tools][diskfull]") {
  TempDir work("diskfull-init");
  SmallDisk disk(work / "disk");
  if (!disk.mounted()) {
    WARN("skipped: cannot mount a tmpfs here (" << disk.why() << ")");
    return;
  }
  const fs::path out = disk.dir() / "s.h5";
  const auto args = cat(sets({"system.n_particles=4000", "system.packing_fraction=0.3"}), {"-q", "--output", out.string()});
  int failed = 0;
  for (const std::string& size : sizes) {
    INFO("tmpfs size " << size);
    disk.reset(size);
    const Result r = run(init_program, args, work.path());
    if (r.exited && r.status == 0) {
      CHECK(listing(disk.dir()) == std::set<std::string>{"s.h5"});
      continue;
    }
    ++failed;
    check_disk_full_error(r, "edbd-init", disk.dir());
    CHECK(listing(disk.dir()).empty());
  }
  CHECK(failed >= 3);
}

TEST_CASE("a full disk: edbd-produce leaves nothing but a checkpoint that --resume continues bitwise",
          "[tools][diskfull]") {
  TempDir work("diskfull-produce");
  SmallDisk disk(work / "disk");
  if (!disk.mounted()) {
    WARN("skipped: cannot mount a tmpfs here (" << disk.why() << ")");
    return;
  }
  const fs::path in = work / "in.h5", ref = work / "ref.h5md", out = disk.dir() / "t.h5md";
  const auto config = sets({"system.n_particles=500", "system.packing_fraction=0.3", "produce.duration=20",
                            "produce.observable_interval=0.1"});
  REQUIRE(run(init_program, cat(config, {"-q", "--output", in.string()}), work.path()).status == 0);
  for (const std::string interval : {"0.001", "1e9"}) {  // frequent checkpoints, or none
    INFO("run.checkpoint_interval_s = " << interval);
    const auto args = [&](const fs::path& output) {
      return cat(cat(config, sets({"run.checkpoint_interval_s=" + interval})),
                 {"-q", "--input", in.string(), "--output", output.string()});
    };
    REQUIRE(run(produce_program, args(ref), work.path()).status == 0);
    int failed = 0, resumed = 0;
    for (const std::string& size : sizes) {
      INFO("tmpfs size " << size);
      disk.reset(size);
      const Result r = run(produce_program, args(out), work.path());
      REQUIRE_FALSE((r.exited && r.status == 0));  // the trajectory needs more than 2 MB
      ++failed;
      check_disk_full_error(r, "edbd-produce", disk.dir());
      const auto left = listing(disk.dir());
      if (left.empty()) {
        CHECK(r.err.find("nothing kept") != std::string::npos);
        continue;
      }
      CHECK(left == std::set<std::string>{"t.h5md.checkpoint.h5", "t.h5md.partial"});
      CHECK(interval == std::string("0.001"));
      CHECK(r.err.find("--resume") != std::string::npos);
      // Room again: --resume continues to the uninterrupted trajectory.
      disk.resize("64m");
      const Result resume = run(produce_program, cat(args(out), {"--resume"}), work.path());
      INFO(describe(resume));
      REQUIRE(resume.status == 0);
      check_same_trajectory(ref, out);
      CHECK(listing(disk.dir()) == std::set<std::string>{"t.h5md"});
      ++resumed;
    }
    CHECK(failed == static_cast<int>(sizes.size()));
    if (interval == std::string("0.001")) CHECK(resumed >= 2);
    fs::remove(ref);
  }
}

TEST_CASE("a full disk: edbd-analyse writes its results and tables all or none, old ones keep their bytes",
          "[tools][diskfull][analyse]") {
  TempDir work("diskfull-analyse");
  SmallDisk disk(work / "disk");
  if (!disk.mounted()) {
    WARN("skipped: cannot mount a tmpfs here (" << disk.why() << ")");
    return;
  }
  const auto config = sets({"system.n_particles=108", "system.packing_fraction=0.3", "produce.duration=5",
                            "produce.observable_interval=0.5"});
  const fs::path in = work / "in.h5", traj = work / "t.h5md", out = disk.dir() / "res.h5";
  REQUIRE(run(init_program, cat(config, {"-q", "--output", in.string()}), work.path()).status == 0);
  REQUIRE(run(produce_program, cat(config, {"-q", "--input", in.string(), "--output", traj.string()}), work.path())
              .status == 0);
  const std::set<std::string> all{"res.h5", "res.energies.csv", "res.dynamics.csv", "res.rdf.csv",
                                  "res.structure_factor.csv"};
  int failed = 0, succeeded = 0;
  for (const std::string size : {"16k", "40k", "80k", "120k", "160k", "400k"}) {
    for (const bool old_outputs : {false, true}) {
      INFO("tmpfs size " << size << (old_outputs ? ", over old outputs" : ""));
      disk.reset(size);
      if (old_outputs) {
        if (size == std::string("16k")) continue;  // they would not fit
        for (const auto& name : all) write_text(disk.dir() / name, "old " + name + "\n");
        for (const auto& name : all) REQUIRE(read_text(disk.dir() / name) == "old " + name + "\n");
      }
      const Result r = run(analyse_program, cat(config, {"-q", "--input", traj.string(), "--output", out.string()}),
                           work.path());
      CHECK(listing(disk.dir()) == (r.exited && r.status == 0 ? all : old_outputs ? all : std::set<std::string>{}));
      if (r.exited && r.status == 0) {
        ++succeeded;
        continue;
      }
      ++failed;
      check_disk_full_error(r, "edbd-analyse", disk.dir());
      if (old_outputs)
        for (const auto& name : all) CHECK(read_text(disk.dir() / name) == "old " + name + "\n");
    }
  }
  CHECK(failed >= 4);
  CHECK(succeeded >= 1);
}
