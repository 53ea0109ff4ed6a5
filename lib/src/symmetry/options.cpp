#include "pcofm/symmetry/options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <nlohmann/json.hpp>
#include <utility>
// GCC 12 reports a false -Wdangling-pointer inside yaml-cpp 0.7's node/impl.h
// (yaml-cpp issue 1136); the headers are not ours.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdangling-pointer"
#include <yaml-cpp/yaml.h>
#pragma GCC diagnostic pop
#else
#include <yaml-cpp/yaml.h>
#endif
#include <sstream>

#include "pcofm/error.h"
#include "pcofm/mesh/atomic_file.h"

namespace pcofm {
namespace {

using json = nlohmann::json;

std::string Trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

int ParseInt(const std::string& name, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno == ERANGE || x < -2147483647L || x > 2147483647L)
    throw Error(name, "expected an integer, got '" + v + "'");
  return static_cast<int>(x);
}

unsigned ParseUnsigned(const std::string& name, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno == ERANGE || x < 0 || x > 4294967295LL)
    throw Error(name, "expected an integer in [0, 4294967295], got '" + v + "'");
  return static_cast<unsigned>(x);
}

double ParseDouble(const std::string& name, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
    throw Error(name, "expected a finite number, got '" + v + "'");
  return x;
}

bool ParseBool(const std::string& name, const std::string& v) {
  if (v == "true" || v == "1" || v == "yes" || v == "on") return true;
  if (v == "false" || v == "0" || v == "no" || v == "off") return false;
  throw Error(name, "expected true or false, got '" + v + "'");
}

