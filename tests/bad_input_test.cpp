// The bad-input battery (issue 6): files written by the test, each given to
// `pcofm detect` and `pcofm info` and to the library (LoadMesh, DetectSymmetry).
// Each input either works, and detect says on stderr what it repaired, or fails
// with exit status 1 and one line "pcofm: FILE: problem", leaving no output file.
// mesh_io_test and mesh_validation_test check the exact messages of the readers
// and of CleanMesh; this battery checks the contract at every entry point.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pcofm/error.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/symmetry/pipeline.h"
#include "support/mesh_fixtures.h"
#include "support/test_shapes.h"
#include "support/testing.h"

namespace pcofm {
namespace {

using ::testing::HasSubstr;
using testing::RunCommand;
using testing::TempDir;

const std::string kCli = PCOFM_CLI;
// Small options: the battery is about the contract, not the answer.
const std::string kSmall =
    " --set basis.k=20 --set agd.num_sources=30 --set zoomout_start_k=10 --set hypothesis_k=15";

DetectOptions SmallOptions() {
  DetectOptions o;
  o.basis.k = 20;
  o.agd.num_sources = 30;
  o.zoomout_start_k = 10;
  o.hypothesis_k = 15;
  return o;
}

// OFF text for any V and F (no checks: the point is to write broken files).
std::string Off(const Eigen::MatrixXd& V, const std::vector<std::vector<long long>>& faces) {
  std::ostringstream os;
  os.precision(17);
  os << "OFF\n" << V.rows() << ' ' << faces.size() << " 0\n";
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    os << V(i, 0) << ' ' << V(i, 1) << ' ' << V(i, 2) << '\n';
  for (const auto& f : faces) {
    os << f.size();
    for (long long v : f) os << ' ' << v;
    os << '\n';
  }
  return os.str();
}

std::vector<std::vector<long long>> Faces(const Eigen::MatrixXi& F) {
  std::vector<std::vector<long long>> out;
  for (Eigen::Index f = 0; f < F.rows(); ++f) out.push_back({F(f, 0), F(f, 1), F(f, 2)});
  return out;
}

// The base of the repair cases: a small closed ellipsoid (642 vertices).
Mesh Base() { return testing::Ellipsoid(3, 1.0, 0.7, 0.5); }

Eigen::MatrixXd AppendRows(const Eigen::MatrixXd& V, const Eigen::MatrixXd& extra) {
  Eigen::MatrixXd out(V.rows() + extra.rows(), 3);
  out << V, extra;
  return out;
}

// Removes the two ends of an edge joining a valence-5 and a valence-6 vertex
// and covers the hole with one 7-gon (the isolated ends stay in the file).
std::string WithHeptagon(const Mesh& m) {
  std::vector<int> valence(m.num_vertices(), 0);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) ++valence[m.F(f, c)];
  int u = -1, w = -1;
  for (Eigen::Index f = 0; f < m.F.rows() && u < 0; ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = m.F(f, c), b = m.F(f, (c + 1) % 3);
      if (valence[a] == 5 && valence[b] == 6) u = a, w = b;
    }
  EXPECT_GE(u, 0);
  std::vector<std::vector<long long>> faces;
  std::map<int, int> next;  // boundary of the removed patch, in face order
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    if (a != u && b != u && c != u && a != w && b != w && c != w) {
      faces.push_back({a, b, c});
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int p = m.F(f, k), q = m.F(f, (k + 1) % 3);
      if (p != u && p != w && q != u && q != w) next[p] = q;
    }
  }
  EXPECT_EQ(next.size(), 7u);
  std::vector<long long> polygon;
  for (int v = next.begin()->first; polygon.size() < next.size(); v = next[v]) polygon.push_back(v);
  faces.push_back(polygon);
  return Off(m.V, faces);
}

enum class Expect { kWorks, kFails };

struct Case {
  std::string file;      // name in the temporary directory
  std::string contents;  // written as is (binary)
  Expect expect;
  std::string message;       // kFails: in the error line; kWorks: in detect's stderr ("" = any)
  bool run_pipeline = true;  // kWorks: also run DetectSymmetry through the library
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  auto fail = [&](std::string file, std::string contents, std::string message) {
    cases.push_back({std::move(file), std::move(contents), Expect::kFails, std::move(message)});
  };
  auto work = [&](std::string file, std::string contents, std::string message) {
    cases.push_back({std::move(file), std::move(contents), Expect::kWorks, std::move(message)});
  };

