#pragma once
// The edbd state file (HDF5, schema "edbd-state", version 1): a configuration, optionally the
// complete engine state of a checkpoint (bitwise resume), provenance and observables.
//
// Layout (N particles; all doubles IEEE binary64, stored bit for bit):
//   /                      attrs: format = "edbd-state" (string), schema_version = 1 (int32),
//                                 box_edge (double), time (double), n_particles (uint64)
//   /particles/position    [N][3] double     /particles/velocity [N][3] double
//   /particles/local_time  [N] double        /particles/image    [N][3] int32
//   /particles/radius      [N] double > 0    /particles/mass     [N] double > 0
//   /particles/inertia     [N] double > 0    /particles/spin     [N][3] double
//   /particles/orientation [N][4] double, quaternion components (w, x, y, z)
//   /provenance            attrs program, version, command_line, created_utc (strings), seed
//                          (uint64); dataset config_yaml (scalar string)
//   /observables/<name>    scalar double (key-value) or [k] double (small arrays)
//   /engine                (checkpoints only) attrs box_edge, time, horizon, skin,
//                          orientation_reference (double), next_redraw_index (uint64)
//   /engine/particles/...  the lazy ParticleState, same datasets as /particles
//   /engine/list_centre [N][3] double, neighbour_count [N] uint32, neighbour_ids [M] uint32
//                          (M = sum of counts), event_time [N] double, event_partner [N] uint32,
//                          partner_count [N] uint32, collision_count [N] uint32,
//                          last_collision [N or 0] double, spin_epoch [N or 0] uint64
//   /engine/counters       attrs collisions, list_rebuilds, stale_events, elastic_tc_collisions,
//                          translational_redraws, predictions, pair_checks (uint64), virial,
//                          energy_change (double)
// Strings are variable-length UTF-8. Observable names must not contain '/'. Arrays are chunked with
// HDF5's Fletcher-32 checksum.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "core/simulation.hpp"
#include "io/hdf5.hpp"
#include "io/provenance.hpp"

namespace edbd::io {

inline constexpr const char* state_format = "edbd-state";
inline constexpr int32_t state_schema_version = 1;

struct StateFile {
  ParticleState particles;
  double box_edge = 0.0;
  double time = 0.0;
  Provenance provenance;
  std::optional<EngineState> engine;
  std::map<std::string, double> observables;
  std::map<std::string, std::vector<double>> observable_arrays;
};

// Writes atomically (AtomicOutputFile): on any error an existing file at `path` is untouched and
// no temporary is left. Invalid input (inconsistent arrays, non-finite values, non-positive radius,
// mass or inertia) is rejected with an IoError before anything is written.
void write_state_file(const std::filesystem::path& path, const ParticleState& particles, double box_edge,
                      double time, const Provenance& provenance, const EngineState* engine = nullptr,
                      const std::map<std::string, double>& observables = {},
                      const std::map<std::string, std::vector<double>>& observable_arrays = {});
void write_state_file(const std::filesystem::path& path, const StateFile& state);

// Reads and validates (HDF5, format, schema version, every dataset's presence, shape, length N,
// checksums, finiteness, radius/mass/inertia > 0, positions not far outside the box, unit
// quaternions); any problem is an IoError naming file and object.
StateFile read_state_file(const std::filesystem::path& path);

// Building blocks, also used by other file types.
void write_particles(const H5File& file, const std::string& group, const ParticleState& particles);
ParticleState read_particles(const H5File& file, const std::string& group);
void write_engine_state(const H5File& file, const std::string& group, const EngineState& engine);
EngineState read_engine_state(const H5File& file, const std::string& group);

}  // namespace edbd::io
