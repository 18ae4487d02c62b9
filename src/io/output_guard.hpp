#pragma once
// Guards of a run's outputs, taken before anything is written:
// - OutputLock: an exclusive lock on one output for the whole run, so that a second run writing
//   the same output fails at once (naming the holder) instead of truncating the first one's files.
// - input_as_output: no output may be one of the run's inputs (same resolved path, or the same
//   file through a symbolic or hard link).
#include <filesystem>
#include <string>
#include <vector>

namespace edbd::io {

// The lock is "<output>.lock" beside the output, locked with an open-file-description lock
// (fcntl F_OFD_SETLK: released by the kernel when its holder ends, also after SIGKILL, and private
// to this object also within one process). It holds one line "pid <pid> on <host>, <program>,
// since <UTC time>" naming its holder. The destructor removes it while still holding it, so a
// waiting run never locks a removed file. On file systems without locks (ENOLCK), no lock is
// taken.
class OutputLock {
 public:
  // Throws IoError "<output>: in use by another run (pid ... on ..., edbd-produce, since ...): ..."
  // when another run holds the lock, or when the lock file cannot be created.
  OutputLock(const std::filesystem::path& output, const std::string& program);
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&&) = delete;
  ~OutputLock();

  const std::filesystem::path& path() const { return path_; }  // the lock file

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

// "<output>.lock".
std::filesystem::path lock_path(const std::filesystem::path& output);

// True if a and b name the same file: both exist and are the same file (device and inode, after
// following links), or their absolute, normalised paths with links resolved are equal.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

// A named file of a run: the option or role that names it ("--output", "analysis table") and path.
struct NamedFile {
  std::string role;
  std::filesystem::path path;
};

// "<role> <path> is the same file as <role> <path>" for the first output that is an input, or "".
std::string input_as_output(const std::vector<NamedFile>& outputs, const std::vector<NamedFile>& inputs);

}  // namespace edbd::io
