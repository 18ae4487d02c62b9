#pragma once
// Provenance recorded in every edbd output file: enough to regenerate the file from itself.
#include <cstdint>
#include <string>

#include "io/hdf5.hpp"

namespace edbd::io {

struct Provenance {
  std::string program;       // e.g. "edbd-produce"
  std::string version;       // edbd::version (git describe); filled in on write if empty
  std::string config_yaml;   // the full effective configuration, as YAML text
  std::string command_line;  // see join_command_line
  uint64_t seed = 0;
  std::string created_utc;   // ISO 8601, e.g. "2024-05-01T12:00:00Z"; filled in on write if empty
};

std::string utc_now_iso8601();
// argv joined with spaces, arguments with shell metacharacters single-quoted.
std::string join_command_line(int argc, const char* const* argv);

// Group `group` (created) with attributes program, version, command_line, seed (uint64),
// created_utc and the scalar string dataset `group`/config_yaml.
void write_provenance(const H5File& file, const std::string& group, const Provenance& provenance);
Provenance read_provenance(const H5File& file, const std::string& group);

}  // namespace edbd::io
