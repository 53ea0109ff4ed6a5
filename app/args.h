// A small, strict argument parser for the pcofm subcommands.
//
//   ArgParser p("detect", args);
//   std::string out = p.Value("--out-map", "");
//   int k = p.Int("--k", 100);
//   bool quiet = p.Flag("--quiet");
//   std::vector<std::string> pos = p.Positional(1, 1, "MESH");
//   p.Finish();   // throws UsageError on any flag that was not consumed
//
// Both "--k 50" and "--k=50" are accepted. A value that does not parse is a
// pcofm::Error naming the flag.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "pcofm/symmetry/options.h"

namespace pcofm::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ArgParser {
 public:
  ArgParser(std::string command, std::vector<std::string> args);

  bool Flag(const std::string& name);
  bool Has(const std::string& name) const;
  std::string Value(const std::string& name, const std::string& fallback);
  std::vector<std::string> Values(const std::string& name);  // repeatable flag
  int Int(const std::string& name, int fallback);
  double Double(const std::string& name, double fallback);
  // Remaining non-flag arguments; throws UsageError unless min <= count <= max.
  std::vector<std::string> Positional(size_t min, size_t max, const std::string& what);
  // Throws UsageError naming the first argument nobody consumed.
  void Finish();
  bool HelpRequested() const { return help_; }

 private:
  std::string command_;
  std::vector<std::string> args_;
  std::vector<bool> used_;
  bool help_ = false;
  int Find(const std::string& name) const;  // index of the flag, -1 if absent
};

// The options of --options FILE (JSON or YAML; none if empty) with each --set
// NAME=VALUE applied on top, in order. \throw pcofm::Error naming --set, the file or
// the field.
DetectOptions ReadDetectOptions(const std::string& options_file,
                                const std::vector<std::string>& sets);

}  // namespace pcofm::cli