std::string FormatDouble(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

// One declared field of a particular DetectOptions, type-erased: the registry binds
// the declarations (DeclareFields, pcofm/option_fields.h) to an instance, then finds or
// walks the fields by name.
struct Field {
  OptionInfo info;
  std::function<std::string()> get;
  std::function<void(const std::string&)> set;  // parses and checks; throws Error(name, ...)
  std::function<json()> to_json;
  std::function<std::string()> check;  // "" or the problem with the current value
};

std::string OutOfBounds(const Bounds& b, const std::string& value) {
  return "must be " + b.ToString() + ", got " + value;
}

class Binder {
 public:
  std::vector<Field> fields;

  void Int(const char* name, int* m, const char* doc, Bounds b) {
    Field f = Make(name, "int", doc, b);
    const std::string n = f.info.name;
    f.get = [m] { return std::to_string(*m); };
    f.set = [m, n, b](const std::string& v) {
      const int x = ParseInt(n, v);
      if (!b.Contains(x)) throw Error(n, OutOfBounds(b, v));
      *m = x;
    };
    f.to_json = [m] { return json(*m); };
    f.check = [m, b] { return b.Contains(*m) ? "" : OutOfBounds(b, std::to_string(*m)); };
    fields.push_back(std::move(f));
  }
  void Unsigned(const char* name, unsigned* m, const char* doc) {
    Field f = Make(name, "unsigned", doc, Bounds::Between(0, 4294967295.0));
    const std::string n = f.info.name;
    f.get = [m] { return std::to_string(*m); };
    f.set = [m, n](const std::string& v) { *m = ParseUnsigned(n, v); };
    f.to_json = [m] { return json(*m); };
    f.check = [] { return std::string(); };
    fields.push_back(std::move(f));
  }
  void Double(const char* name, double* m, const char* doc, Bounds b) {
    Field f = Make(name, "double", doc, b);
    const std::string n = f.info.name;
    f.get = [m] { return FormatDouble(*m); };
    f.set = [m, n, b](const std::string& v) {
      const double x = ParseDouble(n, v);
      if (!b.Contains(x)) throw Error(n, OutOfBounds(b, v));
      *m = x;
    };
    f.to_json = [m] { return json(*m); };
    f.check = [m, b] {
      return std::isfinite(*m) && b.Contains(*m) ? "" : OutOfBounds(b, FormatDouble(*m));
    };
    fields.push_back(std::move(f));
  }
  void Bool(const char* name, bool* m, const char* doc) {
    Field f = Make(name, "bool", doc, Bounds::Any());
    const std::string n = f.info.name;
    f.get = [m] { return std::string(*m ? "true" : "false"); };
    f.set = [m, n](const std::string& v) { *m = ParseBool(n, v); };
    f.to_json = [m] { return json(*m); };
    f.check = [] { return std::string(); };
    fields.push_back(std::move(f));
  }
  template <typename E>
  void Choice(const char* name, E* m, const char* doc,
              const std::vector<std::pair<std::string, E>>& choices) {
    std::string type;
    for (const auto& c : choices) type += (type.empty() ? "" : "|") + c.first;
    Field f = Make(name, type, doc, Bounds::Any());
    const std::string n = f.info.name;
    auto get = [m, choices] {
      for (const auto& c : choices)
        if (c.second == *m) return c.first;
      return std::string("?");
    };
    f.get = get;
    f.set = [m, n, type, choices](const std::string& v) {
      for (const auto& c : choices)
        if (c.first == v) {
          *m = c.second;
          return;
        }
      throw Error(n, "expected one of " + type + ", got '" + v + "'");
    };
    f.to_json = [get] { return json(get()); };
    f.check = [get, type] { return get() == "?" ? "is not one of " + type : std::string(); };
    fields.push_back(std::move(f));
  }
  template <typename Options>
  void Group(const char* name, Options* sub) {
    const std::string saved = prefix_;
    prefix_ += std::string(name) + ".";
    DeclareFields(*this, *sub);
    prefix_ = saved;
  }

 private:
  Field Make(const char* name, std::string type, const char* doc, const Bounds& b) {
    Field f;
    f.info.name = prefix_ + name;
    f.info.type = std::move(type);
    f.info.description = doc;
    f.info.range = f.info.type == "int" || f.info.type == "double" ? b.ToString() : "";
    return f;
  }
  std::string prefix_;
};

std::vector<Field> Bind(DetectOptions& options) {
  Binder b;
  DeclareFields(b, options);
  return std::move(b.fields);
}

Field& Find(std::vector<Field>& fields, const std::string& name) {
  for (auto& f : fields)
    if (f.info.name == name) return f;
  throw Error(name, "unknown option (see pcofm detect --list-options)");
}

void ApplyJson(const json& j, const std::string& prefix, std::vector<Field>& fields) {
  if (!j.is_object()) throw Error(prefix.empty() ? "options" : prefix, "expected an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
    const json& v = it.value();
    if (v.is_object()) {
      ApplyJson(v, name, fields);
    } else if (v.is_string()) {
      Find(fields, name).set(Trim(v.get<std::string>()));
    } else if (v.is_boolean()) {
      Find(fields, name).set(v.get<bool>() ? "true" : "false");
    } else if (v.is_number_integer()) {
      Find(fields, name).set(std::to_string(v.get<long long>()));
    } else if (v.is_number()) {
      Find(fields, name).set(FormatDouble(v.get<double>()));
    } else {
      throw Error(name, "unsupported value");
    }
  }
}

// YAML (yaml-cpp): nested maps, block or flow style ({k: 60}); scalars are set as text.
void ApplyYaml(const YAML::Node& node, const std::string& prefix, std::vector<Field>& fields) {
  if (!node.IsMap()) throw Error(prefix.empty() ? "options" : prefix, "expected a map");
  for (const auto& entry : node) {
    // Copies: yaml-cpp's iterator values are temporaries (ASan: stack-use-after-scope
    // through a reference to entry.second).
    const YAML::Node key_node = entry.first;
    const YAML::Node v = entry.second;
    if (!key_node.IsScalar()) throw Error(prefix.empty() ? "options" : prefix, "non-text key");
    const std::string key = key_node.Scalar();
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    if (v.IsMap()) {
      ApplyYaml(v, name, fields);
    } else if (v.IsScalar()) {
      Find(fields, name).set(Trim(v.Scalar()));
    } else if (v.IsNull()) {
      Find(fields, name);  // an unknown name is reported as such
      throw Error(name, "has no value");
    } else {
      throw Error(name, "unsupported value (a list)");
    }
  }
}

// Option names and values come from the user and are quoted in error messages:
// control bytes become '?' (and a long problem is cut), so a message stays one line.
std::string Printable(const std::string& text, size_t max_size) {
  std::string out;
  for (size_t i = 0; i < text.size() && i < max_size; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  if (text.size() > max_size) out += "...";
  return out;
}

Error PrintableError(const Error& e) {
  return Error(Printable(e.subject(), std::string::npos), Printable(e.problem(), 240));
}

void ParseDetectOptionsText(const std::string& text, const std::string& name, bool yaml,
                            DetectOptions* options) {
  std::vector<Field> fields = Bind(*options);
  if (!yaml) {
    json j;
    try {
      j = json::parse(text);
    } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
      throw Error(name, std::string("invalid JSON: ") + e.what());
    }
    ApplyJson(j, "", fields);
    return;
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(name, "invalid YAML: line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (root.IsNull()) return;  // empty, or comments only
  if (!root.IsMap()) throw Error(name, "expected a map of options ('name: value' lines)");
  ApplyYaml(root, "", fields);
}

}  // namespace

std::vector<OptionInfo> ListDetectOptions() {
  DetectOptions defaults;
  std::vector<OptionInfo> out;
  for (const auto& f : Bind(defaults)) {
    out.push_back(f.info);
    out.back().default_value = f.get();
  }
  return out;
}

void SetDetectOption(DetectOptions* options, const std::string& name, const std::string& value) {
  try {
    std::vector<Field> fields = Bind(*options);
    Find(fields, name).set(Trim(value));
  } catch (const Error& e) {
    throw PrintableError(e);
  }
}

std::string GetDetectOption(const DetectOptions& options, const std::string& name) {
  DetectOptions copy = options;
  std::vector<Field> fields = Bind(copy);
  try {
    return Find(fields, name).get();
  } catch (const Error& e) {
    throw PrintableError(e);
  }
}

void ParseDetectOptions(const std::string& text, const std::string& name, bool yaml,
                        DetectOptions* options) {
  try {
    ParseDetectOptionsText(text, name, yaml, options);
  } catch (const Error& e) {
    throw PrintableError(e);
  }
}

void LoadDetectOptions(const std::string& path, DetectOptions* options) {
  const std::string text = ReadFileToString(path, 1 << 20);
  const bool yaml = path.size() >= 5 && (path.substr(path.size() - 5) == ".yaml" ||
                                         path.substr(path.size() - 4) == ".yml");
  ParseDetectOptions(text, path, yaml, options);
}

std::string DetectOptionsToJson(const DetectOptions& options, int indent) {
  DetectOptions copy = options;
  json j = json::object();
  for (const auto& f : Bind(copy)) {
    json* at = &j;
    std::string rest = f.info.name;
    for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
      at = &(*at)[rest.substr(0, dot)];
      rest = rest.substr(dot + 1);
    }
    (*at)[rest] = f.to_json();
  }
  return j.dump(indent);
}

bool DetectOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& name, const std::string& problem) {
    if (error) *error = Printable(name, std::string::npos) + ": " + Printable(problem, 240);
    return false;
  };
  DetectOptions copy = *this;
  for (const auto& f : Bind(copy)) {
    const std::string problem = f.check();
    if (!problem.empty()) return fail(f.info.name, problem);
  }
  if (basis.ncv != 0 && basis.ncv <= basis.k)
    return fail("basis.ncv", "must be 0 or greater than basis.k (" + std::to_string(basis.k) +
                                 "), got " + std::to_string(basis.ncv));
  if (regions.min_radius > regions.max_radius)
    return fail("regions.min_radius", "must not exceed regions.max_radius (" +
                                          FormatDouble(regions.max_radius) + "), got " +
                                          FormatDouble(regions.min_radius));
  return true;
}

DetectOptions DetectOptions::Paper() {
  DetectOptions o;
  o.num_hypotheses = 1;
  o.refine_zoomout = false;
  o.pairs.selection = PairSelection::kUnionOfAmbiguous;
  o.pairs.pair_wks_threshold = 0;
  o.restrict_to_parts = false;
  o.retry_unreliable = false;
  o.separate_parts.enabled = false;
  o.orientation_weight = 0;
  o.invariant_set.num_samples = 9;
  o.compete_below = 0;
  o.solve_k = 0;
  return o;
}

void CheckDetectOptions(const DetectOptions& options) {
  std::string error;
  if (options.IsValid(&error)) return;
  const auto colon = error.find(": ");
  throw Error(error.substr(0, colon), error.substr(colon + 2));
}

}  // namespace pcofm
