#include "pcofm/options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pcofm/atomic_file.h"
#include "pcofm/error.h"

namespace pcofm {
namespace {

using json = nlohmann::json;

struct Field {
  OptionInfo info;
  std::function<std::string(const DetectOptions&)> get;
  std::function<void(DetectOptions&, const std::string&)> set;
  std::function<json(const DetectOptions&)> to_json;
};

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

template <typename Get>
Field IntField(std::string name, std::string doc, Get member) {
  Field f;
  f.info = {std::move(name), "int", "", std::move(doc)};
  const std::string n = f.info.name;
  f.get = [member](const DetectOptions& o) {
    return std::to_string(member(const_cast<DetectOptions&>(o)));
  };
  f.set = [member, n](DetectOptions& o, const std::string& v) { member(o) = ParseInt(n, v); };
  f.to_json = [member](const DetectOptions& o) {
    return json(member(const_cast<DetectOptions&>(o)));
  };
  return f;
}

template <typename Get>
Field DoubleField(std::string name, std::string doc, Get member) {
  Field f;
  f.info = {std::move(name), "double", "", std::move(doc)};
  const std::string n = f.info.name;
  f.get = [member](const DetectOptions& o) {
    return FormatDouble(member(const_cast<DetectOptions&>(o)));
  };
  f.set = [member, n](DetectOptions& o, const std::string& v) { member(o) = ParseDouble(n, v); };
  f.to_json = [member](const DetectOptions& o) {
    return json(member(const_cast<DetectOptions&>(o)));
  };
  return f;
}

template <typename Get>
Field BoolField(std::string name, std::string doc, Get member) {
  Field f;
  f.info = {std::move(name), "bool", "", std::move(doc)};
  const std::string n = f.info.name;
  f.get = [member](const DetectOptions& o) {
    return std::string(member(const_cast<DetectOptions&>(o)) ? "true" : "false");
  };
  f.set = [member, n](DetectOptions& o, const std::string& v) { member(o) = ParseBool(n, v); };
  f.to_json = [member](const DetectOptions& o) {
    return json(member(const_cast<DetectOptions&>(o)));
  };
  return f;
}

// An enum option: names[i] <-> values[i].
template <typename E, typename Get>
Field ChoiceField(std::string name, std::string doc, std::vector<std::string> names,
                  std::vector<E> values, Get member) {
  Field f;
  std::string type;
  for (size_t i = 0; i < names.size(); ++i) type += (i ? "|" : "") + names[i];
  f.info = {std::move(name), type, "", std::move(doc)};
  const std::string n = f.info.name;
  auto get = [member, names, values](const DetectOptions& o) {
    const E e = member(const_cast<DetectOptions&>(o));
    for (size_t i = 0; i < values.size(); ++i)
      if (values[i] == e) return names[i];
    return std::string("?");
  };
  f.get = get;
  f.set = [member, names, values, n, type](DetectOptions& o, const std::string& v) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == v) {
        member(o) = values[i];
        return;
      }
    throw Error(n, "expected one of " + type + ", got '" + v + "'");
  };
  f.to_json = [get](const DetectOptions& o) { return json(get(o)); };
  return f;
}

#define M(expr) \
  [](DetectOptions & o) -> auto& { return o.expr; }

