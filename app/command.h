// The pcofm command-line program: one file per subcommand, each registering
// itself with PCOFM_REGISTER_COMMAND, so main.cpp never changes when a command
// is added.
//
// Conventions every command follows:
//  - results go to stdout (tables, or JSON with --json / --report), progress and
//    diagnostics to stderr, silenced by --quiet;
//  - a bad input or option is a pcofm::Error: main prints "pcofm: <what>" (one
//    line) and exits 1, and no partial output file is left behind;
//  - output files are written atomically (see pcofm/mesh/atomic_file.h).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace pcofm::cli {

// Process exit codes, documented in docs/cli.md.
enum ExitCode : int {
  kExitOk = 0,
  kExitBadInput = 1,    // bad file, bad option: one line on stderr
  kExitUsage = 2,       // unknown command or flag
  kExitNoSymmetry = 3,  // detect ran but found no reliable symmetry
};

struct Command {
  std::string name;
  std::string summary;  // one line for `pcofm --help`
  std::string usage;    // full help text for `pcofm NAME --help`
  std::function<int(const std::vector<std::string>& args)> run;
};

std::map<std::string, Command>& CommandRegistry();

struct CommandRegistrar {
  explicit CommandRegistrar(Command c);
};

#define PCOFM_CLI_CONCAT_(a, b) a##b
#define PCOFM_CLI_CONCAT(a, b) PCOFM_CLI_CONCAT_(a, b)
#define PCOFM_REGISTER_COMMAND(...)                       \
  static ::pcofm::cli::CommandRegistrar PCOFM_CLI_CONCAT( \
      pcofm_cmd_, __LINE__)(::pcofm::cli::Command{__VA_ARGS__})

}  // namespace pcofm::cli
