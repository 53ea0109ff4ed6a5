// pcofm/symmetry/options.h - every DetectOptions field by name, for files and the CLI.
//
// Each option has a dotted name that mirrors the struct ("voting.asym_factor",
// "basis.k", "lambda"), a type, its default and one line of documentation.
//   SetDetectOption(&o, "voting.asym_factor", "0.05")   one option from text
//   LoadDetectOptions("opts.json", &o)                  a file of options
//   DetectOptionsToJson(o)                              all options as JSON
// The names, types, ranges and docs come from one place: the DeclareFields beside
// each options struct (pcofm/option_fields.h); every declared field is here.
// Options files are JSON, either nested ({"voting": {"asym_factor": 0.05}}) or
// flat ({"voting.asym_factor": 0.05}), or YAML (.yaml/.yml, read by yaml-cpp:
// nested maps in block or flow style, "voting: {asym_factor: 0.05}", '#' comments).
// Unknown names, values that do not parse and values outside a field's range are
// errors naming the option.
#pragma once

#include <string>
#include <vector>

#include "pcofm/symmetry/pipeline.h"

namespace pcofm {

struct OptionInfo {
  std::string name;  // dotted
  std::string type;  // "int", "double", "bool", or "a|b|c" for a choice
  std::string default_value;
  std::string description;
  std::string range;  // ints and doubles: "any", ">= 1", "in (0, 1]"; else empty
};

// All options in a stable order, with the defaults of DetectOptions{}.
std::vector<OptionInfo> ListDetectOptions();

// \throw pcofm::Error(name, problem) for an unknown name or an unparsable value.
void SetDetectOption(DetectOptions* options, const std::string& name, const std::string& value);
std::string GetDetectOption(const DetectOptions& options, const std::string& name);

// \throw pcofm::Error(path, problem) for unreadable files and syntax errors,
//        pcofm::Error(name, problem) for unknown names and bad values.
void LoadDetectOptions(const std::string& path, DetectOptions* options);
// The same from text; `name` is used in error messages, `yaml` picks the syntax.
void ParseDetectOptions(const std::string& text, const std::string& name, bool yaml,
                        DetectOptions* options);

// DetectOptions::IsValid as an exception: pcofm::Error(<dotted name>, <problem>).
void CheckDetectOptions(const DetectOptions& options);

// {"basis": {"k": 100, ...}, ...}: nested JSON of every option (values typed).
std::string DetectOptionsToJson(const DetectOptions& options, int indent = 2);

}  // namespace pcofm