const std::vector<Field>& Fields() {
  static const std::vector<Field> fields = [] {
    std::vector<Field> f;
    // Clean-up.
    f.push_back(BoolField("clean.keep_largest_component",
                          "work on the largest connected component only",
                          M(clean.keep_largest_component)));
    f.push_back(BoolField("clean.remove_isolated_vertices", "drop vertices used by no face",
                          M(clean.remove_isolated_vertices)));
    f.push_back(BoolField("clean.remove_duplicate_faces", "drop repeated faces",
                          M(clean.remove_duplicate_faces)));
    f.push_back(BoolField("clean.remove_degenerate_faces", "drop zero-area faces",
                          M(clean.remove_degenerate_faces)));
    // Basis.
    f.push_back(IntField("basis.k", "number of Laplace-Beltrami eigenpairs", M(basis.k)));
    f.push_back(ChoiceField<LaplacianNormalization>(
        "basis.normalization", "mass: W x = l M x; none: W x = l x (the paper)", {"mass", "none"},
        {LaplacianNormalization::kLumpedMass, LaplacianNormalization::kNone},
        M(basis.normalization)));
    f.push_back(ChoiceField<ShiftInvertSolver>(
        "basis.solver", "factorisation of the shift-invert operator",
        {"cholmod", "ldlt", "sparselu"},
        {ShiftInvertSolver::kCholmod, ShiftInvertSolver::kSimplicialLDLT,
         ShiftInvertSolver::kSparseLU},
        M(basis.solver)));
    f.push_back(IntField("basis.ncv", "Lanczos subspace size (0: automatic)", M(basis.ncv)));
    f.push_back(
        DoubleField("basis.tolerance", "eigensolver relative tolerance", M(basis.tolerance)));
    // Descriptors.
    f.push_back(IntField("hks.num_scales", "HKS time scales", M(hks.num_scales)));
    f.push_back(IntField("wks.num_energies", "WKS energies", M(wks.num_energies)));
    f.push_back(DoubleField("wks.variance", "WKS variance (in energy steps)", M(wks.variance)));
    f.push_back(IntField("agd.num_sources", "AGD farthest-point sources", M(agd.num_sources)));
    f.push_back(ChoiceField<GeodesicMethod>(
        "agd.method", "how AGD measures distances", {"dijkstra", "heat", "exact"},
        {GeodesicMethod::kDijkstra, GeodesicMethod::kHeat, GeodesicMethod::kExact}, M(agd.method)));
    f.push_back(IntField("sdf.num_rays", "SDF rays per face", M(sdf.num_rays)));
    f.push_back(DoubleField("sdf.cone_angle", "SDF cone angle (radians)", M(sdf.cone_angle)));
    f.push_back(BoolField("sdf.postprocess", "CGAL's SDF smoothing", M(sdf.postprocess)));
    // 1.1 ExtractInvariantSet.
    f.push_back(IntField("invariant_set.num_samples", "farthest-point samples (the paper: 9)",
                         M(invariant_set.num_samples)));
    f.push_back(DoubleField("invariant_set.radius_factor",
                            "climbing ball radius / max geodesic (0.2)",
                            M(invariant_set.radius_factor)));
    f.push_back(IntField("invariant_set.max_iterations", "climbing steps bound",
                         M(invariant_set.max_iterations)));
    // 1.2 EstablishPairs.
    f.push_back(BoolField("pairs.involutions_only", "score involutions only, not all n! maps",
                          M(pairs.involutions_only)));
    f.push_back(IntField("pairs.max_points", "above this many points, involutions only",
                         M(pairs.max_points)));
    f.push_back(DoubleField("pairs.threshold.smoothing", "sorted-curve smoothing (samples)",
                            M(pairs.threshold.smoothing)));
    f.push_back(DoubleField("pairs.threshold.min_peak_fraction",
                            "gradient peak needed, as a fraction of the largest",
                            M(pairs.threshold.min_peak_fraction)));
    f.push_back(ChoiceField<PairSelection>(
        "pairs.selection",
        "largest: the largest similar involution; union: the paper's union of ambiguous maps",
        {"largest", "union"}, {PairSelection::kLargestInvolution, PairSelection::kUnionOfAmbiguous},
        M(pairs.selection)));
    f.push_back(DoubleField("pairs.max_mean_distortion", "largest: bound on the involution's D_iso",
                            M(pairs.max_mean_distortion)));
    f.push_back(
        DoubleField("pairs.union_distortion_factor",
                    "largest: other pairs join while D_iso <= factor x bound (0: off; default 1.5)",
                    M(pairs.union_distortion_factor)));
    f.push_back(
        DoubleField("pairs.pair_wks_max",
                    "P1 pairs between the threshold and this must be mutual best WKS matches",
                    M(pairs.pair_wks_max)));
    f.push_back(DoubleField("pairs.pair_wks_threshold", "max WKS difference of a P1 pair (0: off)",
                            M(pairs.pair_wks_threshold)));
    // 1.3 BuildConstraints.
    f.push_back(IntField("sdf_threshold.clusters", "k-means clusters of the SDF (4)",
                         M(sdf_threshold.clusters)));
    f.push_back(DoubleField("regions.min_radius", "smallest disk radius / max geodesic",
                            M(regions.min_radius)));
    f.push_back(DoubleField("regions.max_radius", "largest disk radius / max geodesic",
                            M(regions.max_radius)));
    f.push_back(DoubleField("regions.radius_step", "disk growth step / max geodesic",
                            M(regions.radius_step)));
    f.push_back(
        BoolField("regions.use_sdf", "grow disks while mean SDF < eps_SDF", M(regions.use_sdf)));
    f.push_back(IntField("num_strips", "rings per disk", M(num_strips)));
    f.push_back(DoubleField("voted_disk_radius", "disk radius of voted pairs / max geodesic",
                            M(voted_disk_radius)));
    f.push_back(IntField("voted_disk_strips", "rings per voted disk", M(voted_disk_strips)));
    // 1.5 / 2.1 electors and voting.
    f.push_back(IntField("electors.max_electors_per_group", "electors per initial pair",
                         M(electors.max_electors_per_group)));
    f.push_back(IntField("candidates.num_energies", "WKS energies giving candidates",
                         M(candidates.num_energies)));
    f.push_back(DoubleField("candidates.nms_radius", "local-maximum ball / max geodesic",
                            M(candidates.nms_radius)));
    f.push_back(IntField("candidates.max_candidates", "candidate points at most",
                         M(candidates.max_candidates)));
    f.push_back(DoubleField("voting.asym_factor", "vote if asym < this x max geodesic (0.07)",
                            M(voting.asym_factor)));
    f.push_back(DoubleField("voting.vote_fraction", "votes needed / group size (0.5)",
                            M(voting.vote_fraction)));
    f.push_back(DoubleField("voting.wks_threshold", "max WKS difference of a pair (0.15)",
                            M(voting.wks_threshold)));
    f.push_back(BoolField("use_voting", "run the voting stage (2.1-2.3)", M(use_voting)));
    // Eq. 6.
    f.push_back(DoubleField("lambda", "weight of ||CR - RC||^2 (the paper: 0.1)", M(lambda)));
    f.push_back(
        DoubleField("descriptor_weight", "weight of the HKS/WKS columns", M(descriptor_weight)));
    f.push_back(
        DoubleField("region_weight", "weight of the initial regional columns", M(region_weight)));
    f.push_back(DoubleField("voted_region_weight", "weight of the voted regional columns",
                            M(voted_region_weight)));
    f.push_back(DoubleField("orientation_weight",
                            "weight of each orientation-reversing term (0: off)",
                            M(orientation_weight)));
    f.push_back(IntField("orientation_k", "leading block the orientation terms constrain",
                         M(orientation_k)));
    f.push_back(ChoiceField<SolverType>(
        "solver.name", "Eq. 6 solver",
        {"riemannian-trust-region", "ceres-lbfgs", "ceres-trust-region", "wen-yin", "ls", "ir",
         "zoomout"},
        {SolverType::kRiemannianTrustRegion, SolverType::kCeresLbfgs, SolverType::kCeresTrustRegion,
         SolverType::kWenYin, SolverType::kLeastSquares, SolverType::kIterativeRefinement,
         SolverType::kZoomOut},
        M(solver.solver)));
    f.push_back(
        IntField("solver.max_iterations", "solver iteration limit", M(solver.max_iterations)));
    f.push_back(DoubleField("solver.gradient_tolerance", "relative Riemannian gradient tolerance",
                            M(solver.gradient_tolerance)));
    f.push_back(DoubleField("solver.function_tolerance", "relative decrease tolerance",
                            M(solver.function_tolerance)));
    f.push_back(DoubleField("solver.max_seconds", "time limit per solve", M(solver.max_seconds)));
    f.push_back(DoubleField("solver.parameter_tolerance", "relative step tolerance",
                            M(solver.parameter_tolerance)));
    f.push_back(ChoiceField<LbfgsChart>(
        "solver.lbfgs_chart", "ceres-lbfgs: chart of the manifold (diagonal: preconditioned)",
        {"diagonal", "orthonormal"}, {LbfgsChart::kDiagonal, LbfgsChart::kOrthonormal},
        M(solver.lbfgs_chart)));
    f.push_back(IntField("solver.start_iterations",
                         "CG steps of the start on the whole quadratic f (0: row solve only)",
                         M(solver.start_iterations)));
    f.push_back(DoubleField("solver.trust_region.precondition_below",
                            "precondition once the relative gradient is below this",
                            M(solver.trust_region.precondition_below)));
    f.push_back(ChoiceField<Preconditioner>(
        "solver.trust_region.preconditioner",
        "riemannian-trust-region: truncated-CG preconditioner",
        {"eigenbasis-diagonal", "diagonal", "none"},
        {Preconditioner::kEigenbasisDiagonal, Preconditioner::kDiagonal, Preconditioner::kNone},
        M(solver.trust_region.preconditioner)));
    f.push_back(IntField("solver.trust_region.max_inner_iterations",
                         "riemannian-trust-region: truncated-CG iterations per step (0: k(k-1)/2)",
                         M(solver.trust_region.max_inner_iterations)));
    f.push_back(DoubleField("solver.trust_region.initial_radius",
                            "riemannian-trust-region: first radius (0: pi sqrt(k) / 8)",
                            M(solver.trust_region.initial_radius)));
    f.push_back(IntField("solver.icp.iterations", "ir: ICP iterations (the paper: 20)",
                         M(solver.icp.iterations)));
    f.push_back(IntField("solver.icp.num_samples", "ir: vertices the ICP works on (0: all)",
                         M(solver.icp.num_samples)));
    // Beyond the paper.
    f.push_back(IntField("num_hypotheses", "invariant-set involutions tried (1: the paper)",
                         M(num_hypotheses)));
    f.push_back(IntField("hypothesis_k", "basis size used to score hypotheses", M(hypothesis_k)));
    f.push_back(
        BoolField("use_fallback", "sign-pattern start when no pair is found", M(use_fallback)));
    f.push_back(IntField("min_pairs", "fewer symmetric pairs: fallback", M(min_pairs)));
    f.push_back(BoolField("refine_zoomout", "ZoomOut refinement of C2", M(refine_zoomout)));
    f.push_back(
        IntField("zoomout_start_k", "ZoomOut starts from this leading block", M(zoomout_start_k)));
    f.push_back(
        IntField("zoomout_step", "basis functions added per ZoomOut step", M(zoomout_step)));
    f.push_back(IntField("zoomout_samples", "vertices ZoomOut works on", M(zoomout_samples)));
    f.push_back(BoolField("restrict_to_parts", "ConvertMap searches parts in their partner part",
                          M(restrict_to_parts)));
    f.push_back(BoolField("separate_parts.enabled",
                          "map dropped pieces (eyes, teeth, isolated vertices) by the local mirror",
                          M(separate_parts.enabled)));
    f.push_back(DoubleField("separate_parts.cluster_radius",
                            "x eps: grid cell that links dropped vertices into clusters",
                            M(separate_parts.cluster_radius)));
    f.push_back(DoubleField("separate_parts.anchor_radius",
                            "x eps: body vertices around a cluster that fit its mirror",
                            M(separate_parts.anchor_radius)));
    f.push_back(IntField("separate_parts.min_anchors", "at least this many body vertices",
                         M(separate_parts.min_anchors)));
    f.push_back(IntField("separate_parts.icp_iterations",
                         "rigid ICP steps of a placed cluster onto the dropped vertices",
                         M(separate_parts.icp_iterations)));
    f.push_back(BoolField("retry_unreliable",
                          "confidence < 0.5: run again with a relaxed D_iso bound, keep the better",
                          M(retry_unreliable)));
    f.push_back(DoubleField("retry_distortion_factor",
                            "the retry's pairs.max_mean_distortion factor",
                            M(retry_distortion_factor)));
    f.push_back(IntField("num_threads", "threads for independent stages", M(num_threads)));
    const DetectOptions defaults;
    for (auto& x : f) x.info.default_value = x.get(defaults);
    return f;
  }();
  return fields;
}

