#include "pcofm/tools/benchmark.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pcofm/error.h"

namespace pcofm {
namespace {

namespace fs = std::filesystem;

// "cat10" -> ("cat", 10); natural order by class, then number.
std::pair<std::string, long> SplitName(const std::string& name) {
  size_t i = name.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(name[i - 1]))) --i;
  const long num = i < name.size() ? std::stol(name.substr(i)) : -1;
  return {name.substr(0, i), num};
}

}  // namespace

std::vector<BenchmarkShape> ListBenchmarkShapes(const std::string& data_dir,
                                                const std::string& dataset,
                                                const std::string& ground_truth) {
  if (dataset != "tosca" && dataset != "scape")
    throw Error("--dataset", "expected tosca or scape, got '" + dataset + "'");
  if (ground_truth != "u" && ground_truth != "kim")
    throw Error("--gt", "expected u or kim, got '" + ground_truth + "'");
  if (dataset == "scape" && ground_truth == "u")
    throw Error("--gt", "the augmented benchmark U exists for TOSCA only");
  const fs::path dir = fs::path(data_dir) / dataset;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(dir.string(), "no such directory");
  std::vector<BenchmarkShape> shapes;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string file = entry.path().filename().string();
    std::string stem;
    for (const char* ext : {".off.xz", ".off"})
      if (file.size() > std::strlen(ext) &&
          file.compare(file.size() - std::strlen(ext), std::string::npos, ext) == 0) {
        stem = file.substr(0, file.size() - std::strlen(ext));
        break;
      }
    if (stem.empty()) continue;
    BenchmarkShape s;
    s.name = stem;
    s.mesh_path = entry.path().string();
    if (dataset == "scape") {
      s.shape_class = "scape";
      s.pairs_path = (dir / "kim.pairs").string();
    } else {
      s.shape_class = SplitName(stem).first;
      s.pairs_path =
          (dir / (ground_truth == "u" ? "symmetry" : "kim") / (s.shape_class + ".pairs")).string();
    }
    if (!fs::exists(s.pairs_path, ec)) continue;
    // A plain .off next to the .off.xz: keep one.
    if (std::any_of(shapes.begin(), shapes.end(),
                    [&](const BenchmarkShape& o) { return o.name == s.name; }))
      continue;
    shapes.push_back(std::move(s));
  }
  if (ec) throw Error(dir.string(), ec.message());
  if (shapes.empty()) throw Error(dir.string(), "no meshes with ground truth found");
  std::sort(shapes.begin(), shapes.end(), [](const BenchmarkShape& a, const BenchmarkShape& b) {
    return SplitName(a.name) < SplitName(b.name);
  });
  return shapes;
}

namespace {

std::string Trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

// One CSV line: fields split at commas, double quotes ("" inside) honoured, spaces
// around unquoted fields trimmed.
std::vector<std::string> CsvFields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false, was_quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = was_quoted = true;
    } else if (c == ',') {
      out.push_back(was_quoted ? cur : Trim(cur));
      cur.clear();
      was_quoted = false;
    } else {
      cur += c;
    }
  }
  out.push_back(was_quoted ? cur : Trim(cur));
  return out;
}

std::string MeshStem(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  auto lower = name;
  for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (lower.size() > 3 && lower.compare(lower.size() - 3, 3, ".xz") == 0)
    name.resize(name.size() - 3);
  const auto dot = name.rfind('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

}  // namespace

std::vector<BenchmarkShape> ReadBenchmarkManifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path, "cannot open the manifest");
  const fs::path base = fs::path(path).parent_path();
  auto resolve = [&](const std::string& p) {
    return fs::path(p).is_absolute() || base.empty() ? p : (base / p).string();
  };
  int col_mesh = -1, col_pairs = -1, col_class = -1;
  size_t columns = 0;
  std::vector<BenchmarkShape> shapes;
  int lineno = 0;
  for (std::string line; std::getline(in, line);) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(lineno);
    const std::vector<std::string> f = CsvFields(line);
    if (columns == 0) {
      for (size_t i = 0; i < f.size(); ++i) {
        if (f[i] == "mesh") col_mesh = static_cast<int>(i);
        if (f[i] == "pairs") col_pairs = static_cast<int>(i);
        if (f[i] == "class") col_class = static_cast<int>(i);
      }
      if (col_mesh < 0 || col_pairs < 0)
        throw Error(where,
                    "the header must name the columns mesh and pairs (and optionally class)");
      columns = f.size();
      continue;
    }
    if (f.size() != columns)
      throw Error(where, "expected " + std::to_string(columns) + " fields, got " +
                             std::to_string(f.size()));
    BenchmarkShape s;
    s.mesh_path = resolve(f[static_cast<size_t>(col_mesh)]);
    s.pairs_path = resolve(f[static_cast<size_t>(col_pairs)]);
    s.shape_class = col_class >= 0 ? f[static_cast<size_t>(col_class)] : "all";
    s.name = MeshStem(s.mesh_path);
    if (s.name.empty() || s.shape_class.empty()) throw Error(where, "empty mesh or class field");
    std::error_code ec;
    if (!fs::is_regular_file(s.mesh_path, ec)) throw Error(where, "no mesh file " + s.mesh_path);
    if (!fs::is_regular_file(s.pairs_path, ec)) throw Error(where, "no pairs file " + s.pairs_path);
    for (const auto& o : shapes)
      if (o.name == s.name)
        throw Error(where, "a second shape named '" + s.name + "' (" + o.mesh_path + ", " +
                               s.mesh_path + "): results are stored by name");
    shapes.push_back(std::move(s));
  }
  if (columns == 0) throw Error(path, "empty manifest (expected a header mesh,pairs,class)");
  if (shapes.empty()) throw Error(path, "no shapes listed");
  return shapes;
}

}  // namespace pcofm
