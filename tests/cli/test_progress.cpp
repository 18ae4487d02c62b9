// Tests of the progress reporter with a fake wall clock.
#include <catch2/catch.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/progress.hpp"

using namespace edbd::cli;

namespace {
std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  std::string line;
  while (std::getline(in, line)) v.push_back(line);
  return v;
}
}  // namespace

TEST_CASE("cli: format_duration", "[cli]") {
  CHECK(format_duration(0) == "0:00:00");
  CHECK(format_duration(59.4) == "0:00:59");
  CHECK(format_duration(90) == "0:01:30");
  CHECK(format_duration(3661) == "1:01:01");
  CHECK(format_duration(100000) == "27:46:40");
  CHECK(format_duration(-1) == "?");
  CHECK(format_duration(1.0 / 0.0) == "?");
}

TEST_CASE("cli: progress prints one plain line per wall-clock interval", "[cli]") {
  double now = 1000.0;
  std::ostringstream out;
  Progress p("produce", 1000.0, 30.0, out, [&] { return now; });
  now += 10;
  CHECK_FALSE(p.update(10.0, 100));
  now += 19.5;
  CHECK_FALSE(p.update(20.0, 200));
  CHECK(out.str().empty());
  now += 0.5;  // 30 s after the start
  CHECK(p.update(30.0, 300));
  now += 29;
  CHECK_FALSE(p.update(59.0, 400));
  now += 1;  // 30 s after the last line
  CHECK(p.update(60.0, 500));
  now += 100;  // a long stall gives one line, not a burst
  CHECK(p.update(70.0, 600));
  CHECK_FALSE(p.update(70.0, 600));
  CHECK(p.lines_printed() == 3);
  const std::string s = out.str();
  CHECK(s.find('\r') == std::string::npos);
  CHECK(s.find('\x1b') == std::string::npos);
  REQUIRE(lines_of(s).size() == 3);
  CHECK(s.back() == '\n');
}

TEST_CASE("cli: progress line gives wall time, simulated time, events/s and ETA", "[cli]") {
  double now = 0.0;
  std::ostringstream out;
  Progress p("produce", 1000.0, 30.0, out, [&] { return now; });
  now = 90.0;
  REQUIRE(p.update(250.0, 9000000));
  // 9e6 events in 90 s; 250 of 1000 in 90 s leaves 750 -> 270 s.
  CHECK(out.str() == "produce: wall 0:01:30, t = 250 / 1000 (25%), 1e+05 events/s, ETA 0:04:30\n");
  now = 120.0;
  out.str("");
  REQUIRE(p.update(400.0, 12000000));
  // rate over the last interval: 3e6 events in 30 s; ETA from the mean rate: 120 * 600 / 400.
  CHECK(out.str() == "produce: wall 0:02:00, t = 400 / 1000 (40%), 1e+05 events/s, ETA 0:03:00\n");
  now = 150.0;
  out.str("");
  REQUIRE(p.update(400.0, 12500000));  // no simulated progress in this interval
  CHECK(out.str() ==
        "produce: wall 0:02:30, t = 400 / 1000 (40%), 1.67e+04 events/s, ETA 0:03:45\n");
  now = 300.0;
  out.str("");
  p.finish(1000.0, 30000000);
  CHECK(out.str() ==
        "produce: done, wall 0:05:00, t = 1000 / 1000, 30000000 events, 1e+05 events/s\n");
  p.finish(1000.0, 30000000);  // only once
  CHECK(lines_of(out.str()).size() == 1);
  CHECK_FALSE(p.update(1000.0, 30000000));
}

TEST_CASE("cli: progress of a resumed run measures from begin()", "[cli]") {
  double now = 50.0;
  std::ostringstream out;
  Progress p("equilibrate", 1000.0, 60.0, out, [&] { return now; });
  now = 70.0;
  p.begin(500.0, 1000000);  // resumed at t = 500
  now = 130.0;
  REQUIRE(p.update(600.0, 4000000));
  // 100 of the remaining 500 in 60 s -> 400 left, 240 s; 3e6 events in 60 s.
  CHECK(out.str() ==
        "equilibrate: wall 0:01:00, t = 600 / 1000 (60%), 5e+04 events/s, ETA 0:04:00\n");
  // Before any simulated progress the ETA is unknown.
  Progress q("init", 10.0, 1.0, out, [&] { return now; });
  CHECK(q.line(0.0, 0) == "init: wall 0:00:00, t = 0 / 10 (0%), ? events/s, ETA ?");
  CHECK_THROWS_AS(Progress("x", 1.0, 0.0, out, [&] { return now; }), std::invalid_argument);
}
