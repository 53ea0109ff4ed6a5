// pcofm/tools/benchmark.h - the TOSCA and SCAPE symmetry benchmarks, and any other data set
// listed in a manifest, as files.
//
// Layout read (see ../shared/data/README.md of the project's benchmark data):
//   DIR/tosca/<class><pose>.off.xz      80 meshes in 9 classes
//   DIR/tosca/symmetry/<class>.pairs    augmented benchmark U: 200 pairs "u u'" per class
//                                       (no gorilla: it has no undeformed pose)
//   DIR/tosca/kim/<class>.pairs         Kim et al.'s manual symmetric points
//   DIR/scape/mesh<nnn>.off.xz          71 meshes of one class
//   DIR/scape/kim.pairs                 Kim et al.'s points for SCAPE
// Within a class every pose shares the vertex numbering, so one pairs file
// serves every pose. Shapes are listed in natural order (cat2 before cat10).
#pragma once

#include <string>
#include <vector>

namespace pcofm {

struct BenchmarkShape {
  std::string name;         // "cat10", "mesh007"
  std::string shape_class;  // "cat", "scape"
  std::string mesh_path;
  std::string pairs_path;  // ground truth for this shape
};

// dataset: "tosca" or "scape"; ground_truth: "u" (TOSCA only) or "kim". Shapes
// whose class has no ground-truth file are skipped (gorilla under "u").
// \throw pcofm::Error(path, problem) if the directory or its files are missing.
std::vector<BenchmarkShape> ListBenchmarkShapes(const std::string& data_dir,
                                                const std::string& dataset,
                                                const std::string& ground_truth);

// Any data set with ground-truth pairs, from a CSV manifest: a header naming the
// columns mesh, pairs and (optional) class, in any order, then one row per shape
// (the mesh file, its pairs file "u u'" per line, its class; paths relative to the
// manifest's directory unless absolute). Shape names are the mesh files' stems
// ("scan_07" for scans/scan_07.ply.xz); without a class column the class is "all".
// Blank lines and lines starting with # are skipped; fields may be double-quoted.
// \throw pcofm::Error(path or "path:line", problem) for a missing column, a row with
//        the wrong number of fields, a missing file or two shapes with one name.
std::vector<BenchmarkShape> ReadBenchmarkManifest(const std::string& path);

}  // namespace pcofm
