// Config files and overrides: YAML in (strict keys, file and line in every error), --set
// overrides, and the full effective config out as YAML (optionally with the registry's comments).
#include "cli/config.hpp"

// yaml-cpp 0.7's node iteration trips GCC 12's -Wdangling-pointer (a false positive in its
// headers, reported at the inlined call sites here).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
#pragma GCC diagnostic ignored "-Wdangling-pointer"
#endif
#include <yaml-cpp/yaml.h>

#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "cli/config_registry.hpp"

namespace edbd::cli {

namespace {

std::string where(std::string_view source, const YAML::Mark& mark) {
  std::string s(source);
  if (mark.line >= 0) {
    s += ':';
    s += std::to_string(mark.line + 1);
  }
  return s;
}

}  // namespace

Config parse_config(std::string_view yaml_text, std::string_view source, const Config& base) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    std::string msg = std::string(source);
    if (e.mark.line >= 0)
      msg += ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    throw ConfigError(msg + ": YAML syntax error: " + e.msg);
  }
  Config config = base;
  if (!root || root.IsNull()) return config;  // empty file: all defaults
  if (!root.IsMap())
    throw ConfigError(std::string(source) +
                      ": a config must be a mapping of sections (system, init, dynamics, ...)");
  const auto& secs = sections();
  // YAML forbids repeated keys, but yaml-cpp keeps them all (the last would win): an error.
  std::map<std::string, YAML::Mark> seen;
  const auto once = [&](const std::string& name, const YAML::Mark& mark, const char* what) {
    const auto [first, fresh] = seen.emplace(name, mark);
    if (!fresh)
      throw ConfigError(where(source, mark) + ": duplicate " + what + " " + quoted(name) + " (first at line " +
                        std::to_string(first->second.line + 1) + ")");
  };
  for (auto it = root.begin(); it != root.end(); ++it) {
    const YAML::Node& key_node = it->first;
    const YAML::Node& value = it->second;
    if (!key_node.IsScalar())
      throw ConfigError(where(source, key_node.Mark()) + ": section names must be scalars");
    const std::string sec = key_node.Scalar();
    once(sec, key_node.Mark(), "section");
    if (std::find(secs.begin(), secs.end(), sec) == secs.end()) {
      std::string msg = where(source, key_node.Mark()) + ": unknown section " + quoted(sec);
      const std::string guess = did_you_mean(sec, secs);
      if (!guess.empty())
        msg += " (did you mean '" + guess + "'?)";
      else
        msg += " (sections: " + join(secs, ", ") + ")";
      throw ConfigError(msg);
    }
    if (value.IsNull()) continue;  // "init:" with nothing under it
    if (!value.IsMap())
      throw ConfigError(where(source, key_node.Mark()) + ": section " + quoted(sec) +
                        " must be a mapping of keys to values");
    const std::vector<std::string> keys = keys_of(sec);
    for (auto kt = value.begin(); kt != value.end(); ++kt) {
      const YAML::Node& k = kt->first;
      const YAML::Node& v = kt->second;
      if (!k.IsScalar())
        throw ConfigError(where(source, k.Mark()) + ": keys of section " + quoted(sec) +
                          " must be scalars");
      const std::string name = sec + "." + k.Scalar();
      once(name, k.Mark(), "key");
      const Param* p = find(name);
      if (!p) {
        std::string msg = where(source, k.Mark()) + ": unknown key " + quoted(name);
        std::string guess = did_you_mean(k.Scalar(), keys);
        if (!guess.empty()) {
          msg += " (did you mean '" + sec + "." + guess + "'?)";
        } else {
          guess = did_you_mean(k.Scalar(), [&] {
            std::vector<std::string> ks;
            for (const ParameterInfo& q : parameters()) ks.push_back(q.key);
            return ks;
          }());
          if (!guess.empty())
            for (const ParameterInfo& q : parameters())
              if (q.key == guess) {
                msg += " (did you mean '" + q.name + "'?)";
                break;
              }
        }
        throw ConfigError(msg);
      }
      if (!v.IsScalar()) {
        const char* got = v.IsNull() ? "nothing" : v.IsSequence() ? "a list" : "a mapping";
        throw ConfigError(where(source, k.Mark()) + ": " + name + ": expected a " +
                          p->info.type_name + " value, got " + got);
      }
      try {
        p->set(config, v.Scalar());
      } catch (const ValueError& e) {
        throw ConfigError(where(source, v.Mark()) + ": " + name + ": " + e.what());
      }
    }
  }
  return config;
}

Config load_config(const std::string& path, const Config& base) {
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
    throw ConfigError("config file '" + path + "' is a directory, not a YAML file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("cannot read config file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError("cannot read config file '" + path + "'");
  return parse_config(ss.str(), path, base);
}

void apply_override(Config& config, std::string_view assignment) {
  const std::string context = "--set '" + std::string(assignment) + "'";
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos)
    throw ConfigError(context + ": expected KEY=VALUE, e.g. dynamics.friction=0.5");
  const std::string_view name = trim(assignment.substr(0, eq));
  const std::string_view value = trim(assignment.substr(eq + 1));
  const Param* p = find(name);
  if (!p) throw ConfigError(context + ": " + unknown_parameter_message(name));
  if (value.empty()) throw ConfigError(context + ": " + p->info.name + ": no value given");
  try {
    p->set(config, value);
  } catch (const ValueError& e) {
    throw ConfigError(context + ": " + p->info.name + ": " + e.what());
  }
}

std::string to_yaml(const Config& config, bool with_comments) {
  std::ostringstream os;
  std::string current;
  for (const Param& p : registry()) {
    const ParameterInfo& info = p.info;
    if (info.section != current) {
      if (!current.empty() && with_comments) os << "\n";
      current = info.section;
      os << current << ":\n";
    }
    if (with_comments) {
      std::string line = "  # " + info.doc + " Range: " + info.range + ".";
      if (info.symbol.size())
        line = "  # " + info.symbol + ": " + info.doc + " Range: " + info.range + ".";
      // Wrap long comments at ~100 columns.
      std::istringstream words(line.substr(4));
      std::string word, out = "  #";
      std::size_t col = out.size();
      while (words >> word) {
        if (col + 1 + word.size() > 100 && col > 4) {
          os << out << "\n";
          out = "  #";
          col = out.size();
        }
        out += " " + word;
        col += 1 + word.size();
      }
      os << out << "\n";
      os << "  " << info.key << ": " << p.get(config) << "  # " << info.unit << "\n";
    } else {
      os << "  " << info.key << ": " << p.get(config) << "\n";
    }
  }
  return os.str();
}

}  // namespace edbd::cli
