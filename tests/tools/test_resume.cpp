// Kill and resume (issue 4, deliverable 5): stage programs killed with SIGKILL at pseudo-random
// moments and resumed with --resume end with output bitwise identical to an uninterrupted run.
#include <algorithm>

#include "resume_fixture.hpp"

using namespace tools_test;

namespace {

// Waits until `proc` has written a checkpoint of a later time than `after` (read whole: a
// checkpoint is replaced by a rename), or ends; false on timeout or end.
bool wait_for_checkpoint_after(Process& proc, const fs::path& ckpt, double after, double timeout_s) {
  const auto advanced = [&] {
    try {
      return fs::exists(ckpt) && edbd::io::read_state_file(ckpt).time > after;
    } catch (const std::exception&) {
      return false;  // replaced while being read: try again
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    if (advanced()) return true;
    if (proc.poll()) return advanced();
    sleep_s(0.005);
  }
  return false;
}

// Runs program (with stage_args(in, out)) killed `kills` times, each segment `delay` after it wrote
// a checkpoint later than the one it started from (every segment makes progress, however slowly
// a loaded machine starts it up: checked); each later segment runs with --resume. Then a final
// --resume to completion. Checks after every kill that the final output does not exist yet and
// that the checkpoint is a complete, readable state file.
void kill_and_resume(const std::string& program, const fs::path& in, const fs::path& out, int kills,
                     std::mt19937& rng, std::uniform_real_distribution<double>& delay, const fs::path& capture,
                     const std::vector<std::string>& extra = {}) {
  const fs::path ckpt = checkpoint_of(out);
  double previous_checkpoint_time = -1.0;
  for (int k = 0; k < kills; ++k) {
    INFO("kill " << k + 1 << " of " << kills << " of " << program);
    std::vector<std::string> args = cat(stage_args(in, out), extra);
    if (k > 0) args.push_back("--resume");
    Process proc(program, args, capture);
    const double d = delay(rng);
    REQUIRE(wait_for_checkpoint_after(proc, ckpt, previous_checkpoint_time, 20.0));
    sleep_s(d);
    const bool ended_early = proc.poll();
    proc.kill(SIGKILL);
    const Result r = proc.wait();
    INFO(describe(r));
    REQUIRE_FALSE(ended_early);  // the run must still be going: make it longer otherwise
    REQUIRE_FALSE(r.exited);
    REQUIRE(r.signal == SIGKILL);
    // A killed run leaves no final output (a partial trajectory is never under the final name) ...
    CHECK_FALSE(fs::exists(out));
    // ... and its checkpoint is complete (written atomically).
    REQUIRE(fs::exists(ckpt));
    edbd::io::StateFile c;
    REQUIRE_NOTHROW(c = edbd::io::read_state_file(ckpt));
    CHECK(c.engine.has_value());
    CHECK(c.time > previous_checkpoint_time);
    previous_checkpoint_time = c.time;
  }
  std::vector<std::string> args = cat(stage_args(in, out), extra);
  args.push_back("--resume");
  const Result r = run(program, args, capture);
  INFO("final resume: " << describe(r));
  REQUIRE(r.exited);
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  CHECK(fs::exists(out));
  CHECK_FALSE(fs::exists(ckpt));  // removed after success
}

}  // namespace

TEST_CASE("edbd-produce killed ten times and resumed gives the uninterrupted trajectory bitwise",
          "[tools][resume][produce]") {
  TempDir work("resume-produce");
  const fs::path ref = work / "ref", killed = work / "killed";
  fs::create_directories(ref);
  fs::create_directories(killed);
  // Shared input: init + equilibrate once.
  const fs::path a = work / "a.h5", b = work / "b.h5";
  {
    const Result r1 = run(init_program, stage_args({}, a), work.path());
    REQUIRE(r1.status == 0);
    const Result r2 = run(equilibrate_program, stage_args(a, b), work.path());
    INFO(describe(r2));
    REQUIRE(r2.status == 0);
  }
  // Uninterrupted reference, twice the fixture's production: each segment's fixed part (its first
  // checkpoint comes 0.05 s after it starts, plus its start-up) does not shrink with a faster
  // engine, and with the fixture's 2.3 s run ten segments sometimes reached the end under load.
  const std::vector<std::string> longer = sets({"produce.duration=1000"});
  const fs::path ref_out = ref / "t.h5md";
  const Result r = run(produce_program, cat(stage_args(b, ref_out), longer), work.path());
  INFO(describe(r));
  REQUIRE(r.status == 0);
  INFO("uninterrupted run: " << r.seconds << " s");
  REQUIRE(r.seconds > 0.5);
  CHECK(listing(ref) == std::set<std::string>{"t.h5md"});

  // Ten kills at fixed-seed pseudo-random moments after each segment's first checkpoint, resumed
  // each time. The delays, in [0.02, 0.15] s for an uninterrupted run of 3.3 s, scale with the
  // measured run (shorter on faster machines, longer on a loaded one) so that all ten kills hit a
  // running program (checked): ten segments advance the run by about 10 (0.05 + 0.085 scale) s
  // plus start-ups, about half of it (the run took 4.5 s at two jobs a core).
  const double scale = std::clamp(r.seconds / 3.3, 0.3, 5.0);
  std::mt19937 rng(20240501u);
  std::uniform_real_distribution<double> delay(0.02 * scale, 0.15 * scale);
  const fs::path out = killed / "t.h5md";
  kill_and_resume(produce_program, b, out, 10, rng, delay, work.path(), longer);
  check_same_trajectory(ref_out, out);
  // A SIGKILL during a checkpoint write leaves '<out>.checkpoint.h5.tmp-<pid>' behind (nothing can
  // remove it in the killed process); the resumed run cleans up such stale temporaries, and the
  // partial trajectory and the checkpoint are gone.
  INFO("directory after the resumed run: " << join(listing(killed)));
  CHECK(listing(killed) == std::set<std::string>{"t.h5md"});
}

TEST_CASE("edbd-equilibrate killed and resumed gives the uninterrupted state bitwise",
          "[tools][resume][equilibrate]") {
  TempDir work("resume-equilibrate");
  const fs::path ref = work / "ref", killed = work / "killed";
  fs::create_directories(ref);
  fs::create_directories(killed);
  const fs::path a = work / "a.h5";
  REQUIRE(run(init_program, stage_args({}, a), work.path()).status == 0);
  const fs::path ref_out = ref / "b.h5";
  const Result r = run(equilibrate_program, stage_args(a, ref_out), work.path());
  INFO(describe(r));
  REQUIRE(r.status == 0);
  INFO("uninterrupted run: " << r.seconds << " s");
  REQUIRE(r.seconds > 0.5);

  const double scale = std::clamp(r.seconds / 1.5, 0.3, 5.0);  // ~1.5 s on one idle core
  std::mt19937 rng(424242u);
  std::uniform_real_distribution<double> delay(0.05 * scale, 0.15 * scale);
  const fs::path out = killed / "b.h5";
  kill_and_resume(equilibrate_program, a, out, 3, rng, delay, work.path());
  check_same_state(ref_out, out);
  const auto s = edbd::io::read_state_file(out);
  CHECK(s.observables.count("equilibration_time") == 1);
  CHECK_FALSE(s.engine.has_value());
}

TEST_CASE("resuming without a checkpoint (--resume) is one clear error", "[tools][resume][errors]") {
  TempDir work("resume-none");
  const fs::path dir = work / "run";
  fs::create_directories(dir);
  const fs::path a = dir / "a.h5";
  REQUIRE(run(init_program, stage_args({}, a), work.path()).status == 0);
  const auto before = listing(dir);
  for (const auto& [program, name, out] :
       {std::tuple{equilibrate_program, std::string("edbd-equilibrate"), dir / "b.h5"},
        std::tuple{produce_program, std::string("edbd-produce"), dir / "t.h5md"}}) {
    INFO(name);
    std::vector<std::string> args = stage_args(a, out);
    args.push_back("--resume");
    const Result r = run(program, args, work.path());
    check_one_error_line(r, name);
    CHECK(r.err.find("checkpoint") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    CHECK(listing(dir) == before);
  }
}

TEST_CASE("resuming (--resume) with another config or seed than the checkpoint is one clear error",
          "[tools][resume][errors]") {
  // The checkpoint records the config and seed of the interrupted run; continuing it under other
  // parameters would write a trajectory that matches neither (and a provenance that lies).
  TempDir work("resume-mismatch");
  const fs::path dir = work / "run";
  fs::create_directories(dir);
  const fs::path a = dir / "a.h5", b = dir / "b.h5", t = dir / "t.h5md";
  REQUIRE(run(init_program, stage_args({}, a), work.path()).status == 0);
  REQUIRE(run(equilibrate_program, stage_args(a, b), work.path()).status == 0);
  // A shorter run (duration 200 overrides 500; about 0.9 s on a quiet core: with 20 it sometimes
  // ended before the kill), killed soon after its first checkpoint.
  const auto args = cat(stage_args(b, t), sets({"produce.duration=200"}));
  {
    Process p(produce_program, args, work.path());
    REQUIRE(wait_for_file(p, checkpoint_of(t), 20.0));
    sleep_s(0.05);
    p.kill();
    REQUIRE_FALSE(p.wait().exited);
  }
  const fs::path partial = t.string() + ".partial";
  REQUIRE(fs::exists(partial));
  // A kill leaves the run's lock file (no longer locked) and, during a checkpoint write, its
  // temporary or writability probe; every later run removes such leftovers of dead writers, so
  // they are not part of the state to compare.
  for (const auto& name : listing(dir))
    if (name.find(".tmp-") != std::string::npos || name.find(".probe-") != std::string::npos || name == "t.h5md.lock")
      fs::remove(dir / name);
  const auto before = listing(dir);
  const auto ckpt_bytes = read_text(checkpoint_of(t));
  const auto partial_bytes = read_text(partial);
  const std::vector<std::vector<std::string>> changes{
      {"--seed", "54321"}, sets({"produce.duration=199"}), sets({"dynamics.friction=0.4"})};
  for (const auto& change : changes) {
    INFO("--resume with " << change[0] << " " << change[1]);
    // The state of the killed run, restored for each attempt.
    for (const auto& name : listing(dir))
      if (!before.count(name)) fs::remove(dir / name);
    write_text(checkpoint_of(t), ckpt_bytes);
    write_text(partial, partial_bytes);
    const Result r = run(produce_program, cat(cat(args, change), {"--resume"}), work.path());
    INFO(describe(r));
    check_one_error_line(r, "edbd-produce");
    CHECK_FALSE(fs::exists(t));
    CHECK(listing(dir) == before);
    CHECK(read_text(checkpoint_of(t)) == ckpt_bytes);
  }
}

TEST_CASE("edbd-produce in --stop-after segments gives the uninterrupted trajectory bitwise",
          "[tools][resume][produce][segments][slow]") {
  TempDir work("segments-produce");
  const fs::path b = work / "b.h5", ref_out = work / "ref.h5md", out = work / "seg.h5md";
  equilibrated_and_reference(work.path(), b, ref_out);
  // Three segments of a 500-long production: to 40, to 100 (resumed), then to the end (resumed).
  for (const char* stop : {"40", "100"}) {
    std::vector<std::string> args = stage_args(b, out);
    if (std::string(stop) == "100") args.push_back("--resume");
    args.insert(args.end(), {"--stop-after", stop});
    const Result r = run(produce_program, args, work.path());
    INFO("segment to " << stop << ": " << describe(r));
    REQUIRE(r.status == 0);
    CHECK(r.err.empty());
    CHECK_FALSE(fs::exists(out));  // not complete yet
    const edbd::io::StateFile c = edbd::io::read_state_file(checkpoint_of(out));
    CHECK(c.time - c.observables.at("start_time") <= std::stod(stop));
  }
  std::vector<std::string> args = stage_args(b, out);
  args.push_back("--resume");
  REQUIRE(run(produce_program, args, work.path()).status == 0);
  check_same_trajectory(ref_out, out);
  CHECK_FALSE(fs::exists(checkpoint_of(out)));
  CHECK_FALSE(fs::exists(out.string() + ".partial"));
  // A non-positive segment end is a usage error that writes nothing.
  std::vector<std::string> bad = stage_args(b, work / "bad.h5md");
  bad.insert(bad.end(), {"--stop-after", "0"});
  const Result r = run(produce_program, bad, work.path());
  CHECK(r.status == 2);
  check_one_error_line(r, "edbd-produce");
  CHECK_FALSE(fs::exists(work / "bad.h5md.partial"));
}

TEST_CASE("edbd-produce --restart continues its own checkpoint and replaces one of another config",
          "[tools][resume][produce][restart][slow]") {
  TempDir work("restart-produce");
  const fs::path b = work / "b.h5", ref_out = work / "ref.h5md", out = work / "t.h5md";
  equilibrated_and_reference(work.path(), b, ref_out);
  const auto with = [&](std::vector<std::string> args, std::initializer_list<std::string> extra) {
    args.insert(args.end(), extra);
    return args;
  };
  const std::vector<std::string> loud_restart = [&] {  // without -q: the log lines are checked
    std::vector<std::string> v = stage_args(b, out);
    v.erase(std::find(v.begin(), v.end(), "-q"));
    v.push_back("--restart");
    return v;
  }();
  // A first attempt that ended (wall-time limit) at production time 60, then a retry.
  REQUIRE(run(produce_program, with(stage_args(b, out), {"--stop-after", "60"}), work.path()).status == 0);
  REQUIRE(fs::exists(checkpoint_of(out)));
  Result r = run(produce_program, loud_restart, work.path());
  INFO(describe(r));
  REQUIRE(r.status == 0);
  CHECK(r.out.find(": continuing " + checkpoint_of(out).string() + " at time ") != std::string::npos);
  check_same_trajectory(ref_out, out);
  // A checkpoint left by an attempt under another config is not continued: the retry starts afresh.
  fs::remove(out);
  REQUIRE(run(produce_program, with(stage_args(b, out), {"--set", "dynamics.friction=0.4", "--stop-after", "40"}), work.path()).status == 0);
  REQUIRE(fs::exists(checkpoint_of(out)));
  r = run(produce_program, loud_restart, work.path());
  INFO(describe(r));
  REQUIRE(r.status == 0);
  CHECK(r.out.find("--restart: not continuing") != std::string::npos);
  CHECK(r.out.find(": continuing ") == std::string::npos);
  check_same_trajectory(ref_out, out);
  CHECK_FALSE(fs::exists(checkpoint_of(out)));
}

TEST_CASE("edbd-produce --restart with a good checkpoint but a damaged partial trajectory always makes progress",
          "[tools][resume][produce][restart]") {
  TempDir work("restart-damaged");
  const fs::path b = work / "b.h5", ref_out = work / "ref.h5md", out = work / "t.h5md";
  const fs::path partial = out.string() + ".partial";
  equilibrated_and_reference(work.path(), b, ref_out);
  const auto args = [&](std::initializer_list<std::string> extra) {
    std::vector<std::string> v = stage_args(b, out);
    v.erase(std::find(v.begin(), v.end(), "-q"));  // the log line says which way it continued
    v.insert(v.end(), extra);
    return v;
  };
  SECTION("frames after the checkpoint's are damaged: the checkpoint is continued") {
    REQUIRE(run(produce_program, args({"-q", "--stop-after", "60"}), work.path()).status == 0);
    const auto frames =
        static_cast<std::size_t>(edbd::io::read_state_file(checkpoint_of(out)).observables.at("frames_written"));
    {  // one more frame, written after the checkpoint, then damaged (a kill or a full disk mid-write)
      edbd::io::H5mdWriter w = edbd::io::H5mdWriter::reopen(partial, frames);
      const edbd::io::H5mdReader r(ref_out);
      const auto position = r.positions(frames), velocity = r.velocities(frames);
      const auto image = r.images(frames);
      const auto orientation = r.orientations(frames);
      edbd::io::H5mdFrame f;
      f.time = r.times()[frames], f.box_edge = r.box_edge(frames);
      f.position = position, f.image = image, f.velocity = velocity, f.orientation = orientation;
      f.extra_observables = {{"collision_virial", 0.0}, {"collisions", 0.0}};
      w.write_frame(f);
      w.close();
      std::fstream io(partial, std::ios::binary | std::ios::in | std::ios::out);
      io.seekp(static_cast<std::streamoff>(fs::file_size(partial) - 20000));
      for (int k = 0; k < 4096; ++k) io.put(static_cast<char>(k * 31));
    }
    const Result r = run(produce_program, args({"--restart"}), work.path());
    INFO(describe(r));
    REQUIRE(r.status == 0);
    CHECK(r.out.find("--restart: continuing " + checkpoint_of(out).string()) != std::string::npos);
    check_same_trajectory(ref_out, out);
  }
  SECTION("the partial trajectory is truncated: --resume is one error, --restart starts over from the input") {
    REQUIRE(run(produce_program, args({"-q", "--stop-after", "60"}), work.path()).status == 0);
    fs::resize_file(partial, fs::file_size(partial) / 2);
    const Result resume = run(produce_program, args({"-q", "--resume"}), work.path());
    check_one_error_line(resume, "edbd-produce");
    CHECK(resume.status == 1);
    CHECK(resume.err.find(partial.string()) != std::string::npos);
    for (int retry = 0; retry < 2; ++retry) {  // the same retry twice: no loop of failures
      const Result r = run(produce_program, args({"--restart"}), work.path());
      INFO(describe(r));
      REQUIRE(r.status == 0);
      CHECK(r.out.find("cannot be recovered") != std::string::npos);
      CHECK(r.out.find("starting over from the input") != std::string::npos);
      check_same_trajectory(ref_out, out);
      fs::remove(out);
      REQUIRE(run(produce_program, args({"-q", "--stop-after", "60"}), work.path()).status == 0);
      fs::resize_file(partial, fs::file_size(partial) / 2);
    }
  }
}