  // Files the readers reject.
  fail("empty.off", "", "empty file");
  fail("empty.ply", "", "empty file");
  std::string junk;
  for (int i = 0; i < 4096; ++i) junk += static_cast<char>((i * 2654435761u) >> 13);
  fail("junk.off", junk, "");
  fail("junk.obj", junk, "");
  fail("junk.ply", junk, "");
  fail("junk.stl", std::string(30, '\x07'), "");
  fail("header.off", "OFF\n", "header only");
  fail("header.ply",
       "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
       "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n",
       "");
  fail("counts.off", "OFF\n8 12 0\n0 0 0\n1 0 0\n0 1 0\n", "truncated");
  fail("counts_binary.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
       "property float y\nproperty float z\nelement face 10\n"
       "property list uchar int vertex_indices\nend_header\n" +
           std::string(24, '\0'),
       "");
  fail("counts.stl",
       std::string(80, ' ') + std::string("\x10\x00\x00\x00", 4) + std::string(50, 'x'), "");
  fail("huge.off", "OFF\n1000000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n", "");
  fail("huge.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
       "property float y\nproperty float z\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n" +
           std::string(64, '\0'),
       "");
  fail("huge.stl", std::string(80, ' ') + std::string("\xff\xff\xff\xff", 4), "");
  const Mesh base = Base();
  {
    Eigen::MatrixXd V = base.V;
    V(7, 1) = std::nan("");
    fail("nan.off", Off(V, Faces(base.F)), "non-finite");
    V(7, 1) = 0;
    V(9, 2) = std::numeric_limits<double>::infinity();
    fail("inf.off", Off(V, Faces(base.F)), "non-finite");
  }
  fail("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 1\nf 1 2 3\nf 1 2 4\n", "non-finite");
  fail("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 inf 1\nf 1 2 3\nf 1 2 4\n", "non-finite");
  {
    auto faces = Faces(base.F);
    faces[5][1] = -1;
    fail("negative_index.off", Off(base.V, faces), "");
    faces[5][1] = base.num_vertices();
    fail("index_out_of_range.off", Off(base.V, faces), "");
    faces[5][1] = 4000000000LL;
    fail("index_beyond_int.off", Off(base.V, faces), "");
    faces[5] = {0, 1};
    fail("face_with_2_indices.off", Off(base.V, faces), "");
  }
  fail("index_out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 5\n", "");
  fail("index_zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 0 1 2\n", "");

