#include "args.h"

#include <cerrno>
#include <cstdlib>

#include "pcofm/error.h"

namespace pcofm::cli {

ArgParser::ArgParser(std::string command, std::vector<std::string> args)
    : command_(std::move(command)) {
  // Split "--name=value" into two arguments.
  for (auto& a : args) {
    const auto eq = a.find('=');
    if (a.rfind("--", 0) == 0 && eq != std::string::npos) {
      args_.push_back(a.substr(0, eq));
      args_.push_back(a.substr(eq + 1));
    } else {
      args_.push_back(a);
    }
  }
  used_.assign(args_.size(), false);
  for (size_t i = 0; i < args_.size(); ++i) {
    if (args_[i] == "--help" || args_[i] == "-h") {
      help_ = true;
      used_[i] = true;
    }
  }
}

int ArgParser::Find(const std::string& name) const {
  for (size_t i = 0; i < args_.size(); ++i)
    if (!used_[i] && args_[i] == name) return static_cast<int>(i);
  return -1;
}

bool ArgParser::Has(const std::string& name) const { return Find(name) >= 0; }

bool ArgParser::Flag(const std::string& name) {
  bool found = false;
  for (int i; (i = Find(name)) >= 0;) {
    used_[i] = true;
    found = true;
  }
  return found;
}

std::string ArgParser::Value(const std::string& name, const std::string& fallback) {
  auto all = Values(name);
  return all.empty() ? fallback : all.back();
}

std::vector<std::string> ArgParser::Values(const std::string& name) {
  std::vector<std::string> out;
  for (int i; (i = Find(name)) >= 0;) {
    used_[i] = true;
    if (i + 1 >= static_cast<int>(args_.size()) || used_[i + 1])
      throw UsageError(command_ + ": " + name + " needs a value");
    used_[i + 1] = true;
    out.push_back(args_[i + 1]);
  }
  return out;
}

int ArgParser::Int(const std::string& name, int fallback) {
  if (!Has(name)) return fallback;
  const std::string v = Value(name, "");
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno == ERANGE || x < -2147483647L || x > 2147483647L)
    throw Error(name, "expected an integer, got '" + v + "'");
  return static_cast<int>(x);
}

double ArgParser::Double(const std::string& name, double fallback) {
  if (!Has(name)) return fallback;
  const std::string v = Value(name, "");
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || errno == ERANGE)
    throw Error(name, "expected a number, got '" + v + "'");
  return x;
}

std::vector<std::string> ArgParser::Positional(size_t min, size_t max, const std::string& what) {
  std::vector<std::string> out;
  for (size_t i = 0; i < args_.size(); ++i) {
    if (used_[i]) continue;
    if (args_[i].size() > 1 && args_[i][0] == '-') continue;  // an unknown flag: Finish reports it
    used_[i] = true;
    out.push_back(args_[i]);
  }
  if (out.size() < min) throw UsageError(command_ + ": missing " + what);
  if (out.size() > max) throw UsageError(command_ + ": unexpected argument '" + out[max] + "'");
  return out;
}

void ArgParser::Finish() {
  for (size_t i = 0; i < args_.size(); ++i)
    if (!used_[i]) throw UsageError(command_ + ": unknown argument '" + args_[i] + "'");
}

DetectOptions ReadDetectOptions(const std::string& options_file,
                                const std::vector<std::string>& sets) {
  DetectOptions options;
  if (!options_file.empty()) LoadDetectOptions(options_file, &options);
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw Error("--set", "expected NAME=VALUE, got '" + s + "'");
    SetDetectOption(&options, s.substr(0, eq), s.substr(eq + 1));
  }
  return options;
}

}  // namespace pcofm::cli
