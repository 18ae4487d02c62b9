#pragma once
// Helpers of the tool-level tests: run the stage programs (posix_spawn, no shell) with stdout and
// stderr captured to files, fresh temporary directories, and bitwise comparisons of the outputs.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "io/h5md.hpp"
#include "io/state_file.hpp"

extern char** environ;

namespace tools_test {

namespace fs = std::filesystem;

inline const std::string init_program = EDBD_INIT_PROGRAM;
inline const std::string equilibrate_program = EDBD_EQUILIBRATE_PROGRAM;
inline const std::string produce_program = EDBD_PRODUCE_PROGRAM;
inline const std::string analyse_program = EDBD_ANALYSE_PROGRAM;
inline const std::string export_program = EDBD_EXPORT_PROGRAM;
inline const std::string theory_program = EDBD_THEORY_PROGRAM;

// A fresh directory under the system temporary directory, removed on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = fs::temp_directory_path() /
            ("edbd-tools-" + tag + "-" + std::to_string(::getpid()) + "-" +
             std::to_string(counter++) + "-" + std::to_string(now));
    fs::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

// File names in a directory (not recursive), sorted.
inline std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

inline std::string join(const std::set<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

struct Result {
  int status = -1;       // exit status when exited normally
  bool exited = false;   // exited normally (not killed by a signal)
  int signal = 0;        // the terminating signal otherwise
  std::string out, err;  // captured stdout and stderr
  double seconds = 0.0;  // wall time
};

// A running program with stdout/stderr redirected to files in `capture_dir`.
class Process {
 public:
  Process(const std::string& program, const std::vector<std::string>& args, const fs::path& capture_dir)
      : out_path_(capture_dir / ("stdout-" + std::to_string(serial()))),
        err_path_(capture_dir / ("stderr-" + std::to_string(serial()))) {
    std::vector<std::string> argv_s{program};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    start_ = std::chrono::steady_clock::now();
    const int rc = posix_spawn(&pid_, program.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("posix_spawn " + program + " failed: " + std::to_string(rc));
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process() {
    if (!waited_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
    cleanup();
  }

  pid_t pid() const { return pid_; }

  // True (and the result stored) if the process has already ended.
  bool poll() {
    if (waited_) return true;
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) finish(st);
    return waited_;
  }

  void kill(int sig = SIGKILL) {
    if (!waited_) ::kill(pid_, sig);
  }

  Result wait() {
    if (!waited_) {
      int st = 0;
      while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
      }
      finish(st);
    }
    return result_;
  }

 private:
  static int serial() {
    static std::atomic<int> n{0};
    return n++;
  }
  void finish(int st) {
    waited_ = true;
    result_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    result_.exited = WIFEXITED(st);
    result_.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    result_.signal = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
    result_.out = read_text(out_path_);
    result_.err = read_text(err_path_);
    cleanup();
  }
  void cleanup() {
    std::error_code ec;
    fs::remove(out_path_, ec);
    fs::remove(err_path_, ec);
  }

  fs::path out_path_, err_path_;
  pid_t pid_ = -1;
  bool waited_ = false;
  Result result_;
  std::chrono::steady_clock::time_point start_;
};

// Runs a program to completion. The capture files go to `capture_dir` (not the directory under
// test, so listings of the output directory are not disturbed).
inline Result run(const std::string& program, const std::vector<std::string>& args, const fs::path& capture_dir) {
  Process p(program, args, capture_dir);
  return p.wait();
}

inline std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// "--set k=v" pairs from "k=v" strings.
inline std::vector<std::string> sets(const std::vector<std::string>& assignments) {
  std::vector<std::string> args;
  for (const auto& a : assignments) args.insert(args.end(), {"--set", a});
  return args;
}

inline std::string describe(const Result& r) {
  std::ostringstream s;
  s << "exited " << r.exited << " status " << r.status << " signal " << r.signal << " (" << r.seconds
    << " s)\nstderr: " << r.err << "\nstdout (first 2000 chars): " << r.out.substr(0, 2000);
  return s.str();
}

// ---- bitwise comparisons

inline uint64_t bits(double x) { return std::bit_cast<uint64_t>(x); }

inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (bits(a[i]) != bits(b[i])) return false;
  return true;
}

inline bool same_bits(const std::vector<edbd::Vec3>& a, const std::vector<edbd::Vec3>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (bits(a[i][k]) != bits(b[i][k])) return false;
  return true;
}

inline bool same_bits(const std::vector<edbd::Quat>& a, const std::vector<edbd::Quat>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (bits(a[i].w()) != bits(b[i].w()) || bits(a[i].x()) != bits(b[i].x()) ||
        bits(a[i].y()) != bits(b[i].y()) || bits(a[i].z()) != bits(b[i].z()))
      return false;
  return true;
}

// Every particle array, the box, the time and all observables bit for bit; the provenance's
// program, version, config (unless same_config is false) and seed (not the creation time or
// command line).
inline void check_same_state(const fs::path& a_path, const fs::path& b_path, bool same_config = true) {
  INFO("state files " << a_path << " and " << b_path);
  const edbd::io::StateFile a = edbd::io::read_state_file(a_path);
  const edbd::io::StateFile b = edbd::io::read_state_file(b_path);
  REQUIRE(a.particles.size() == b.particles.size());
  CHECK(same_bits(a.particles.position, b.particles.position));
  CHECK(same_bits(a.particles.velocity, b.particles.velocity));
  CHECK(same_bits(a.particles.local_time, b.particles.local_time));
  CHECK(a.particles.image == b.particles.image);
  CHECK(same_bits(a.particles.radius, b.particles.radius));
  CHECK(same_bits(a.particles.mass, b.particles.mass));
  CHECK(same_bits(a.particles.inertia, b.particles.inertia));
  CHECK(same_bits(a.particles.spin, b.particles.spin));
  CHECK(same_bits(a.particles.orientation, b.particles.orientation));
  CHECK(bits(a.box_edge) == bits(b.box_edge));
  CHECK(bits(a.time) == bits(b.time));
  CHECK(a.engine.has_value() == b.engine.has_value());
  REQUIRE(a.observables.size() == b.observables.size());
  for (const auto& [name, value] : a.observables) {
    INFO("observable " << name);
    REQUIRE(b.observables.count(name) == 1);
    CHECK(bits(value) == bits(b.observables.at(name)));
  }
  REQUIRE(a.observable_arrays.size() == b.observable_arrays.size());
  for (const auto& [name, values] : a.observable_arrays) {
    INFO("observable array " << name);
    REQUIRE(b.observable_arrays.count(name) == 1);
    CHECK(same_bits(values, b.observable_arrays.at(name)));
  }
  CHECK(a.provenance.program == b.provenance.program);
  CHECK(a.provenance.version == b.provenance.version);
  if (same_config) CHECK(a.provenance.config_yaml == b.provenance.config_yaml);
  CHECK(a.provenance.seed == b.provenance.seed);
}

// Every frame's time, step, box, positions, images, velocities and orientations, the
// time-independent arrays and every observable series, bit for bit; provenance as above.
inline void check_same_trajectory(const fs::path& a_path, const fs::path& b_path, bool same_config = true) {
  INFO("trajectories " << a_path << " and " << b_path);
  const edbd::io::H5mdReader a(a_path);
  const edbd::io::H5mdReader b(b_path);
  REQUIRE(a.frames() == b.frames());
  REQUIRE(a.frames() > 0);
  REQUIRE(a.size() == b.size());
  CHECK(same_bits(a.times(), b.times()));
  CHECK(a.steps() == b.steps());
  CHECK(a.species() == b.species());
  CHECK(same_bits(a.radius(), b.radius()));
  CHECK(same_bits(a.mass(), b.mass()));
  std::size_t bad = 0;
  for (std::size_t f = 0; f < a.frames(); ++f) {
    const bool same = bits(a.box_edge(f)) == bits(b.box_edge(f)) && same_bits(a.positions(f), b.positions(f)) &&
                      a.images(f) == b.images(f) && same_bits(a.velocities(f), b.velocities(f)) &&
                      same_bits(a.orientations(f), b.orientations(f));
    if (!same) {
      if (bad == 0) UNSCOPED_INFO("first differing frame: " << f << " at t = " << a.times()[f]);
      ++bad;
    }
  }
  CHECK(bad == 0);
  const auto names = a.observable_names();
  CHECK(names == b.observable_names());
  CHECK(names.size() >= 3);
  for (const auto& name : names) {
    INFO("observable " << name);
    CHECK(same_bits(a.observable(name), b.observable(name)));
  }
  const auto pa = a.provenance(), pb = b.provenance();
  CHECK(pa.program == pb.program);
  CHECK(pa.version == pb.version);
  if (same_config) CHECK(pa.config_yaml == pb.config_yaml);
  CHECK(pa.seed == pb.seed);
}

// A program's stderr is exactly one line "edbd-<program>: error: ...".
inline void check_one_error_line(const Result& r, const std::string& program_name) {
  INFO(describe(r));
  CHECK(r.exited);
  CHECK(r.status != 0);
  REQUIRE_FALSE(r.err.empty());
  CHECK(r.err.rfind(program_name + ": error: ", 0) == 0);
  CHECK(r.err.back() == '\n');
  CHECK(r.err.find('\n') == r.err.size() - 1);
  CHECK(r.err.size() > program_name.size() + 12);  // a message after the prefix
}

}  // namespace tools_test
