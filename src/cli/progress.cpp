#include "cli/progress.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace edbd::cli {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto total = static_cast<unsigned long long>(std::llround(seconds));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%llu:%02llu:%02llu", total / 3600, (total / 60) % 60, total % 60);
  return buf;
}

namespace {
std::string g(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}
}  // namespace

Progress::Progress(std::string label, double total_sim_time, double interval_wall_s,
                   std::ostream& out, WallClock clock)
    : label_(std::move(label)),
      total_(total_sim_time),
      interval_(interval_wall_s),
      out_(&out),
      clock_(clock ? std::move(clock) : WallClock(steady_seconds)) {
  if (!(interval_wall_s > 0))
    throw std::invalid_argument("progress interval must be positive, got " + g(interval_wall_s, 6));
  begin(0.0, 0);
}

void Progress::begin(double sim_time, uint64_t events) {
  start_wall_ = last_wall_ = clock_();
  start_sim_ = sim_time;
  start_events_ = last_events_ = events;
}

std::string Progress::line(double sim_time, uint64_t events) const {
  const double now = clock_();
  const double elapsed = now - start_wall_;
  std::string s = label_ + ": wall " + format_duration(elapsed) + ", t = " + g(sim_time, 6) +
                  " / " + g(total_, 6);
  if (total_ > 0 && std::isfinite(total_))
    s += " (" + g(std::floor(1000.0 * sim_time / total_) / 10.0, 4) + "%)";
  const double dt_wall = now - last_wall_;
  if (dt_wall > 0 && events >= last_events_)
    s += ", " + g(static_cast<double>(events - last_events_) / dt_wall, 3) + " events/s";
  else
    s += ", ? events/s";
  const double done = sim_time - start_sim_;
  const double remaining = total_ - sim_time;
  std::string eta = "?";
  if (remaining <= 0)
    eta = format_duration(0);
  else if (done > 0 && elapsed > 0)
    eta = format_duration(elapsed * remaining / done);
  s += ", ETA " + eta;
  return s;
}

bool Progress::update(double sim_time, uint64_t events) {
  if (finished_) return false;
  const double now = clock_();
  if (!(now - last_wall_ >= interval_)) return false;
  *out_ << line(sim_time, events) << '\n' << std::flush;
  last_wall_ = now;
  last_events_ = events;
  ++lines_;
  return true;
}

void Progress::finish(double sim_time, uint64_t events) {
  if (finished_) return;
  finished_ = true;
  const double elapsed = clock_() - start_wall_;
  const uint64_t n = events >= start_events_ ? events - start_events_ : 0;
  std::string s = label_ + ": done, wall " + format_duration(elapsed) + ", t = " + g(sim_time, 6) +
                  " / " + g(total_, 6) + ", " + std::to_string(n) + " events";
  if (elapsed > 0) s += ", " + g(static_cast<double>(n) / elapsed, 3) + " events/s";
  *out_ << s << '\n' << std::flush;
  ++lines_;
}

}  // namespace edbd::cli
