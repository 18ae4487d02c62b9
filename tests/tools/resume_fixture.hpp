#pragma once
// The small run of the kill/resume and signal tests, its stage arguments and waiting helpers.
#include "tool_runner.hpp"

namespace tools_test {

// A small Brownian rough system (Coulomb friction mu = 0.5) with frequent checkpoints. The
// equilibration uses the production dynamics (Brownian, Coulomb) and loose criteria, checked
// every 400 time units, so that it lasts at least 400 (about 1.5 s on an idle core: with checks
// every 150 the faster engine met them in 0.4-0.6 s, too short to be killed in the middle).
inline const std::vector<std::string> kill_config = sets({
    "system.n_particles=256",
    "system.packing_fraction=0.3",
    "dynamics.rule=coulomb",
    "dynamics.friction=0.5",
    "run.checkpoint_interval_s=0.05",
    "equilibrate.dynamics=production",
    "equilibrate.check_interval=400",
    "equilibrate.min_msd_sigma2=0.2",
    "equilibrate.fs_threshold=0.3",
    "equilibrate.q6_max=0.15",
    "produce.duration=500",
});

inline std::vector<std::string> stage_args(const fs::path& in, const fs::path& out) {
  std::vector<std::string> a = kill_config;
  a.insert(a.end(), {"--seed", "12345", "-q"});
  if (!in.empty()) a.insert(a.end(), {"--input", in.string()});
  a.insert(a.end(), {"--output", out.string()});
  return a;
}

inline fs::path checkpoint_of(const fs::path& out) { return fs::path(out.string() + ".checkpoint.h5"); }

// Waits until `p` exists or the process ends; false on timeout or end.
inline bool wait_for_file(Process& proc, const fs::path& p, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    if (fs::exists(p)) return true;
    if (proc.poll()) return fs::exists(p);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

inline void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

// Init and equilibrate into `equilibrated` (work/a.h5 on the way), then an uninterrupted
// production into `reference`.
inline void equilibrated_and_reference(const fs::path& work, const fs::path& equilibrated, const fs::path& reference) {
  REQUIRE(run(init_program, stage_args({}, work / "a.h5"), work).status == 0);
  REQUIRE(run(equilibrate_program, stage_args(work / "a.h5", equilibrated), work).status == 0);
  REQUIRE(run(produce_program, stage_args(equilibrated, reference), work).status == 0);
}

}  // namespace tools_test
