// pcofm: command-line front end. Subcommands live in cmd_*.cpp.
#include <glog/logging.h>

#include <exception>
#include <iostream>
#include <new>

#include "args.h"
#include "command.h"
#include "pcofm/error.h"

namespace pcofm::cli {

std::map<std::string, Command>& CommandRegistry() {
  static std::map<std::string, Command> registry;
  return registry;
}

CommandRegistrar::CommandRegistrar(Command c) {
  auto name = c.name;
  CommandRegistry().emplace(std::move(name), std::move(c));
}

}  // namespace pcofm::cli

namespace {

void PrintHelp(std::ostream& os) {
  os << "usage: pcofm COMMAND [ARGS...]\n\n"
        "Global intrinsic reflectional symmetry of triangle meshes.\n\ncommands:\n";
  for (const auto& [name, cmd] : pcofm::cli::CommandRegistry())
    os << "  " << name << std::string(name.size() < 18 ? 18 - name.size() : 1, ' ') << cmd.summary
       << "\n";
  os << "\n`pcofm COMMAND --help` describes one command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = 1;  // warnings and up unless PCOFM_VERBOSE is set
  if (std::getenv("PCOFM_VERBOSE")) FLAGS_minloglevel = 0;
  google::InitGoogleLogging(argv[0]);

  using namespace pcofm::cli;
  if (argc < 2) {
    PrintHelp(std::cerr);
    return kExitUsage;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    PrintHelp(std::cout);
    return kExitOk;
  }
  if (name == "--version") {
    std::cout << "pcofm 0.1.0\n";
    return kExitOk;
  }
  auto it = CommandRegistry().find(name);
  if (it == CommandRegistry().end()) {
    std::cerr << "pcofm: unknown command '" << name << "' (see pcofm --help)\n";
    return kExitUsage;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << it->second.usage;
      return kExitOk;
    }
  }
  try {
    return it->second.run(args);
  } catch (const UsageError& e) {
    std::cerr << "pcofm: " << e.what() << "\n" << it->second.usage;
    return kExitUsage;
  } catch (const pcofm::Error& e) {
    std::cerr << "pcofm: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "pcofm: out of memory\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "pcofm: internal error: " << e.what() << "\n";
    return kExitBadInput;
  }
}
