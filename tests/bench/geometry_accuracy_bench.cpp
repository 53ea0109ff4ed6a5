// Accuracy of the geometry defaults against their references, on benchmark meshes.
//   build/bin/geometry_accuracy_bench            (about 10 minutes on 2 cores)
// Not a speed benchmark: each case runs once and reports its errors as counters.
//  - BM_GeodesicAccuracy/<mesh>: mean |d - d_exact| / mean d_exact from one source
//    (vertex 100 and vertex 2000, averaged), exact = CGAL Surface_mesh_shortest_path,
//    for Dijkstra, the heat method with and without intrinsic Delaunay, with
//    t = (mean edge)^2 (Crane's and CGAL's convention) or t = (RMS edge)^2 (ours),
//    and CGAL's Heat_method_3 in both modes.
//  - BM_SdfFidelity: the sampled SDF against CGAL's sdf_values (25 rays, every face,
//    bilateral post-processing) on michael0: correlation, mean |difference|, and the
//    paper's eps_SDF (4-means of SDF, minimum of the top cluster) for both.
// Meshes come from $PCOFM_DATA_DIR (default /work/shared/data).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "pcofm/geometry/geodesics.h"
#include "pcofm/geometry/sdf.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/mesh/mesh_validation.h"

namespace {

std::string DataFile(const std::string& name) {
  const char* env = std::getenv("PCOFM_DATA_DIR");
  return std::string(env ? env : "/work/shared/data") + "/" + name + ".off.xz";
}

void GeodesicAccuracy(benchmark::State& state, const std::string& name) {
  const std::string path = DataFile(name);
  if (!std::ifstream(path).good()) return state.SkipWithError("no benchmark data");
  const pcofm::Mesh m = pcofm::CleanMesh(pcofm::LoadMesh(path), path).mesh;
  // Mean and RMS edge length (over face corners).
  double sum = 0, sum2 = 0;
  for (int t = 0; t < m.num_faces(); ++t)
    for (int c = 0; c < 3; ++c) {
      const double l = (m.V.row(m.F(t, c)) - m.V.row(m.F(t, (c + 1) % 3))).norm();
      sum += l;
      sum2 += l * l;
    }
  const double mean = sum / (3.0 * m.num_faces()), rms = std::sqrt(sum2 / (3.0 * m.num_faces()));
  const double mean_factor = (mean / rms) * (mean / rms);  // t = mean^2 expressed in rms^2

  struct Case {
    const char* name;
    bool idt;
    double factor;
    pcofm::HeatBackend backend;
  };
  const Case cases[] = {
      {"heat_direct_mean", false, mean_factor, pcofm::HeatBackend::kPcofm},
      {"heat_idt_mean", true, mean_factor, pcofm::HeatBackend::kPcofm},
      {"heat_direct_rms", false, 1.0, pcofm::HeatBackend::kPcofm},
      {"heat_idt_rms(default)", true, 1.0, pcofm::HeatBackend::kPcofm},
      {"cgal_direct", false, 1.0, pcofm::HeatBackend::kCgal},
      {"cgal_idt", true, 1.0, pcofm::HeatBackend::kCgal},
  };
  std::vector<double> err(std::size(cases), 0.0);
  double err_dijkstra = 0;
  const std::vector<int> sources = {100, 2000};
  for (auto _ : state) {
    for (int s : sources) {
      const Eigen::VectorXd exact = pcofm::ExactGeodesicDistances(m.V, m.F, {s}).col(0);
      auto rel = [&](const Eigen::VectorXd& d) {
        return (d - exact).cwiseAbs().mean() / exact.mean() / sources.size();
      };
      err_dijkstra += rel(pcofm::DijkstraDistances(m.V, m.F, {s}));
      for (size_t c = 0; c < std::size(cases); ++c) {
        pcofm::HeatGeodesicsOptions o;
        o.intrinsic_delaunay = cases[c].idt;
        o.time_factor = cases[c].factor;
        o.backend = cases[c].backend;
        err[c] += rel(pcofm::HeatGeodesicDistance(m.V, m.F, {s}, o));
      }
    }
  }
  state.counters["dijkstra"] = err_dijkstra;
  for (size_t c = 0; c < std::size(cases); ++c) state.counters[cases[c].name] = err[c];
  state.counters["rms/mean_edge"] = rms / mean;
}

#define GEODESIC_CASE(id, mesh)                                                     \
  void BM_GeodesicAccuracy_##id(benchmark::State& s) { GeodesicAccuracy(s, mesh); } \
  BENCHMARK(BM_GeodesicAccuracy_##id)->Iterations(1)->Unit(benchmark::kSecond)

GEODESIC_CASE(wolf0, "tosca/wolf0");
GEODESIC_CASE(centaur0, "tosca/centaur0");
GEODESIC_CASE(horse0, "tosca/horse0");
GEODESIC_CASE(cat0, "tosca/cat0");
GEODESIC_CASE(dog0, "tosca/dog0");
GEODESIC_CASE(david0, "tosca/david0");
GEODESIC_CASE(michael0, "tosca/michael0");
GEODESIC_CASE(victoria0, "tosca/victoria0");
GEODESIC_CASE(scape000, "scape/mesh000");
GEODESIC_CASE(scape010, "scape/mesh010");

// eps_SDF of the paper: 1D k-means (4 clusters, Lloyd from the octile midpoints),
// the minimum value of the cluster with the largest centre.
double EpsSdf(const Eigen::VectorXd& sdf) {
  std::vector<double> v(sdf.data(), sdf.data() + sdf.size());
  std::sort(v.begin(), v.end());
  double c[4];
  for (int i = 0; i < 4; ++i) c[i] = v[(2 * i + 1) * v.size() / 8];
  std::vector<int> label(v.size());
  for (int it = 0; it < 100; ++it) {
    double s[4] = {0, 0, 0, 0}, n[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < v.size(); ++i) {
      int b = 0;
      for (int k = 1; k < 4; ++k)
        if (std::abs(v[i] - c[k]) < std::abs(v[i] - c[b])) b = k;
      label[i] = b;
      s[b] += v[i];
      n[b] += 1;
    }
    for (int k = 0; k < 4; ++k)
      if (n[k] > 0) c[k] = s[k] / n[k];
  }
  const int top = static_cast<int>(std::max_element(c, c + 4) - c);
  double lo = 1e300;
  for (size_t i = 0; i < v.size(); ++i)
    if (label[i] == top) lo = std::min(lo, v[i]);
  return lo;
}

void BM_SdfFidelity(benchmark::State& state) {
  const std::string path = DataFile("tosca/michael0");
  if (!std::ifstream(path).good()) return state.SkipWithError("no benchmark data");
  static const pcofm::Mesh m = pcofm::LoadMesh(path);
  static const Eigen::VectorXd ref = [] {
    pcofm::SdfOptions ref_options;
    ref_options.max_samples = 0;
    ref_options.num_rays = 25;
    return pcofm::ShapeDiameterFunction(m.V, m.F, ref_options);
  }();
  pcofm::SdfOptions o;
  o.max_samples = static_cast<int>(state.range(0));
  o.num_rays = static_cast<int>(state.range(1));
  Eigen::VectorXd sdf;
  for (auto _ : state) sdf = pcofm::ShapeDiameterFunction(m.V, m.F, o);
  const Eigen::VectorXd a = ref.array() - ref.mean(), b = sdf.array() - sdf.mean();
  state.counters["corr"] = a.dot(b) / (a.norm() * b.norm());
  state.counters["mean_abs"] = (sdf - ref).cwiseAbs().mean();
  state.counters["eps_sdf"] = EpsSdf(sdf);
  state.counters["eps_sdf_cgal"] = EpsSdf(ref);
}
BENCHMARK(BM_SdfFidelity)
    ->ArgNames({"samples", "rays"})
    ->Args({16000, 10})
    ->Args({8000, 10})
    ->Args({16000, 5})
    ->Args({32000, 10})
    ->Args({4000, 10})
    ->Args({2000, 10})
    ->Args({1000, 10})
    ->Args({4000, 5})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
