// pcofm: command-line front end. Subcommands live in cmd_*.cpp.
#include <glog/logging.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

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
  os << "\n`pcofm COMMAND --help` describes one command.\n"
        "\nglobal options (anywhere on the line):\n"
        "  -v, --verbose      library log lines on stderr (glog INFO and VLOG(1): basis,\n"
        "                     loading, clean-up); -vv also every solver iteration.\n"
        "                     PCOFM_VERBOSE=1 or 2 does the same\n";
}

}  // namespace

#ifdef PCOFM_HAVE_OPENBLAS
extern "C" void openblas_set_num_threads(int);
// OpenBLAS's pthread build (Debian's default) starts its worker threads when it is
// loaded, and each spins (sched_yield) for its timeout, about 0.1 s, before it sleeps:
// on 2 cores that is a core taken from the first stages. Stopping the workers ends it.
// Weak: the serial and OpenMP builds of OpenBLAS may not have the symbol.
extern "C" int blas_thread_shutdown_(void) __attribute__((weak));
#endif

int main(int argc, char** argv) {
#ifdef PCOFM_HAVE_OPENBLAS
  // One BLAS thread: the pipeline runs its stages (and bench its jobs) on the cores,
  // and the k x k products are too small to split (cmake/blas.cmake).
  openblas_set_num_threads(1);
  if (blas_thread_shutdown_ != nullptr) blas_thread_shutdown_();
#endif
  // Verbosity: -v / --verbose (1), -vv (2), or PCOFM_VERBOSE=N; the flags are taken
  // out of the arguments wherever they are. 0: warnings and errors only; 1: glog INFO
  // and VLOG(1); 2: also VLOG(2), which the solvers use for every iteration.
  int verbosity = 0;
  if (const char* env = std::getenv("PCOFM_VERBOSE")) {
    const std::string e = env;
    verbosity = e == "2" ? 2 : (e.empty() || e == "0") ? 0 : 1;
  }
  std::vector<char*> kept;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (i > 0 && (a == "-v" || a == "--verbose")) {
      verbosity = std::max(verbosity, 1);
    } else if (i > 0 && a == "-vv") {
      verbosity = 2;
    } else {
      kept.push_back(argv[i]);
    }
  }
  argc = static_cast<int>(kept.size());
  argv = kept.data();
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = verbosity > 0 ? 0 : 1;
  FLAGS_v = verbosity;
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
