#pragma once
// Progress reporting for long runs: one plain line per wall-clock interval (no carriage returns,
// no terminal control: the output ends up in cluster logs), e.g.
//
//   produce: wall 0:01:30, t = 123.4 / 1000 (12.3%), 1.23e+06 events/s, ETA 0:10:42
//
// events/s is the rate over the last interval; the ETA extrapolates the simulated-time rate since
// the start (or since begin()). The wall clock is injectable for tests.
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>

namespace edbd::cli {

// Seconds on a monotonic clock (std::chrono::steady_clock by default).
using WallClock = std::function<double()>;
double steady_seconds();

// Wall-clock durations as H:MM:SS ("0:01:30", "27:46:40"); "?" for non-finite or negative.
std::string format_duration(double seconds);

class Progress {
 public:
  // total_sim_time: the simulated time at which the run ends (absolute, as passed to update()).
  // interval_wall_s: seconds between lines (> 0; infinity = only finish() prints).
  Progress(std::string label, double total_sim_time, double interval_wall_s, std::ostream& out,
           WallClock clock = {});

  // Sets the baseline (start of the ETA and first rate interval) to the current wall time and the
  // given simulated time and event count, e.g. for a resumed run that starts at t > 0.
  void begin(double sim_time, uint64_t events);

  // Call often (cheap: one clock read). Prints one line when at least interval_wall_s have passed
  // since the last line (or the start) and returns true if it did. events is cumulative.
  bool update(double sim_time, uint64_t events);

  // Prints the final line: total wall time, simulated time, events and the mean event rate.
  void finish(double sim_time, uint64_t events);

  // The line update() would print now (for tests and custom reporting); does not change state.
  std::string line(double sim_time, uint64_t events) const;

  uint64_t lines_printed() const { return lines_; }

 private:
  std::string label_;
  double total_;
  double interval_;
  std::ostream* out_;
  WallClock clock_;
  double start_wall_ = 0.0, start_sim_ = 0.0;
  uint64_t start_events_ = 0;
  double last_wall_ = 0.0;
  uint64_t last_events_ = 0;
  uint64_t lines_ = 0;
  bool finished_ = false;
};

}  // namespace edbd::cli
