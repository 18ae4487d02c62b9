// SIGTERM and SIGINT (issue 11, item 6): what a batch system sends before its wall-time kill. The
// run writes its checkpoint at the next safe point and exits with status 75 (one error line); the
// same command with --restart or --resume continues, bitwise equal to an uninterrupted run.
#include <algorithm>

#include "resume_fixture.hpp"

using namespace tools_test;

namespace {

constexpr int interrupted_status = 75;  // cli::interrupted_exit_status, the documented value

// No periodic checkpoint (interval 1e9 s): whatever checkpoint exists after a signal was written
// because of the signal.
std::vector<std::string> no_periodic_checkpoints(std::vector<std::string> args) {
  return cat(std::move(args), sets({"run.checkpoint_interval_s=1e9"}));
}

// Starts `program args`, waits until `started` exists plus `delay` seconds, sends `sig` and
// checks the documented reaction: exit status 75, one error line naming the signal and the
// checkpoint, no final output, and a readable checkpoint with the engine state. Returns the
// checkpoint's time.
double interrupt(const std::string& program, const std::vector<std::string>& args, const fs::path& started,
                 const fs::path& out, double delay, int sig, const fs::path& capture) {
  Process p(program, args, capture);
  REQUIRE(wait_for_file(p, started, 20.0));
  sleep_s(delay);
  REQUIRE_FALSE(p.poll());  // still running: the signal hits the run, not its end
  p.kill(sig);
  const Result r = p.wait();
  INFO(describe(r));
  REQUIRE(r.exited);
  CHECK(r.status == interrupted_status);
  check_one_error_line(r, fs::path(program).filename().string());
  CHECK(r.err.find(sig == SIGTERM ? "SIGTERM" : "SIGINT") != std::string::npos);
  CHECK(r.err.find(checkpoint_of(out).string()) != std::string::npos);
  CHECK(r.err.find("--resume") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
  REQUIRE(fs::exists(checkpoint_of(out)));
  const edbd::io::StateFile c = edbd::io::read_state_file(checkpoint_of(out));
  CHECK(c.engine.has_value());
  return c.time;
}

}  // namespace

TEST_CASE("SIGTERM and SIGINT stop edbd-produce with a checkpoint, --restart and --resume continue bitwise",
          "[tools][signals][produce]") {
  TempDir work("signals-produce");
  const fs::path b = work / "b.h5", ref_out = work / "ref.h5md", out = work / "t.h5md";
  // Every run with the same settings (also the wall-clock ones, which the provenance records).
  const auto args = [&](const fs::path& output) { return no_periodic_checkpoints(stage_args(b, output)); };
  REQUIRE(run(init_program, stage_args({}, work / "a.h5"), work.path()).status == 0);
  REQUIRE(run(equilibrate_program, stage_args(work / "a.h5", b), work.path()).status == 0);
  REQUIRE(run(produce_program, args(ref_out), work.path()).status == 0);
  const fs::path partial = out.string() + ".partial";
  // A SIGTERM some way into the run, then a retry (--restart) stopped by SIGINT, then --resume.
  const double t1 = interrupt(produce_program, args(out), partial, out, 0.3, SIGTERM, work.path());
  CHECK(fs::exists(partial));
  const double t2 = interrupt(produce_program, cat(args(out), {"--restart"}), partial, out, 0.3, SIGINT, work.path());
  CHECK(t2 > t1);  // the retry continued the checkpoint: progress
  const Result r = run(produce_program, cat(args(out), {"--resume"}), work.path());
  INFO(describe(r));
  REQUIRE(r.status == 0);
  check_same_trajectory(ref_out, out);
  CHECK(listing(work.path()).count("t.h5md.checkpoint.h5") == 0);
  CHECK_FALSE(fs::exists(partial));
}

TEST_CASE("SIGTERM stops edbd-equilibrate with a checkpoint, --resume gives the uninterrupted state bitwise",
          "[tools][signals][equilibrate]") {
  TempDir work("signals-equilibrate");
  const fs::path a = work / "a.h5", ref_out = work / "ref.h5", out = work / "b.h5";
  REQUIRE(run(init_program, stage_args({}, a), work.path()).status == 0);
  const auto args = [&](const fs::path& output) { return no_periodic_checkpoints(stage_args(a, output)); };
  const Result ref = run(equilibrate_program, args(ref_out), work.path());
  REQUIRE(ref.status == 0);
  // The equilibration writes nothing before its checkpoint or output: the signal goes a fixed
  // fraction of the uninterrupted run's wall time after the start.
  Process p(equilibrate_program, args(out), work.path());
  sleep_s(0.4 * ref.seconds);
  REQUIRE_FALSE(p.poll());
  p.kill(SIGTERM);
  const Result r = p.wait();
  INFO(describe(r));
  REQUIRE(r.exited);
  CHECK(r.status == interrupted_status);
  check_one_error_line(r, "edbd-equilibrate");
  CHECK(r.err.find("SIGTERM") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
  REQUIRE(fs::exists(checkpoint_of(out)));
  const Result resumed = run(equilibrate_program, cat(args(out), {"--resume"}), work.path());
  INFO(describe(resumed));
  REQUIRE(resumed.status == 0);
  check_same_state(ref_out, out);
  CHECK_FALSE(fs::exists(checkpoint_of(out)));
}

TEST_CASE("--help of the checkpointing programs documents the exit status of an interrupted run",
          "[tools][signals]") {
  TempDir work("signals-help");
  for (const std::string& program : {produce_program, equilibrate_program}) {
    const Result r = run(program, {"--help"}, work.path());
    INFO(describe(r));
    CHECK(r.status == 0);
    CHECK(r.out.find("75 stopped by SIGTERM or SIGINT") != std::string::npos);
  }
}
