#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <string>

namespace edbd::io {

namespace {

std::filesystem::path directory_of(const std::filesystem::path& p) {
  const std::filesystem::path dir = p.parent_path();
  return dir.empty() ? std::filesystem::path(".") : dir;
}

std::filesystem::path sibling(const std::filesystem::path& p, const std::string& suffix) {
  return directory_of(p) / (p.filename().string() + suffix);
}

}  // namespace

void check_output_writable(const std::filesystem::path& final_path) {
  const std::string name = final_path.string();
  if (final_path.empty() || final_path.filename().empty())
    throw IoError("'" + name + "': not a file name");
  const std::filesystem::path dir = directory_of(final_path);
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec))
    throw IoError(name + ": cannot write: directory " + dir.string() + " does not exist");
  if (!std::filesystem::is_directory(dir, ec))
    throw IoError(name + ": cannot write: " + dir.string() + " is not a directory");
  if (std::filesystem::is_directory(final_path, ec))
    throw IoError(name + ": cannot write: a directory of that name exists");
  remove_stale_temporaries(final_path);
  const std::filesystem::path probe = sibling(final_path, ".probe-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    if (err != EEXIST)
      throw IoError(name + ": cannot write in directory " + dir.string() + describe_os_error(err, final_path));
  } else {
    ::close(fd);
  }
  std::filesystem::remove(probe, ec);
}

void remove_stale_temporaries(const std::filesystem::path& final_path) {
  const std::string base = final_path.filename().string();
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(directory_of(final_path), ec)) {
    const std::string name = entry.path().filename().string();
    for (const std::string suffix : {".tmp-", ".probe-"}) {  // temporaries and writability probes
      const std::string prefix = base + suffix;
      if (name.rfind(prefix, 0) != 0) continue;
      const std::string pid_text = name.substr(prefix.size());
      if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
      const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
      if (pid == ::getpid() || (::kill(pid, 0) != 0 && errno == ESRCH))
        std::filesystem::remove(entry.path(), ec);  // its writer is dead (killed mid-write)
    }
  }
}

AtomicOutputFile::AtomicOutputFile(std::filesystem::path final_path) : final_(std::move(final_path)) {
  check_output_writable(final_);
  temporary_ = sibling(final_, ".tmp-" + std::to_string(::getpid()));
  std::error_code ec;
  std::filesystem::remove(temporary_, ec);  // a stale one from a dead process with our pid
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
  }
}

void AtomicOutputFile::commit() {
  sync();
  rename_into_place();
}

void AtomicOutputFile::sync() const {
  if (committed_) throw IoError(final_.string() + ": already committed");
  const int fd = ::open(temporary_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(final_.string() + ": nothing was written (temporary " + temporary_.string() + " missing)");
  const bool synced = ::fsync(fd) == 0;
  const int sync_err = errno;
  ::close(fd);
  if (!synced) throw IoError(final_.string() + ": cannot sync to disk" + describe_os_error(sync_err, final_));
}

void AtomicOutputFile::rename_into_place() {
  if (committed_) throw IoError(final_.string() + ": already committed");
  if (::rename(temporary_.c_str(), final_.c_str()) != 0)
    throw IoError(final_.string() + ": cannot rename the temporary into place" + describe_os_error(errno, final_));
  committed_ = true;
  const int dfd = ::open(directory_of(final_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);  // make the rename durable; failure here cannot damage anything
    ::close(dfd);
  }
}

void write_text_file(const std::filesystem::path& path, const std::string& text, const std::string& display_name) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(display_name + ": cannot create" + describe_os_error(errno, path));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      throw IoError(display_name + ": cannot write" + describe_os_error(err, path));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw IoError(display_name + ": cannot write" + describe_os_error(errno, path));
}

}  // namespace edbd::io
