#include "cli/program.hpp"

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>
#include <ostream>
#include <streambuf>

#include "cli/interrupt.hpp"
#include "cli/stage_parameters.hpp"
#include "core/version.hpp"

namespace edbd::cli {
namespace {

// One line: newlines and tabs become "; " and " ", trailing blanks go.
std::string one_line(std::string s) {
  std::string r;
  r.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '\n' || c == '\r') {
      while (!r.empty() && (r.back() == ' ' || r.back() == ';')) r.pop_back();
      if (!r.empty() && i + 1 < s.size()) r += "; ";
    } else if (c == '\t') {
      r += ' ';
    } else {
      r += c;
    }
  }
  while (!r.empty() && (r.back() == ' ' || r.back() == ';')) r.pop_back();
  return r.empty() ? std::string("unknown error") : r;
}

void print_error(std::ostream& err, const std::string& program, const std::string& message) {
  err << program << ": error: " << one_line(message) << '\n' << std::flush;
}

std::string shell_word(const std::string& a) {
  if (!a.empty() && a.find_first_of(" \t\n'\"\\$`*?[]{}()<>|&;#~!") == std::string::npos) return a;
  std::string r = "'";
  for (char c : a) {
    if (c == '\'')
      r += "'\\''";
    else
      r += c;
  }
  return r + "'";
}

class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

}  // namespace

std::ostream& null_stream() {
  static NullBuffer buffer;
  static std::ostream stream(&buffer);
  return stream;
}

std::ostream& Invocation::log() const {
  if (quiet || out == nullptr) return null_stream();
  return *out;
}

Progress Invocation::progress(std::string label, double total_sim_time) const {
  return Progress(std::move(label), total_sim_time, config.run.progress_interval_s, log());
}

int run_program(int argc, const char* const* argv, const ProgramSpec& spec, const ProgramBody& body,
                std::ostream& out, std::ostream& err) {
  const std::string program = "edbd-" + spec.name;
  Invocation inv;
  inv.program = program;
  inv.out = &out;
  inv.err = &err;
  for (int i = 0; i < argc; ++i) {
    if (i) inv.command_line += ' ';
    inv.command_line += shell_word(i == 0 ? program : std::string(argv[i]));
  }

  // ---- command line
  bool show_version = false, print_config = false;
  std::string seed_text;  // parsed like run.seed (CLI11 would wrap "-3" into a huge uint64)
  CLI::App app{spec.summary, program};
  app.set_help_flag("-h,--help", "Print this help and exit.");
  app.add_flag("--version", show_version, "Print the program version and exit.");
  app.add_option("-c,--config", inv.config_file,
                 "YAML config file (sections system, init, dynamics, equilibrate, produce, run); "
                 "keys not in the file keep their defaults.")
      ->type_name("FILE");
  app.add_option("--set", inv.overrides,
                 "Override one parameter, e.g. --set dynamics.friction=0.5 (repeatable; applied "
                 "in order after --config).")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  CLI::Option* seed_option =
      app.add_option("--seed", seed_text, "Random seed (overrides run.seed).")->type_name("N");
  // Required, but checked after --version and --print-config, which work without them.
  if (!spec.input.empty())
    app.add_option("-i,--input", inv.input, spec.input + " (required)")->type_name("FILE");
  if (!spec.output.empty())
    app.add_option("-o,--output", inv.output, spec.output + " (required)")->type_name("FILE");
  if (spec.resume)
    app.add_flag("--resume", inv.resume,
                 "Continue from the last checkpoint of an interrupted run with the same output.");
  app.add_flag("--print-config", print_config,
               "Print the effective configuration (every parameter with its value, unit, range "
               "and meaning, as YAML usable with --config) and exit.");
  app.add_flag("-q,--quiet", inv.quiet, "No progress or log lines (errors are still printed).");
  if (spec.extra_options) spec.extra_options(app);
  std::string footer =
      "Configuration: --print-config prints all parameters with their defaults and units.\n"
      "Exit status: 0 success, 1 run-time error, 2 usage or configuration error";
  if (spec.resume)
    footer += ", " + std::to_string(interrupted_exit_status) +
              " stopped by SIGTERM or SIGINT after writing the checkpoint (continue with --resume)";
  app.footer(footer + ".");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::ParseError& e) {
    print_error(err, program, std::string(e.what()) + " (see --help)");
    return 2;
  } catch (const std::exception& e) {
    print_error(err, program, e.what());
    return 2;
  }
  if (show_version) {
    out << program << " " << edbd::version << '\n';
    return 0;
  }

  // ---- configuration
  try {
    Config config;
    if (!inv.config_file.empty()) config = load_config(inv.config_file);
    for (const std::string& s : inv.overrides) apply_override(config, s);
    if (seed_option->count() > 0) {
      try {
        set_value(config, "run.seed", seed_text);
      } catch (const ConfigError& e) {
        throw ConfigError("--seed '" + seed_text + "': " + e.what());
      }
    }
    validate(config, stage_filter(spec.name, config));  // a stage checks what it reads
    inv.config = config;
    inv.config_yaml = to_yaml(config);
  } catch (const std::exception& e) {
    print_error(err, program, e.what());
    return 2;
  }
  if (print_config) {
    out << "# " << program << " " << edbd::version
        << ": effective configuration (value, then unit; above each key its meaning and range)\n"
        << to_yaml(inv.config, true);
    out.flush();
    return 0;
  }
  if (!spec.input.empty() && inv.input.empty()) {
    print_error(err, program, "--input is required (see --help)");
    return 2;
  }
  if (!spec.output.empty() && inv.output.empty()) {
    print_error(err, program, "--output is required (see --help)");
    return 2;
  }

  // ---- the program
  if (spec.resume) install_interrupt_handlers();
  try {
    return body(inv);
  } catch (const Interrupted& e) {
    print_error(err, program, e.what());
    return interrupted_exit_status;
  } catch (const UsageError& e) {
    print_error(err, program, e.what());
    return 2;
  } catch (const CLI::Error& e) {
    print_error(err, program, e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    print_error(err, program, "out of memory");
    return 1;
  } catch (const std::exception& e) {
    print_error(err, program, e.what());
    return 1;
  } catch (...) {
    print_error(err, program, "unknown error");
    return 1;
  }
}

int run_program(int argc, char** argv, const ProgramSpec& spec, const ProgramBody& body) {
  return run_program(argc, argv, spec, body, std::cout, std::cerr);
}

int run_program(const std::vector<std::string>& args, const ProgramSpec& spec,
                const ProgramBody& body, std::ostream& out, std::ostream& err) {
  std::vector<const char*> argv;
  const std::string program = "edbd-" + spec.name;
  argv.push_back(program.c_str());
  for (const std::string& a : args) argv.push_back(a.c_str());
  return run_program(static_cast<int>(argv.size()), argv.data(), spec, body, out, err);
}

}  // namespace edbd::cli