#undef M

const Field& Find(const std::string& name) {
  for (const auto& f : Fields())
    if (f.info.name == name) return f;
  throw Error(name, "unknown option (see pcofm detect --list-options)");
}

void ApplyJson(const json& j, const std::string& prefix, DetectOptions* o) {
  if (!j.is_object()) throw Error(prefix.empty() ? "options" : prefix, "expected an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
    const json& v = it.value();
    if (v.is_object()) {
      ApplyJson(v, name, o);
    } else if (v.is_string()) {
      SetDetectOption(o, name, v.get<std::string>());
    } else if (v.is_boolean()) {
      SetDetectOption(o, name, v.get<bool>() ? "true" : "false");
    } else if (v.is_number_integer()) {
      SetDetectOption(o, name, std::to_string(v.get<long long>()));
    } else if (v.is_number()) {
      SetDetectOption(o, name, FormatDouble(v.get<double>()));
    } else {
      throw Error(name, "unsupported value");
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
                            DetectOptions* options);

}  // namespace

std::vector<OptionInfo> ListDetectOptions() {
  std::vector<OptionInfo> out;
  for (const auto& f : Fields()) out.push_back(f.info);
  return out;
}

void SetDetectOption(DetectOptions* options, const std::string& name, const std::string& value) {
  try {
    Find(name).set(*options, Trim(value));
  } catch (const Error& e) {
    throw PrintableError(e);
  }
}

std::string GetDetectOption(const DetectOptions& options, const std::string& name) {
  return Find(name).get(options);
}

void ParseDetectOptions(const std::string& text, const std::string& name, bool yaml,
                        DetectOptions* options) {
  try {
    ParseDetectOptionsText(text, name, yaml, options);
  } catch (const Error& e) {
    throw PrintableError(e);
  }
}

namespace {

void ParseDetectOptionsText(const std::string& text, const std::string& name, bool yaml,
                            DetectOptions* options) {
  if (!yaml) {
    json j;
    try {
      j = json::parse(text);
    } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
      throw Error(name, std::string("invalid JSON: ") + e.what());
    }
    ApplyJson(j, "", options);
    return;
  }
  // YAML subset: "key: value" or "key:" opening a block indented by 2 more spaces.
  std::istringstream in(text);
  std::string line;
  std::vector<std::pair<int, std::string>> stack;  // (indent, prefix)
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    if (Trim(line).empty()) continue;
    if (line.find('\t') != std::string::npos)
      throw Error(name, "line " + std::to_string(line_no) + ": tabs are not allowed");
    const int indent = static_cast<int>(line.find_first_not_of(' '));
    const auto colon = line.find(':');
    if (colon == std::string::npos)
      throw Error(name, "line " + std::to_string(line_no) + ": expected 'name: value'");
    const std::string key = Trim(line.substr(0, colon));
    std::string value = Trim(line.substr(colon + 1));
    if (key.empty()) throw Error(name, "line " + std::to_string(line_no) + ": empty name");
    while (!stack.empty() && stack.back().first >= indent) stack.pop_back();
    const std::string prefix = stack.empty() ? "" : stack.back().second + ".";
    if (value.empty()) {
      stack.emplace_back(indent, prefix + key);
      continue;
    }
    if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') &&
        value.back() == value.front())
      value = value.substr(1, value.size() - 2);
    SetDetectOption(options, prefix + key, value);
  }
}

}  // namespace

void LoadDetectOptions(const std::string& path, DetectOptions* options) {
  const std::string text = ReadFileToString(path, 1 << 20);
  const bool yaml = path.size() >= 5 && (path.substr(path.size() - 5) == ".yaml" ||
                                         path.substr(path.size() - 4) == ".yml");
  ParseDetectOptions(text, path, yaml, options);
}

std::string DetectOptionsToJson(const DetectOptions& options, int indent) {
  json j = json::object();
  for (const auto& f : Fields()) {
    json* at = &j;
    std::string rest = f.info.name;
    for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
      at = &(*at)[rest.substr(0, dot)];
      rest = rest.substr(dot + 1);
    }
    (*at)[rest] = f.to_json(options);
  }
  return j.dump(indent);
}

}  // namespace pcofm
