#include "io/provenance.hpp"

#include <ctime>

#include "core/version.hpp"

namespace edbd::io {

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string join_command_line(int argc, const char* const* argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i] ? argv[i] : "";
    const bool plain = !a.empty() && a.find_first_not_of(
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_./=:,+@%") == std::string::npos;
    if (!out.empty()) out += ' ';
    if (plain) {
      out += a;
    } else {
      out += '\'';
      for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
      out += '\'';
    }
  }
  return out;
}

void write_provenance(const H5File& file, const std::string& group, const Provenance& p) {
  file.create_group(group);
  file.write_string_attribute(group, "program", p.program);
  file.write_string_attribute(group, "version", p.version.empty() ? std::string(edbd::version) : p.version);
  file.write_string_attribute(group, "command_line", p.command_line);
  file.write_attribute<uint64_t>(group, "seed", p.seed);
  file.write_string_attribute(group, "created_utc", p.created_utc.empty() ? utc_now_iso8601() : p.created_utc);
  file.write_string_dataset(group + "/config_yaml", p.config_yaml);
}

Provenance read_provenance(const H5File& file, const std::string& group) {
  Provenance p;
  p.program = file.read_string_attribute(group, "program");
  p.version = file.read_string_attribute(group, "version");
  p.command_line = file.read_string_attribute(group, "command_line");
  p.seed = file.read_attribute<uint64_t>(group, "seed");
  p.created_utc = file.read_string_attribute(group, "created_utc");
  p.config_yaml = file.read_string_dataset(group + "/config_yaml");
  return p;
}

}  // namespace edbd::io