  // Files that parse; CleanMesh repairs them or the pipeline says why not.
  work("clean.off", Off(base.V, Faces(base.F)), "");
  work("face_with_7_indices.off", WithHeptagon(base), "removed 2 isolated vertices");
  {
    auto faces = Faces(base.F);
    for (int f = 0; f < 5; ++f) faces.push_back(faces[10 * f]);
    std::swap(faces[20][0], faces[20][1]);  // a copy with the other orientation
    faces.push_back({faces[20][1], faces[20][0], faces[20][2]});
    work("duplicate_faces.off", Off(base.V, faces), "removed 6 duplicate faces");
  }
  {
    // A zero-area face on an edge (a, b): a new vertex at its midpoint.
    const int a = base.F(3, 0), b = base.F(3, 1);
    const Eigen::MatrixXd V = AppendRows(base.V, (base.V.row(a) + base.V.row(b)) / 2);
    auto faces = Faces(base.F);
    faces.push_back({a, base.num_vertices(), b});
    faces.push_back({a, a, b});  // and one with a repeated corner
    work("zero_area_faces.off", Off(V, faces), "removed 2 degenerate faces");
  }
  {
    // A third face on an edge: a non-manifold edge, which CleanMesh cannot repair.
    const int a = base.F(3, 0), b = base.F(3, 1);
    const Eigen::MatrixXd V = AppendRows(base.V, Eigen::RowVector3d(3, 3, 3));
    auto faces = Faces(base.F);
    faces.push_back({a, b, base.num_vertices()});
    fail("non_manifold_edge.off", Off(V, faces), "non-manifold edge");
  }
  {
    // A small tetrahedron hanging from vertex 0: a non-manifold vertex, then two components.
    const Eigen::RowVector3d p = base.V.row(0);
    Eigen::MatrixXd extra(3, 3);
    extra << p + Eigen::RowVector3d(0.1, 0, 0), p + Eigen::RowVector3d(0.1, 0.1, 0),
        p + Eigen::RowVector3d(0.1, 0, 0.1);
    const Eigen::MatrixXd V = AppendRows(base.V, extra);
    const long long n = base.num_vertices();
    auto faces = Faces(base.F);
    for (const auto& f : std::vector<std::vector<long long>>{
             {0, n, n + 1}, {0, n + 2, n}, {0, n + 1, n + 2}, {n, n + 2, n + 1}})
      faces.push_back(f);
    work("non_manifold_vertex.off", Off(V, faces), "split 1 non-manifold vertex");
  }
  {
    Eigen::MatrixXd extra(3, 3);
    extra << 5, 5, 5, 6, 5, 5, 5, 6, 5;
    work("isolated_vertices.off", Off(AppendRows(base.V, extra), Faces(base.F)),
         "removed 3 isolated vertices");
  }
  {
    auto faces = Faces(base.F);
    for (int f = 0; f < 40; f += 4) std::swap(faces[f][0], faces[f][1]);
    work("inconsistent_orientation.off", Off(base.V, faces), "to make the orientation consistent");
    auto inward = Faces(base.F);
    for (auto& f : inward) std::swap(f[0], f[1]);
    work("inward_orientation.off", Off(base.V, inward), "to face outwards");
  }
  {
    // An open surface: the faces above z = 0.35 removed.
    std::vector<std::vector<long long>> faces;
    for (Eigen::Index f = 0; f < base.F.rows(); ++f) {
      double z = 0;
      for (int c = 0; c < 3; ++c) z += base.V(base.F(f, c), 2) / 3;
      if (z < 0.35) faces.push_back({base.F(f, 0), base.F(f, 1), base.F(f, 2)});
    }
    work("boundary.off", Off(base.V, faces), "isolated vertices");
  }
  {
    Mesh small = testing::Ellipsoid(2, 0.3, 0.2, 0.2);
    small.V.rowwise() += Eigen::RowVector3d(4, 0, 0);
    const Mesh both = testing::Concat(base, testing::Concat(small, testing::Tetrahedron(0.2)));
    work("components.off", Off(both.V, Faces(both.F)), "kept the largest of 3 components");
  }
  {
    const Mesh t = testing::Tetrahedron(1.0);
    fail("tetrahedron.off", Off(t.V, Faces(t.F)), "too small: 4 vertices");
  }
  {
    Mesh flat = base;
    flat.V.col(2) *= 1e-4;  // a 2 x 1.4 x 0.0001 pancake
    work("flat.off", Off(flat.V, Faces(flat.F)), "");
    flat.V.col(2).setZero();  // a doubly covered disc: every face pairs with a mirror
    work("flat_zero_thickness.off", Off(flat.V, Faces(flat.F)), "");
  }
  return cases;
}

struct CliRun {
  int status = -1;
  std::string out, err;
};

CliRun Cli(const std::string& args) {
  CliRun r;
  r.status = RunCommand(kCli + " " + args, &r.out, &r.err);
  return r;
}

// Exactly one line, "pcofm: SUBJECT: problem", naming `subject`.
::testing::AssertionResult OneErrorLine(const std::string& err, const std::string& subject,
                                        const std::string& message) {
  if (std::count(err.begin(), err.end(), '\n') != 1 || err.back() != '\n')
    return ::testing::AssertionFailure() << "not one line: " << err;
  if (err.rfind("pcofm: " + subject + ": ", 0) != 0)
    return ::testing::AssertionFailure() << "does not name " << subject << ": " << err;
  if (err.find(message) == std::string::npos)
    return ::testing::AssertionFailure() << "no '" << message << "' in: " << err;
  return ::testing::AssertionSuccess();
}

bool Exists(const std::string& p) { return std::filesystem::exists(p); }

