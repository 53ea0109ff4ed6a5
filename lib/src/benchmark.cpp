#include "pcofm/benchmark.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>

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

}  // namespace pcofm
