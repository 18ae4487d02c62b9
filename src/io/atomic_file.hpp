#pragma once
// Atomic output: everything is written to "<final>.tmp-<pid>" in the same directory and renamed
// over the final name only on commit (after fsync), so an existing output is never damaged by a
// failed or killed run, and a reader never sees a half-written file under the final name.
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "io/hdf5.hpp"

namespace edbd::io {

// Throws IoError (one line) unless a file can be created next to `final_path`: the directory
// exists, is a directory and is writable (checked by creating and removing a probe file), and
// `final_path` is not itself a directory. Cheap; call it at program start before any work.
void check_output_writable(const std::filesystem::path& final_path);

// Removes "<final>.tmp-<pid>" and "<final>.probe-<pid>" files left by writers that died
// (killed mid-write); check_output_writable does this before probing.
void remove_stale_temporaries(const std::filesystem::path& final_path);

class AtomicOutputFile {
 public:
  // Runs check_output_writable(final_path); creates nothing else.
  explicit AtomicOutputFile(std::filesystem::path final_path);
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;
  // Removes the temporary unless committed.
  ~AtomicOutputFile();

  const std::filesystem::path& final_path() const { return final_; }
  std::filesystem::path temporary() const { return temporary_; }
  bool committed() const { return committed_; }
  // fsync of the temporary, rename over the final name, fsync of the directory. The temporary
  // must exist and be closed by the writer.
  void commit();
  // The two halves of commit(), for a set of files committed together (write_all_atomically).
  void sync() const;
  void rename_into_place();

 private:
  std::filesystem::path final_;
  std::filesystem::path temporary_;
  bool committed_ = false;
};

// Runs write(temporary_path) and commits; on any exception the temporary is removed and the
// final file is left as it was.
template <class Write>
void write_atomically(const std::filesystem::path& final_path, Write&& write) {
  AtomicOutputFile out(final_path);
  std::forward<Write>(write)(out.temporary());
  out.commit();
}

// Several outputs written all or none: write(i, temporary) for each final path in order, then every
// temporary synced, and only then renamed into place. A failure before the renames (a full disk)
// removes every temporary and leaves every final file as it was.
template <class Write>
void write_all_atomically(const std::vector<std::filesystem::path>& final_paths, Write&& write) {
  std::vector<std::unique_ptr<AtomicOutputFile>> outs;
  for (const auto& p : final_paths) outs.push_back(std::make_unique<AtomicOutputFile>(p));
  for (std::size_t i = 0; i < outs.size(); ++i) write(i, outs[i]->temporary());
  for (const auto& o : outs) o->sync();
  for (const auto& o : outs) o->rename_into_place();
}

// Writes `text` to `path` (creating or truncating it) with write(2) and close(2); a failure is an
// IoError naming `display_name` and the system's reason (describe_os_error: a full disk says so).
void write_text_file(const std::filesystem::path& path, const std::string& text, const std::string& display_name);

}  // namespace edbd::io