// `pcofm detect`, `pcofm info` and LoadMesh + DetectSymmetry on one case.
void Check(const TempDir& dir, const Case& c) {
  SCOPED_TRACE(c.file);
  const std::string mesh = dir.File(c.file);
  testing::WriteFile(mesh, c.contents);
  const std::string out = dir.File(c.file + ".out");
  std::filesystem::create_directory(out);
  const std::string map = out + "/map.txt", ply = out + "/map.ply", report = out + "/r.json";
  const std::string outputs = " --out-map " + map + " --out-ply " + ply + " --report " + report;

  const CliRun detect = Cli("detect --quiet " + mesh + outputs + kSmall);
  const CliRun info = Cli("info " + mesh);
  // Library: the loader names the file; DetectSymmetry throws or answers.
  std::string lib_error;
  Mesh loaded;
  try {
    loaded = LoadMesh(mesh);
  } catch (const Error& e) {
    lib_error = e.what();
    EXPECT_EQ(e.subject(), mesh);
  }
  if (c.expect == Expect::kFails) {
    EXPECT_EQ(detect.status, 1) << detect.err;
    EXPECT_TRUE(OneErrorLine(detect.err, mesh, c.message));
    EXPECT_FALSE(Exists(map) || Exists(ply) || Exists(report));
    EXPECT_TRUE(std::filesystem::is_empty(out)) << "temporary files left behind";
    if (!lib_error.empty()) {
      // A file the readers reject: info fails the same way.
      EXPECT_EQ(info.status, 1) << info.err;
      EXPECT_TRUE(OneErrorLine(info.err, mesh, c.message));
      EXPECT_THAT(lib_error, HasSubstr(c.message));
      EXPECT_EQ(lib_error.find('\n'), std::string::npos);
    } else {
      // A file that parses but cannot be used: info reports it and succeeds,
      // the library's DetectSymmetry throws.
      EXPECT_EQ(info.status, 0) << info.err;
      try {
        DetectSymmetry(loaded, SmallOptions());
        ADD_FAILURE() << "DetectSymmetry accepted " << c.file;
      } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr(c.message));
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      }
    }
    return;
  }
  EXPECT_TRUE(detect.status == 0 || detect.status == 3) << detect.status << ": " << detect.err;
  EXPECT_THAT(detect.err, HasSubstr(c.message));
  if (!c.message.empty()) {
    EXPECT_THAT(detect.err, HasSubstr("pcofm: " + mesh + ": repaired: "));
  }
  EXPECT_TRUE(Exists(map) && Exists(ply) && Exists(report));
  EXPECT_EQ(info.status, 0) << info.err;
  ASSERT_TRUE(lib_error.empty()) << lib_error;
  if (!c.run_pipeline) return;
  const SymmetryResult r = DetectSymmetry(loaded, SmallOptions());
  ASSERT_EQ(static_cast<int>(r.vertex_map.size()), loaded.num_vertices());
  for (int v : r.vertex_map) ASSERT_TRUE(v >= 0 && v < loaded.num_vertices());
  EXPECT_TRUE(r.confidence >= 0 && r.confidence <= 1) << r.confidence;
  if (!c.message.empty()) {
    std::string repairs;
    for (const auto& s : r.repairs) repairs += s + "; ";
    EXPECT_THAT(repairs, HasSubstr(c.message));
  }
}

class BadInput : public ::testing::TestWithParam<int> {};

TEST_P(BadInput, WorksOrFailsWithOneLine) {
  static const std::vector<Case> cases = Cases();
  TempDir dir;
  Check(dir, cases[GetParam()]);
}

