#include "io/output_guard.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include "io/hdf5.hpp"
#include "io/provenance.hpp"

namespace edbd::io {

namespace {

bool lock_exclusively(int fd, int& error) {
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  lock.l_start = 0;
  lock.l_len = 0;  // the whole file
  if (::fcntl(fd, F_OFD_SETLK, &lock) == 0) return true;
  error = errno;
  return false;
}

// The holder's line of a lock file (it writes it right after locking: wait a little for it).
std::string holder_of(const std::filesystem::path& path) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) break;
    char buf[512];
    const ssize_t n = ::read(fd, buf, sizeof buf - 1);
    ::close(fd);
    if (n > 0) {
      std::string s(buf, static_cast<std::size_t>(n));
      while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
      return s;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return "holder unknown";
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown host";
  return buf;
}

bool same_inode(int fd, const std::filesystem::path& path) {
  struct stat a {}, b {};
  return ::fstat(fd, &a) == 0 && ::stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

}  // namespace

std::filesystem::path lock_path(const std::filesystem::path& output) {
  return std::filesystem::path(output.string() + ".lock");
}

OutputLock::OutputLock(const std::filesystem::path& output, const std::string& program)
    : path_(lock_path(output)) {
  const std::string name = output.string();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw IoError(name + ": cannot create the lock file " + path_.string() + describe_os_error(errno, path_));
    int error = 0;
    if (!lock_exclusively(fd, error)) {
      ::close(fd);
      if (error == ENOLCK || error == EINVAL || error == ENOSYS) return;  // no locks on this file system
      if (error != EAGAIN && error != EACCES)
        throw IoError(name + ": cannot lock " + path_.string() + ": " + std::strerror(error));
      throw IoError(name + ": in use by another run (" + holder_of(path_) + "; lock file " + path_.string() +
                    "): wait for it to end or stop it, or choose another --output");
    }
    if (!same_inode(fd, path_)) {  // removed by its previous holder after we opened it: again
      ::close(fd);
      continue;
    }
    const std::string line = "pid " + std::to_string(::getpid()) + " on " + host_name() + ", " + program +
                             ", since " + utc_now_iso8601() + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
      const int err = errno;
      ::unlink(path_.c_str());
      ::close(fd);
      throw IoError(name + ": cannot write the lock file " + path_.string() + describe_os_error(err, path_));
    }
    fd_ = fd;
    return;
  }
  throw IoError(name + ": cannot lock " + path_.string() + " (it keeps being replaced)");
}

OutputLock::OutputLock(OutputLock&& other) noexcept : path_(std::move(other.path_)), fd_(other.fd_) {
  other.fd_ = -1;
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still holding the lock (see the class comment)
  ::close(fd_);
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  if (std::filesystem::equivalent(a, b, ec)) return true;
  std::error_code ea, eb;
  const auto ca = std::filesystem::weakly_canonical(std::filesystem::absolute(a, ea), ea);
  const auto cb = std::filesystem::weakly_canonical(std::filesystem::absolute(b, eb), eb);
  return !ea && !eb && ca == cb;
}

std::string input_as_output(const std::vector<NamedFile>& outputs, const std::vector<NamedFile>& inputs) {
  for (const NamedFile& out : outputs)
    for (const NamedFile& in : inputs)
      if (same_file(out.path, in.path))
        return out.role + " " + out.path.string() + " is the same file as " + in.role + " " + in.path.string();
  return {};
}

}  // namespace edbd::io
