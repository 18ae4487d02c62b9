#pragma once
// H5MD 1.1 trajectories, readable by MDAnalysis 2.4's H5MDReader.
//
// Layout (F frames, N particles; every time-dependent element is a group with value [F]...,
// step [F] int64 and time [F] double, all chunked and extendible along F):
//   /                                 attrs format = "edbd-trajectory", schema_version = 1 (int32)
//   /h5md                             attr version = int32 [1, 1]
//   /h5md/author                      attr name (string)
//   /h5md/creator                     attrs name (program), version (edbd::version)
//   /particles/trajectory/box         attrs dimension = 3 (int32), boundary = ["periodic"] * 3
//   /particles/trajectory/box/edges   value [F][3][3] double (diag(L, L, L))
//   /particles/trajectory/position    value [F][N][3] double, folded into [0, L)^3
//   /particles/trajectory/image       value [F][N][3] int32 (unwrapped = position + image * L)
//   /particles/trajectory/velocity    value [F][N][3] double
//   /particles/trajectory/orientation value [F][N][4] double, quaternion (w, x, y, z)
//   /particles/trajectory/species     [N] int32   (time-independent)
//   /particles/trajectory/radius      [N] double  (time-independent)
//   /particles/trajectory/mass        [N] double  (time-independent)
//   /observables/translational_kinetic_energy  value [F] double, per particle
//   /observables/rotational_kinetic_energy     value [F] double, per particle
//   /observables/compressibility_factor        value [F] double, Z = beta P / rho
//   /observables/<extra>              value [F] double, caller-defined (H5mdSetup)
//   /provenance                       as in the state file (see provenance.hpp)
// 'unit' attributes (variable-length strings) are written only for the units the caller names
// in H5mdUnits; edbd works in reduced units, which MDAnalysis does not know, so by default there
// are none and MDAnalysis must be told convert_units=False.
// The file is flushed after every frame: a killed run leaves a readable file with every frame
// completed before the kill.
// Every array carries HDF5's Fletcher-32 checksum (damaged bytes are a read error naming the
// dataset); readers also reject values no run writes (see H5mdReader and implausible_observable).
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/vec.hpp"
#include "io/hdf5.hpp"
#include "io/provenance.hpp"

namespace edbd::io {

inline constexpr const char* trajectory_format = "edbd-trajectory";
inline constexpr int32_t trajectory_schema_version = 1;

struct H5mdUnits {  // empty = no 'unit' attribute
  std::string length, time, velocity, energy;
};

struct H5mdSetup {
  std::vector<int32_t> species;  // N entries
  std::vector<double> radius;    // N entries
  std::vector<double> mass;      // N entries
  Provenance provenance;
  std::string author = "edbd";
  H5mdUnits units;
  std::vector<std::string> extra_observables;  // further scalar time series under /observables
};

struct H5mdFrame {
  int64_t step = 0;  // e.g. the frame index or the collision count
  double time = 0.0;
  double box_edge = 0.0;
  std::span<const Vec3> position;  // folded into the box
  std::span<const std::array<int32_t, 3>> image;
  std::span<const Vec3> velocity;
  std::span<const Quat> orientation;
  double translational_kinetic_energy = 0.0;  // per particle
  double rotational_kinetic_energy = 0.0;     // per particle
  double compressibility_factor = 0.0;
  std::map<std::string, double> extra_observables;  // exactly the names of H5mdSetup::extra_observables
};

class H5mdWriter {
 public:
  // Creates (truncates) `path`. The caller chooses the path (e.g. an AtomicOutputFile temporary).
  H5mdWriter(const std::filesystem::path& path, const H5mdSetup& setup, std::string display_name = {});
  // Reopens a trajectory written by H5mdWriter, keeps its first `keep_frames` frames (it must
  // have at least that many complete ones) and appends after them.
  static H5mdWriter reopen(const std::filesystem::path& path, std::size_t keep_frames,
                           std::string display_name = {});
  // check_h5md_frames (below).
  static void check_continuable(const std::filesystem::path& path, std::size_t frames);
  H5mdWriter(H5mdWriter&&) noexcept;
  H5mdWriter& operator=(H5mdWriter&&) noexcept;
  ~H5mdWriter();  // closes silently; use close() to see errors

  // Appends one frame to every element and flushes the file.
  void write_frame(const H5mdFrame& frame);
  std::size_t frames() const;
  std::size_t size() const;  // N
  void close();

 private:
  struct Impl;
  explicit H5mdWriter(std::unique_ptr<Impl> impl);
  static std::unique_ptr<Impl> open_existing(H5File file, std::size_t keep_frames);
  std::unique_ptr<Impl> impl_;
};

// What is impossible in an observable's series, or "". NaN has a meaning in two places only: the
// kinetic energies of overdamped dynamics (NaN in every frame: no velocities) and the
// compressibility factor of the first frame (no time span yet); every other value is finite, and
// kinetic energies and collision counts are >= 0. H5mdReader::observable rejects the rest.
std::string implausible_observable(const std::string& name, const std::vector<double>& values);

// Number of complete frames of an H5MD file written by H5mdWriter (the minimum over elements).
std::size_t h5md_frame_count(const std::filesystem::path& path);

// Throws IoError (naming the file and the dataset) unless the H5MD file written by H5mdWriter can
// be continued after its first `frames` frames: it opens, every element has that many frames, and
// the last of them (value, step and time of every element) reads back. Frames after them may be
// damaged (a write that failed on a full disk, a killed run): H5mdWriter::reopen drops them.
void check_h5md_frames(const std::filesystem::path& path, std::size_t frames);

// Writes a new trajectory `to` (truncating) holding the first `frames` frames of `from`, bit for
// bit, with its particles, observables and provenance; reads nothing of `from` after them. The
// recovery of a partial trajectory damaged after its last checkpoint.
void copy_h5md_frames(const std::filesystem::path& from, const std::filesystem::path& to, std::size_t frames);

class H5mdReader {
 public:
  explicit H5mdReader(const std::filesystem::path& path);
  // Only the first `max_frames` frames (those of a checkpoint): nothing after them is read, so
  // they may be damaged.
  H5mdReader(const std::filesystem::path& path, std::size_t max_frames);
  H5mdReader(H5mdReader&&) noexcept;
  H5mdReader& operator=(H5mdReader&&) noexcept;
  ~H5mdReader();

  std::size_t frames() const;  // complete frames (every element has them)
  std::size_t size() const;    // N
  const std::vector<double>& times() const;
  const std::vector<int64_t>& steps() const;
  double box_edge(std::size_t frame) const;
  // Frames are checked as they are read: non-finite values, positions far outside the box and
  // orientations that are not unit quaternions are an IoError naming dataset, frame and particle.
  std::vector<Vec3> positions(std::size_t frame) const;  // folded
  std::vector<std::array<int32_t, 3>> images(std::size_t frame) const;
  std::vector<Vec3> unwrapped_positions(std::size_t frame) const;  // position + image * L
  std::vector<Vec3> velocities(std::size_t frame) const;
  std::vector<Quat> orientations(std::size_t frame) const;
  const std::vector<int32_t>& species() const;
  const std::vector<double>& radius() const;
  const std::vector<double>& mass() const;
  std::vector<std::string> observable_names() const;
  // First frames() values; an implausible series (implausible_observable) is an IoError.
  std::vector<double> observable(const std::string& name) const;
  Provenance provenance() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace edbd::io