INSTANTIATE_TEST_SUITE_P(Battery, BadInput, ::testing::Range(0, static_cast<int>(Cases().size())),
                         [](const ::testing::TestParamInfo<int>& info) {
                           static const std::vector<Case> cases = Cases();
                           std::string name = cases[info.param].file;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

// Paths that are not mesh files.
TEST(BadInputPaths, DirectoryMissingAndUnreadable) {
  TempDir dir;
  testing::WriteFile(dir.File("plain.off"), "x");
  std::filesystem::create_symlink(dir.File("nowhere.off"), dir.File("dangling.off"));
  std::vector<std::pair<std::string, std::string>> paths = {
      {dir.path(), "is a directory"},
      {dir.File("missing.off"), "no such file"},
      {dir.File("plain.off") + "/under.off", ""},
      {dir.File("dangling.off"), "no such file"},
  };
  if (::geteuid() != 0) {  // root reads anything
    testing::WriteFile(dir.File("secret.off"), "OFF\n");
    std::filesystem::permissions(dir.File("secret.off"), std::filesystem::perms::none);
    paths.emplace_back(dir.File("secret.off"), "permission denied");
  }
  const std::string out = dir.File("out");
  std::filesystem::create_directory(out);
  for (const auto& [path, message] : paths) {
    SCOPED_TRACE(path);
    const CliRun detect =
        Cli("detect " + path + " --out-map " + out + "/m.txt --report " + out + "/r.json" + kSmall);
    EXPECT_EQ(detect.status, 1);
    EXPECT_TRUE(OneErrorLine(detect.err, path, message));
    const CliRun info = Cli("info " + path);
    EXPECT_EQ(info.status, 1);
    EXPECT_TRUE(OneErrorLine(info.err, path, message));
    EXPECT_THROW(LoadMesh(path), Error);
    EXPECT_TRUE(std::filesystem::is_empty(out));
  }
}

// An output in a missing directory fails before the work, and the other
// outputs are not written either.
TEST(BadInputPaths, OutputInAMissingDirectory) {
  TempDir dir;
  const std::string mesh = dir.File("m.off");
  testing::WriteFile(mesh, Off(Base().V, Faces(Base().F)));
  const std::string out = dir.File("out");
  std::filesystem::create_directory(out);
  const std::string missing = dir.File("missing/map.ply");
  for (const std::string& args :
       {" --out-map " + out + "/m.txt --out-ply " + missing + " --report " + out + "/r.json",
        " --report " + out + "/r.json --out-map " + missing,
        " --out-map " + out + "/m.txt --report " + dir.File("missing/r.json"),
        " --out-map " + out,  // a directory as the output
        " --out-pairs " + mesh + "/p.txt",
        " --out-map " + out + "/m.txt --out-map-all " + mesh}) {  // a file as the directory
    SCOPED_TRACE(args);
    const CliRun detect = Cli("detect " + mesh + args + kSmall);
    EXPECT_EQ(detect.status, 1);
    EXPECT_EQ(std::count(detect.err.begin(), detect.err.end(), '\n'), 1) << detect.err;
    EXPECT_THAT(detect.err,
                ::testing::AnyOf(HasSubstr("does not exist"), HasSubstr("is a directory"),
                                 HasSubstr("is not a directory")));
    // Failed before loading: no progress lines.
    EXPECT_THAT(detect.err, ::testing::Not(HasSubstr("vertices")));
    EXPECT_TRUE(std::filesystem::is_empty(out));
    EXPECT_FALSE(Exists(dir.File("missing")));
  }
}

// --max-symmetries outside [1, 16] is refused before any work, naming the flag.
TEST(BadInputPaths, MaxSymmetriesOutOfRange) {
  TempDir dir;
  const std::string mesh = dir.File("m.off");
  testing::WriteFile(mesh, Off(Base().V, Faces(Base().F)));
  for (const char* n : {"0", "17"}) {
    const CliRun detect =
        Cli("detect " + mesh + " --max-symmetries " + n + " --out-map " + dir.File("m.txt"));
    EXPECT_EQ(detect.status, 1) << n;
    EXPECT_TRUE(OneErrorLine(detect.err, "--max-symmetries", "must be in [1, 16]")) << detect.err;
    EXPECT_FALSE(Exists(dir.File("m.txt")));
  }
}

// The library's entry point takes arrays, not files: bad arrays are one-line errors.
TEST(BadInputLibrary, DetectSymmetryRejectsBadArrays) {
  const Mesh base = Base();
  std::vector<std::pair<Mesh, std::string>> meshes;
  Mesh m = base;
  m.V(3, 0) = std::nan("");
  meshes.emplace_back(m, "non-finite");
  m = base;
  m.F(2, 1) = -5;
  meshes.emplace_back(m, "");
  m = base;
  m.F(2, 1) = base.num_vertices() + 7;
  meshes.emplace_back(m, "");
  m = base;
  m.F.resize(0, 3);
  meshes.emplace_back(m, "");
  m = base;
  m.V.resize(0, 3);
  meshes.emplace_back(m, "");
  m = base;
  m.V = Eigen::MatrixXd::Zero(base.num_vertices(), 3);  // every face has zero area
  meshes.emplace_back(m, "");
  for (const auto& [mesh, message] : meshes) {
    try {
      DetectSymmetry(mesh, SmallOptions());
      ADD_FAILURE() << "accepted: " << message;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace pcofm
