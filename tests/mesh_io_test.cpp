#include "pcofm/mesh/mesh_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pcofm/error.h"
#include "pcofm/tools/shapes.h"
#include "support/mesh_fixtures.h"
#include "support/testing.h"

namespace pcofm {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::TempDir;
using testing::UnitCube;

// ---- helpers ------------------------------------------------------------------

// Writes `contents` to a file called `name` and loads it. On failure returns the
// problem (after checking that the subject is the path and the message is one
// line); on success returns "" and the mesh in *out.
std::string TryLoad(const std::string& name, const std::string& contents,
                    const LoadOptions& options = {}, Mesh* out = nullptr,
                    Eigen::MatrixXd* colors = nullptr) {
  TempDir dir;
  const std::string path = dir.File(name);
  testing::WriteFile(path, contents);
  try {
    Mesh m = LoadMesh(path, options, colors);
    if (out) *out = std::move(m);
    return "";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), path);
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    EXPECT_FALSE(e.problem().empty());
    return e.problem();
  }
}

Mesh Load(const std::string& name, const std::string& contents, Eigen::MatrixXd* colors = nullptr,
          const LoadOptions& options = {}) {
  Mesh m;
  const std::string problem = TryLoad(name, contents, options, &m, colors);
  EXPECT_EQ(problem, "");
  return m;
}

std::string Str(double x) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

std::string OffText(const Mesh& m) {
  std::string s = "OFF\n" + std::to_string(m.V.rows()) + " " + std::to_string(m.F.rows()) + " 0\n";
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    s += Str(m.V(i, 0)) + " " + Str(m.V(i, 1)) + " " + Str(m.V(i, 2)) + "\n";
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    s += "3 " + std::to_string(m.F(f, 0)) + " " + std::to_string(m.F(f, 1)) + " " +
         std::to_string(m.F(f, 2)) + "\n";
  return s;
}

std::string ObjText(const Mesh& m) {
  std::string s;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    s += "v " + Str(m.V(i, 0)) + " " + Str(m.V(i, 1)) + " " + Str(m.V(i, 2)) + "\n";
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    s += "f " + std::to_string(m.F(f, 0) + 1) + " " + std::to_string(m.F(f, 1) + 1) + " " +
         std::to_string(m.F(f, 2) + 1) + "\n";
  return s;
}

// Appends binary values in either byte order.
class Bytes {
 public:
  explicit Bytes(bool big_endian = false) : big_(big_endian) {}
  template <typename T>
  Bytes& Put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    const std::uint16_t probe = 1;
    const bool host_big = *reinterpret_cast<const char*>(&probe) == 0;
    if (big_ != host_big) std::reverse(b, b + sizeof(T));
    s_.append(b, sizeof(T));
    return *this;
  }
  Bytes& Raw(const std::string& r) {
    s_ += r;
    return *this;
  }
  const std::string& str() const { return s_; }

 private:
  bool big_;
  std::string s_;
};

std::string BinaryStl(const Mesh& m, const std::string& header = "binary stl") {
  Bytes b;
  std::string h = header;
  h.resize(80, ' ');
  b.Raw(h).Put<std::uint32_t>(static_cast<std::uint32_t>(m.F.rows()));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) b.Put<float>(0.0f);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) b.Put<float>(static_cast<float>(m.V(m.F(f, c), k)));
    b.Put<std::uint16_t>(0);
  }
  return b.str();
}

std::string AsciiStl(const Mesh& m, Eigen::Index split_at = -1) {
  std::string s = "solid cube\n";
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    if (f == split_at) s += "endsolid cube\nSOLID second part\n";
    s += "  facet normal 0 0 1\n    outer loop\n";
    for (int c = 0; c < 3; ++c)
      s += "      vertex " + Str(static_cast<float>(m.V(m.F(f, c), 0))) + " " +
           Str(static_cast<float>(m.V(m.F(f, c), 1))) + " " +
           Str(static_cast<float>(m.V(m.F(f, c), 2))) + "\n";
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid cube\n";
}

// A sphere with full-precision coordinates, and colours.
Mesh Bumpy() {
  Mesh m = MakeIcosphere(2, 1.2345);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  for (Eigen::Index i = 0; i < m.V.size(); ++i) m.V.data()[i] += u(rng);
  m.V(0, 0) = 1e-300;
  m.V(1, 1) = -0.0;
  m.V(2, 2) = 123456789.123456789;
  return m;
}

Eigen::MatrixXd Colors(Eigen::Index n) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd c(n, 3);
  for (Eigen::Index i = 0; i < c.size(); ++i) c.data()[i] = u(rng);
  c(0, 0) = 0.0;
  c(0, 1) = 1.0;
  return c;
}

// ---- round trips -------------------------------------------------------------------

struct RoundTripCase {
  const char* extension;
  bool binary;
};

void PrintTo(const RoundTripCase& c, std::ostream* os) {
  *os << c.extension << (c.binary ? " binary" : "");
}

class RoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(RoundTrip, WriteThenReadGivesTheSameMesh) {
  const RoundTripCase c = GetParam();
  TempDir dir;
  const Mesh m = Bumpy();
  const Eigen::MatrixXd colors = Colors(m.V.rows());
  SaveOptions save;
  save.binary = c.binary;
  for (bool with_colors : {false, true}) {
    const std::string path = dir.File(std::string("mesh.") + c.extension);
    SaveMesh(path, m, with_colors ? colors : Eigen::MatrixXd(), save);
    Eigen::MatrixXd read_colors(1, 1);
    const Mesh back = LoadMesh(path, {}, &read_colors);
    EXPECT_TRUE(testing::Same(back.V, m.V)) << "coordinates must survive exactly";
    EXPECT_TRUE(testing::Same(back.F, m.F));
    if (!with_colors) {
      EXPECT_EQ(read_colors.size(), 0);
      continue;
    }
    ASSERT_EQ(read_colors.rows(), m.V.rows());
    ASSERT_EQ(read_colors.cols(), 3);
    EXPECT_LE((read_colors - colors).cwiseAbs().maxCoeff(), 0.5 / 255 + 1e-12);
  }
  // Nothing but the file itself is left in the directory.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

INSTANTIATE_TEST_SUITE_P(AllWriters, RoundTrip,
                         ::testing::Values(RoundTripCase{"off", false}, RoundTripCase{"obj", false},
                                           RoundTripCase{"ply", false}, RoundTripCase{"ply", true},
                                           RoundTripCase{"off.xz", false},
                                           RoundTripCase{"PLY.XZ", true}),
                         [](const auto& info) {
                           std::string n = info.param.extension;
                           std::replace(n.begin(), n.end(), '.', '_');
                           return n + (info.param.binary ? "_binary" : "");
                         });

TEST(RoundTrip, ObjColoursAreExact) {
  TempDir dir;
  const Mesh m = UnitCube();
  const Eigen::MatrixXd colors = Colors(8);
  SaveMesh(dir.File("c.obj"), m, colors);
  Eigen::MatrixXd back;
  LoadMesh(dir.File("c.obj"), {}, &back);
  EXPECT_TRUE(testing::Same(back, colors));
}

TEST(RoundTrip, StlBinaryAndAsciiWeldCorners) {
  const Mesh cube = UnitCube();
  for (const std::string& data :
       {BinaryStl(cube), BinaryStl(cube, "solid but binary"), AsciiStl(cube), AsciiStl(cube, 5)}) {
    const Mesh m = Load("cube.stl", data);
    // The cube's corners appear in the order 0, 2, 3, 1, 4, ... in its faces.
    EXPECT_EQ(m.num_vertices(), 8);
    ASSERT_EQ(m.num_faces(), 12);
    for (int f = 0; f < 12; ++f)
      for (int c = 0; c < 3; ++c)
        EXPECT_TRUE(testing::Same(m.V.row(m.F(f, c)), cube.V.row(cube.F(f, c))));
  }
}

TEST(RoundTrip, StlNegativeZeroIsZero) {
  Mesh cube = UnitCube();
  std::string data = BinaryStl(cube);
  // Face 0's first corner is vertex 0 = (0, 0, 0): write it as (-0, 0, -0).
  const float neg = -0.0f;
  std::memcpy(&data[84 + 12], &neg, 4);
  std::memcpy(&data[84 + 20], &neg, 4);
  EXPECT_EQ(Load("z.stl", data).num_vertices(), 8);
}

// ---- what each reader accepts ------------------------------------------------------

TEST(ReadOff, HeaderVariantsAndComments) {
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const Mesh ref = Load("t.off", "OFF\n4 4 0\n" + body);
  EXPECT_TRUE(testing::Same(ref.V, testing::Tetrahedron().V));
  EXPECT_TRUE(testing::Same(ref.F, testing::Tetrahedron().F));
  for (const std::string& text : std::vector<std::string>{
           "OFF 4 4 0\n" + body,  // counts on the header line
           "OFF\n4 4\n" + body,   // no edge count
           "# a comment\nOFF # header\n\n# more\n4 4 0 # counts\n" + body,  // comments
           "\xEF\xBB\xBFOFF\n4 4 0\n" + body,                               // byte-order mark
           "OFF\r\n4 4 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n3 0 2 1\r\n3 0 1 3\r\n3 0 3 "
           "2\r\n3 1 2 3\r\n",  // CRLF
           "OFF\n4 4 0\n0 0 0 # origin\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1 255 0 0\n3 0 1 3\n3 0 3 "
           "2\n3 1 2 3",  // inline comment, face colour, no final newline
           "NOFF\n4 4 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n0 0 1 0 0 1\n3 0 2 1\n3 0 1 "
           "3\n3 0 3 2\n3 1 2 3\n",  // normals
           "STOFF\n4 4 0\n0 0 0 0.5 0.5\n1 0 0 0 0\n0 1 0 0 0\n0 0 1 0 0\n3 0 2 1\n3 0 1 3\n3 "
           "0 3 2\n3 1 2 3\n",  // texture coordinates
           "4OFF\n4 4 0\n0 0 0 2\n2 0 0 2\n0 3 0 3\n0 0 0.5 0.5\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 "
           "2 3\n",                    // homogeneous
           "nOFF\n3\n4 4 0\n" + body,  // explicit dimension
       }) {
    Eigen::MatrixXd colors;
    const Mesh m = Load("t.off", text, &colors);
    EXPECT_TRUE(testing::Same(m.V, ref.V)) << text;
    EXPECT_TRUE(testing::Same(m.F, ref.F)) << text;
    EXPECT_EQ(colors.size(), 0);
  }
}

TEST(ReadOff, ColoursIntegerOrDecimal) {
  const std::string faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  Eigen::MatrixXd c;
  Load("c.off",
       "COFF\n4 4 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n0 0 1 51 102 153 "
       "255\n" +
           faces,
       &c);
  Eigen::MatrixXd want(4, 3);
  want << 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.2, 0.4, 0.6;
  EXPECT_TRUE(c.isApprox(want, 1e-12)) << c;
  Load(
      "c.off",
      "COFF\n4 4 0\n0 0 0 1.0 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1.0 1\n0 0 1 0.2 0.4 0.6 1\n" + faces,
      &c);
  EXPECT_TRUE(c.isApprox(want, 1e-12)) << c;
  Load("c.off",
       "CNOFF\n4 4 0\n0 0 0 9 9 9 1.0 0 0\n1 0 0 9 9 9 0 1 0\n0 1 0 9 9 9 0 0 1.0\n0 0 1 9 9 9 0.2 "
       "0.4 0.6\n" +
           faces,
       &c);
  EXPECT_TRUE(c.isApprox(want, 1e-12)) << c;
  // A vertex without a colour: no colours at all.
  Load("c.off", "COFF\n4 4 0\n0 0 0 255 0 0\n1 0 0\n0 1 0 0 0 255\n0 0 1 0 0 255\n" + faces, &c);
  EXPECT_EQ(c.size(), 0);
}

TEST(ReadOff, PolygonsAreFanTriangulated) {
  const Mesh m = Load("q.off",
                      "OFF\n8 6 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
                      "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n");
  EXPECT_TRUE(testing::Same(m.V, UnitCube().V));
  EXPECT_TRUE(testing::Same(m.F, UnitCube().F));  // the cube's triangles are the fans of its quads
  const Mesh p = Load("p.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n5 0 1 2 3 4\n");
  Eigen::MatrixXi want(3, 3);
  want << 0, 1, 2, 0, 2, 3, 0, 3, 4;
  EXPECT_TRUE(testing::Same(p.F, want));
}

TEST(ReadOff, Binary) {
  const Mesh tet = testing::Tetrahedron();
  Bytes b(/*big_endian=*/true);
  b.Raw("OFF BINARY\n").Put<std::int32_t>(4).Put<std::int32_t>(4).Put<std::int32_t>(0);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) b.Put<float>(static_cast<float>(tet.V(i, k)));
  for (int f = 0; f < 4; ++f) {
    b.Put<std::int32_t>(3);
    for (int k = 0; k < 3; ++k) b.Put<std::int32_t>(tet.F(f, k));
    b.Put<std::int32_t>(f == 0 ? 3 : 0);  // a face colour on the first face
    if (f == 0)
      for (int k = 0; k < 3; ++k) b.Put<float>(0.5f);
  }
  const Mesh m = Load("b.off", b.str());
  EXPECT_TRUE(testing::Same(m.V, tet.V));
  EXPECT_TRUE(testing::Same(m.F, tet.F));
  const std::string truncated = b.str().substr(0, b.str().size() - 4);
  EXPECT_THAT(TryLoad("b.off", truncated), StartsWith("truncated"));
}

TEST(ReadObj, CornerFormsNegativeIndicesAndPolygons) {
  const std::string text =
      "# exported\nmtllib cube.mtl\no cube\n"
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\ng side\nusemtl red\ns off\n"
      "f 1/1/1 3/2/1 4/3/1 2/1/1\n"  // v/vt/vn
      "f 5//1 6//1 8//1 7//1\n"      // v//vn
      "f 1/1 2/2 6/3 5/1\n"          // v/vt
      "f -6 -2 -1 -5\n"              // relative: 3 7 8 4
      "f 1 5 \\\n 7 3\n"             // line continuation
      "f 2 4 8 6 # right\n"
      "l 1 2\n";
  const Mesh m = Load("cube.obj", text);
  EXPECT_TRUE(testing::Same(m.V, UnitCube().V));
  EXPECT_TRUE(testing::Same(m.F, UnitCube().F));
}

TEST(ReadObj, VertexColours) {
  Eigen::MatrixXd c;
  Load("c.obj",
       "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 0 0 1 0.5 0.5 0.5\nf 1 3 2\nf 1 2 4\nf 1 4 "
       "3\nf 2 3 4\n",
       &c);
  ASSERT_EQ(c.rows(), 4);
  EXPECT_EQ(c.row(3), Eigen::RowVector3d(0.5, 0.5, 0.5));
  Load("c.obj", "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
       &c);
  EXPECT_EQ(c.size(), 0);
}

TEST(ReadPly, AsciiWithExtraPropertiesAndElements) {
  const std::string text =
      "ply\nformat ascii 1.0\ncomment made by hand\nobj_info nothing\n"
      "element material 1\nproperty uchar ambient\n"
      "element vertex 4\nproperty float x\nproperty float confidence\nproperty float y\n"
      "property list uchar int neighbours\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 4\nproperty uchar flags\nproperty list uchar int vertex_index\n"
      "property float quality\n"
      "element edge 2\nproperty int vertex1\nproperty int vertex2\n"
      "end_header\n"
      "7\n"
      "0 0.5 0 2 1 2 0 255 0 0\n1 0.5 0 0 0 0 255 0\n0 1 1 1 3 0 0 0 255\n0 1 0 0 1 51 102 153\n"
      "0 3 0 2 1 0.5\n0 3 0 1 3 0.5\n0 3 0 3 2 1\n1 3 1 2 3 1\n"
      "0 1\n1 2\n";
  Eigen::MatrixXd c;
  const Mesh m = Load("t.ply", text, &c);
  EXPECT_TRUE(testing::Same(m.V, testing::Tetrahedron().V));
  EXPECT_TRUE(testing::Same(m.F, testing::Tetrahedron().F));
  ASSERT_EQ(c.rows(), 4);
  EXPECT_TRUE(c.row(3).isApprox(Eigen::RowVector3d(0.2, 0.4, 0.6), 1e-12));
}

TEST(ReadPly, BinaryBothEndiansAndTypes) {
  const Mesh tet = testing::Tetrahedron(3.0);
  for (bool big : {false, true}) {
    Bytes b(big);
    b.Raw(std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
          " 1.0\n"
          "element face 4\nproperty list int uint vertex_indices\nproperty char tag\n"
          "element vertex 4\nproperty double x\nproperty short s\nproperty float32 y\n"
          "property int8 z\nproperty ushort red\nproperty ushort green\nproperty ushort blue\n"
          "property list uint8 float texcoord\n"
          "end_header\n");
    for (int f = 0; f < 4; ++f) {
      b.Put<std::int32_t>(3);
      for (int k = 0; k < 3; ++k) b.Put<std::uint32_t>(static_cast<std::uint32_t>(tet.F(f, k)));
      b.Put<std::int8_t>(-1);
    }
    for (int i = 0; i < 4; ++i) {
      b.Put<double>(tet.V(i, 0)).Put<std::int16_t>(-7).Put<float>(static_cast<float>(tet.V(i, 1)));
      b.Put<std::int8_t>(static_cast<std::int8_t>(tet.V(i, 2)));
      b.Put<std::uint16_t>(65535).Put<std::uint16_t>(0).Put<std::uint16_t>(13107);
      b.Put<std::uint8_t>(2).Put<float>(0.25f).Put<float>(0.75f);
    }
    Eigen::MatrixXd c;
    const Mesh m = Load("t.ply", b.str(), &c);
    EXPECT_TRUE(testing::Same(m.V, tet.V)) << big;
    EXPECT_TRUE(testing::Same(m.F, tet.F)) << big;
    ASSERT_EQ(c.rows(), 4);
    EXPECT_TRUE(c.row(0).isApprox(Eigen::RowVector3d(1, 0, 0.2), 1e-12));
    // A strict prefix of a binary file is always an error.
    EXPECT_THAT(TryLoad("t.ply", b.str().substr(0, b.str().size() - 1)), StartsWith("truncated"));
    EXPECT_THAT(TryLoad("t.ply", b.str() + "x"), HasSubstr("after the last element"));
  }
}

TEST(ReadMesh, FromMemorySniffsTheFormat) {
  const Mesh cube = UnitCube();
  TempDir dir;
  SaveMesh(dir.File("c.ply"), cube, Eigen::MatrixXd(), SaveOptions{MeshFormat::kAuto, true, {}});
  SaveMesh(dir.File("c.off.xz"), cube);
  for (const std::string& bytes :
       {OffText(cube), testing::ReadFile(dir.File("c.ply")),
        testing::ReadFile(dir.File("c.off.xz")), AsciiStl(cube), ObjText(cube)}) {
    const Mesh m = ReadMesh(bytes, "<stdin>");
    EXPECT_EQ(m.num_vertices(), 8);
    EXPECT_EQ(m.num_faces(), 12);
  }
  // Binary STL has no magic: it needs the format.
  LoadOptions stl;
  stl.format = MeshFormat::kStl;
  EXPECT_EQ(ReadMesh(BinaryStl(cube), "<stdin>", stl).num_faces(), 12);
  EXPECT_THROW(ReadMesh(BinaryStl(cube), "<stdin>"), Error);
  // An explicit format wins over the name.
  LoadOptions off;
  off.format = MeshFormat::kOff;
  EXPECT_EQ(ReadMesh(OffText(cube), "cube.ply", off).num_faces(), 12);
}

TEST(FormatFromPath, Extensions) {
  EXPECT_EQ(FormatFromPath("a/b/cat0.off.xz"), MeshFormat::kOff);
  EXPECT_EQ(FormatFromPath("X.PLY"), MeshFormat::kPly);
  EXPECT_EQ(FormatFromPath("x.Obj"), MeshFormat::kObj);
  EXPECT_EQ(FormatFromPath("x.stl"), MeshFormat::kStl);
  EXPECT_EQ(FormatFromPath("x.xyz"), MeshFormat::kAuto);
  EXPECT_EQ(FormatFromPath("dir.off/file"), MeshFormat::kAuto);
  EXPECT_EQ(FormatFromPath(".off"), MeshFormat::kAuto);
  EXPECT_EQ(FormatFromName("OFF"), MeshFormat::kOff);
  EXPECT_STREQ(FormatName(MeshFormat::kPly), "ply");
}

// ---- bad input -----------------------------------------------------------------------

TEST(LoadMesh, BadPaths) {
  TempDir dir;
  try {
    LoadMesh(dir.File("missing.off"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), dir.File("missing.off") + ": no such file");
  }
  try {
    LoadMesh(dir.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), dir.path() + ": is a directory");
  }
  testing::WriteFile(dir.File("plain"), "x");
  EXPECT_THROW(LoadMesh(dir.File("plain") + "/under.off"), Error);
  if (::geteuid() != 0) {
    testing::WriteFile(dir.File("secret.off"), OffText(UnitCube()));
    std::filesystem::permissions(dir.File("secret.off"), std::filesystem::perms::none);
    try {
      LoadMesh(dir.File("secret.off"));
      FAIL();
    } catch (const Error& e) {
      EXPECT_EQ(e.problem(), "permission denied");
    }
  }
}

TEST(LoadMesh, FormatAndEmptiness) {
  EXPECT_EQ(TryLoad("m.xyz", "1 2 3\n"), "unknown mesh format (expected .off, .obj, .ply or .stl)");
  EXPECT_EQ(TryLoad("m", "1 2 3\n"), "unknown mesh format (expected .off, .obj, .ply or .stl)");
  EXPECT_EQ(Load("m.txt", OffText(UnitCube())).num_faces(), 12);  // the content says OFF
  for (const char* ext : {"m.off", "m.obj", "m.ply", "m.stl", "m.off.xz"}) {
    EXPECT_EQ(TryLoad(ext, ""), "empty file") << ext;
    EXPECT_EQ(TryLoad(ext, " \n\t\r\n"), "empty file") << ext;
  }
  EXPECT_THAT(TryLoad("m.off.gz", "\x1f\x8b\x08\x00junk"), HasSubstr("gzip"));
  EXPECT_EQ(TryLoad("m.off.xz", OffText(UnitCube())), "not valid xz data");
}

TEST(LoadMesh, BinaryJunk) {
  std::mt19937 rng(3);
  std::string junk(4000, '\0');
  for (char& c : junk) c = static_cast<char>(rng());
  EXPECT_THAT(TryLoad("j.off", junk), StartsWith("not an OFF file"));
  EXPECT_EQ(TryLoad("j.obj", junk), "binary data in a text OBJ file");
  EXPECT_THAT(TryLoad("j.ply", junk), StartsWith("not a PLY file"));
  EXPECT_THAT(TryLoad("j.stl", junk), HasSubstr("triangles"));
  EXPECT_THAT(TryLoad("j.off", "OFF\n4 4 0\n" + junk), HasSubstr("binary data"));
  EXPECT_THAT(TryLoad("j.off.xz",
                      "\xFD"
                      "7zXZ" +
                          std::string(1, '\0') + junk),
              HasSubstr("xz"));
  EXPECT_EQ(TryLoad("j.obj", "v 0 0 0\n12 hello\n"),
            "line 2: unexpected '12' (not an OBJ statement)");
}

TEST(LoadMesh, HeaderOnlyAndTruncated) {
  EXPECT_EQ(TryLoad("h.off", "OFF\n"), "header only: the vertex and face counts are missing");
  EXPECT_EQ(TryLoad("h.off", "OFF\n# nothing\n"),
            "header only: the vertex and face counts are missing");
  EXPECT_EQ(TryLoad("h.off", "OFF\n8 12 0\n"),
            "truncated: the header announces 8 vertices and 12 faces, more than the remaining 0 "
            "bytes can hold");
  const std::string cube = OffText(UnitCube());
  EXPECT_EQ(TryLoad("t.off", cube.substr(0, cube.find("3 0 2 3"))),
            "truncated: the header announces 8 vertices and 12 faces, more than the remaining 48 "
            "bytes can hold");
  // Cut after the last vertex, with the counts made to fit: the faces are missing.
  std::string few = "OFF\n8 2 0\n";
  for (int i = 0; i < 8; ++i) few += "0.5 0.5 " + std::to_string(i) + "\n";
  EXPECT_EQ(TryLoad("t.off", few + "3 0 1 2\n"), "truncated: the file ends after 1 of 2 faces");
  EXPECT_EQ(TryLoad("t.off",
                    "OFF\n8 1 0\n0.25 0.25 0.25\n0.25 0.25 0.25\n0.25 0.25 0.25\n"
                    "0.25 0.25 0.25\n0.25 0.25 0.25\n0.25 0.25 0.25\n"),
            "truncated: the file ends after 6 of 8 vertices");
  EXPECT_EQ(TryLoad("h.ply", "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\n"),
            "truncated: the header has no 'end_header'");
  EXPECT_THAT(TryLoad("h.ply",
                      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float "
                      "y\nproperty float z\nelement face 1\nproperty list uchar int "
                      "vertex_indices\nend_header\n"),
              StartsWith("truncated"));
  EXPECT_THAT(TryLoad("h.stl", BinaryStl(UnitCube()).substr(0, 84)), StartsWith("truncated"));
  EXPECT_THAT(TryLoad("h.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"),
              StartsWith("truncated"));
  EXPECT_EQ(
      TryLoad("h.stl", AsciiStl(UnitCube()).substr(0, AsciiStl(UnitCube()).rfind("endsolid"))),
      "truncated: the file ends before 'endsolid'");
}

TEST(LoadMesh, CountsThatDoNotMatch) {
  const std::string cube = OffText(UnitCube());
  EXPECT_EQ(TryLoad("c.off", cube + "3 0 1 2\n"),
            "line 23: more data after the 12 faces the header announces");
  std::string fewer = cube;
  fewer.replace(fewer.find("8 12"), 4, "8 11");
  EXPECT_EQ(TryLoad("c.off", fewer), "line 22: more data after the 11 faces the header announces");
  std::string more = cube;
  more.replace(more.find("8 12"), 4, "9 12");
  EXPECT_EQ(TryLoad("c.off", more),
            "truncated: the header announces 9 vertices and 12 faces, more than the remaining 144 "
            "bytes can hold");
  more = cube;
  more.replace(more.find("8 12"), 4, "8 13");
  more.replace(more.find("0 0 0\n"), 6, "0.0000 0.0000 0.0000\n");  // room for one more face
  EXPECT_EQ(TryLoad("c.off", more), "truncated: the file ends after 12 of 13 faces");
  EXPECT_THAT(
      TryLoad("c.stl", BinaryStl(UnitCube()) + std::string(50, '\0')),
      HasSubstr("the header announces 12 triangles (684 bytes), but the file has 734 bytes"));
}

TEST(LoadMesh, NonFiniteCoordinates) {
  const std::string faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  EXPECT_EQ(TryLoad("n.off", "OFF\n4 4 0\n0 0 0\n1 nan 0\n0 1 0\n0 0 1\n" + faces),
            "line 4: vertex 1 has a non-finite coordinate");
  EXPECT_EQ(TryLoad("n.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 -inf\n" + faces),
            "line 6: vertex 3 has a non-finite coordinate");
  EXPECT_EQ(TryLoad("n.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1e999\n" + faces),
            "line 6: vertex 3 has a non-finite coordinate");
  EXPECT_EQ(TryLoad("n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 INF\nf 1 2 3\n"),
            "line 4: vertex 3 has a non-finite coordinate");
  Mesh nan_cube = UnitCube();
  nan_cube.V(5, 1) = std::numeric_limits<double>::quiet_NaN();
  std::string stl = BinaryStl(nan_cube);
  EXPECT_EQ(TryLoad("n.stl", stl), "vertex 5 has a non-finite coordinate");
  Bytes b;
  b.Raw(
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float "
      "y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n");
  for (int i = 0; i < 4; ++i) b.Put<float>(0).Put<float>(i == 2 ? NAN : 1.0f).Put<float>(i);
  b.Put<std::uint8_t>(3).Put<std::int32_t>(0).Put<std::int32_t>(1).Put<std::int32_t>(2);
  EXPECT_EQ(TryLoad("n.ply", b.str()), "vertex 2 has a non-finite coordinate");
}

TEST(LoadMesh, BadFaceIndices) {
  const std::string v4 = "OFF\n4 4 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n0.0 0.0 1.0\n";
  EXPECT_EQ(TryLoad("f.off", v4 + "3 0 2 1\n3 0 1 -3\n3 0 3 2\n3 1 2 3\n"),
            "line 8: face 1 has a negative vertex index (-3)");
  EXPECT_EQ(TryLoad("f.off", v4 + "3 0 2 1\n3 0 1 3\n3 0 3 4\n3 1 2 3\n"),
            "line 9: face 2 refers to vertex 4, but there are only 4 vertices");
  EXPECT_EQ(TryLoad("f.off", v4 + "3 0 2 1\n2 0 1\n3 0 3 2\n3 1 2 3\n"),
            "line 8: face 1 has 2 corners; at least 3 are needed");
  EXPECT_EQ(TryLoad("f.off", v4 + "3 0 2 1\n3 0 1\n3 0 3 2\n3 1 2 3\n"),
            "line 8: face 1 announces 3 corners but lists 2");
  EXPECT_EQ(TryLoad("f.off", v4 + "3 0 2 1\n3 0 1 x\n3 0 3 2\n3 1 2 3\n"),
            "line 8: expected a vertex index, got 'x'");
  EXPECT_EQ(TryLoad("f.off", v4 + "3 0 2 1\n3 0 1 2.5\n3 0 3 2\n3 1 2 3\n"),
            "line 8: expected a vertex index, got '2.5'");
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  EXPECT_EQ(TryLoad("f.obj", obj + "f 1 2\n"),
            "line 5: face 0 has 2 corners; at least 3 are needed");
  EXPECT_EQ(TryLoad("f.obj", obj + "f 0 1 2\n"),
            "line 5: vertex index 0 is invalid (OBJ counts from 1)");
  EXPECT_EQ(TryLoad("f.obj", obj + "f 1 2 5\n"),
            "line 5: face refers to vertex 5, but only 4 vertices are defined above it");
  EXPECT_EQ(TryLoad("f.obj", obj + "f 1 2 -5\n"),
            "line 5: face refers to vertex -5, but only 4 vertices are defined above it");
  EXPECT_EQ(TryLoad("f.obj", obj + "f 1 2 a/b\n"), "line 5: bad face corner 'a/b'");
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty "
      "float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 "
      "0\n0 1 0\n0 0 1\n3 0 1 2\n";
  EXPECT_EQ(TryLoad("f.ply", ply + "3 0 1 4\n"),
            "line 15: face 1 refers to vertex 4, but there are only 4 vertices");
  EXPECT_EQ(TryLoad("f.ply", ply + "3 0 -1 2\n"),
            "line 15: face 1 has a negative vertex index (-1)");
  EXPECT_EQ(TryLoad("f.ply", ply + "2 0 1\n"),
            "line 15: face 1 has 2 corners; at least 3 are needed");
  EXPECT_EQ(TryLoad("f.ply", ply + "3 0 1 1.5\n"),
            "line 15: face 1: expected an integer, got '1.5'");
}

TEST(LoadMesh, TooFewVerticesOrNoFaces) {
  EXPECT_EQ(TryLoad("t.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
            "only 3 vertices; at least 4 are needed");
  LoadOptions three;
  three.min_vertices = 3;
  EXPECT_EQ(TryLoad("t.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", three), "");
  EXPECT_EQ(TryLoad("t.off", "OFF\n4 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"), "no faces");
  EXPECT_EQ(TryLoad("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"), "no faces");
  EXPECT_EQ(TryLoad("t.obj", "# nothing but a comment\n"), "no vertices; at least 4 are needed");
}

TEST(LoadMesh, ImplausibleHeadersAllocateNothing) {
  // Limits from LoadOptions.
  EXPECT_EQ(TryLoad("h.off", "OFF\n1000000000000 1 0\n0 0 0\n"),
            "the header announces 1000000000000 vertices, more than the limit of 50000000");
  EXPECT_EQ(TryLoad("h.off", "OFF\n4 -1 0\n"), "the header announces a negative count");
  EXPECT_THAT(
      TryLoad("h.ply",
              "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float "
              "x\nproperty float y\nproperty float z\nelement face 3000000000\nproperty list "
              "uchar int vertex_indices\nend_header\n"),
      HasSubstr("faces, more than the limit of"));
  // Even with the limits lifted, counts are checked against the file size.
  LoadOptions unlimited;
  unlimited.max_vertices = std::numeric_limits<std::int64_t>::max();
  unlimited.max_faces = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(TryLoad("h.off", "OFF\n40000000 1 0\n0 0 0\n", unlimited),
            "truncated: the header announces 40000000 vertices and 1 faces, more than the "
            "remaining 6 bytes can hold");
  EXPECT_THAT(TryLoad("h.off", "OFF\n1000000000000 1 0\n", unlimited),
              HasSubstr("more than the limit"));
  EXPECT_THAT(TryLoad("h.stl", BinaryStl(UnitCube()).replace(80, 4, "\xff\xff\xff\xff"), unlimited),
              HasSubstr("the header announces 4294967295 triangles"));
  Bytes b(true);
  b.Raw("OFF BINARY\n")
      .Put<std::int32_t>(2000000000)
      .Put<std::int32_t>(2000000000)
      .Put<std::int32_t>(0);
  EXPECT_THAT(TryLoad("h.off", b.str(), unlimited), StartsWith("truncated: the header announces"));
  EXPECT_THAT(
      TryLoad("h.ply",
              "ply\nformat ascii 1.0\nelement junk 999999999999\nproperty int a\nelement "
              "vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face "
              "1\nproperty list uchar int vertex_indices\nend_header\n",
              unlimited),
      HasSubstr("element 'junk' announces 999999999999 items"));
  // An element without properties costs nothing to skip, however many it has.
  EXPECT_EQ(TryLoad("h.ply",
                    "ply\nformat ascii 1.0\nelement nothing 999999999999999\n"
                    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n"),
            "");
  // A list announcing more values than the file holds.
  Bytes l;
  l.Raw(
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float "
      "y\nproperty float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n");
  for (int i = 0; i < 12; ++i) l.Put<float>(static_cast<float>(i % 3 == 0));
  l.Put<std::int32_t>(2000000000).Put<std::int32_t>(0);
  EXPECT_EQ(TryLoad("h.ply", l.str(), unlimited),
            "truncated: face 0 announces a list of 2000000000 values");
  // The loader's own limits.
  LoadOptions small;
  small.max_vertices = 5;
  EXPECT_EQ(TryLoad("c.off", OffText(UnitCube()), small),
            "the header announces 8 vertices, more than the limit of 5");
  EXPECT_EQ(TryLoad("c.obj", ObjText(UnitCube()), small), "more than 5 vertices");
  small.max_vertices = 100;
  small.max_faces = 11;
  EXPECT_EQ(TryLoad("c.obj", ObjText(UnitCube()), small), "more than 11 faces");
  small.max_bytes = 100;
  EXPECT_EQ(TryLoad("c.off", OffText(UnitCube()), small), "larger than 100 bytes");
}

TEST(LoadMesh, PlyHeaderErrors) {
  const std::string tail =
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 "
      "0\n0 0 1\n3 0 1 2\n";
  const std::string v = "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n";
  EXPECT_EQ(TryLoad("p.ply", "ply\nformat ascii 1.0\n" + v + tail), "");
  EXPECT_EQ(TryLoad("p.ply", "ply\nformat utf8 1.0\n" + v + tail),
            "line 2: unknown PLY format 'utf8'");
  EXPECT_EQ(TryLoad("p.ply", "ply\n" + v + tail), "the PLY header has no format line");
  EXPECT_EQ(TryLoad("p.ply",
                    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty "
                    "float y\n" +
                        tail),
            "the vertex element has no 'z' property");
  EXPECT_EQ(TryLoad("p.ply",
                    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty "
                    "quad y\n" +
                        tail),
            "line 5: unknown type 'quad'");
  EXPECT_EQ(TryLoad("p.ply",
                    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty "
                    "float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"),
            "no faces");
  EXPECT_EQ(TryLoad("p.ply", "ply\nformat ascii 1.0\nflavour sweet\n" + v + tail),
            "line 3: unexpected 'flavour' in the PLY header");
  EXPECT_EQ(TryLoad("p.ply", "ply\nformat ascii 1.0\n" + v + tail + "9\n"),
            "line 15: more data after the last element");
  EXPECT_EQ(
      TryLoad("p.ply", "ply\nformat ascii 1.0\n" + v + tail.substr(0, tail.size() - 4) + "x 2\n"),
      "line 14: face 0: expected a number, got 'x'");
}

// Every strict prefix of a valid file is an error or, for text formats cut
// in trailing space, the same mesh. Never a crash, never a different mesh;
// except OBJ, which has no counts: cut at a line end, it is the mesh so far.
TEST(LoadMesh, EveryPrefixIsAnErrorOrTheWholeMesh) {
  const Mesh cube = UnitCube();
  TempDir dir;
  SaveMesh(dir.File("c.ply"), cube, Colors(8), SaveOptions{MeshFormat::kAuto, true, {}});
  SaveMesh(dir.File("a.ply"), cube, Colors(8));
  SaveMesh(dir.File("c.off"), cube, Colors(8));
  SaveMesh(dir.File("c.off.xz"), cube);
  struct Case {
    std::string name, bytes;
  };
  const std::vector<Case> cases = {{"c.off", testing::ReadFile(dir.File("c.off"))},
                                   {"c.obj", ObjText(cube)},
                                   {"c.ply", testing::ReadFile(dir.File("c.ply"))},
                                   {"a.ply", testing::ReadFile(dir.File("a.ply"))},
                                   {"c.stl", BinaryStl(cube)},
                                   {"a.stl", AsciiStl(cube)},
                                   {"c.off.xz", testing::ReadFile(dir.File("c.off.xz"))}};
  for (const auto& c : cases) {
    const Mesh full = ReadMesh(c.bytes, c.name);
    for (size_t n = 0; n < c.bytes.size(); ++n) {
      try {
        const Mesh m = ReadMesh(c.bytes.substr(0, n), c.name);
        if (c.name == "c.obj") {
          ASSERT_LE(m.V.rows(), full.V.rows());
          ASSERT_LE(m.F.rows(), full.F.rows());
          EXPECT_TRUE(testing::Same(m.V, full.V.topRows(m.V.rows())));
          EXPECT_TRUE(testing::Same(m.F, full.F.topRows(m.F.rows())));
          continue;
        }
        EXPECT_TRUE(testing::Same(m.V, full.V)) << c.name << " cut at " << n;
        EXPECT_TRUE(testing::Same(m.F, full.F)) << c.name << " cut at " << n;
      } catch (const Error& e) {
        EXPECT_EQ(e.subject(), c.name);
      }
    }
  }
}

// Random corruption: the reader returns a usable mesh or throws pcofm::Error.
TEST(LoadMesh, CorruptedFilesNeverCrash) {
  const Mesh m = testing::Tetrahedron();
  TempDir dir;
  SaveMesh(dir.File("b.ply"), m, Colors(4), SaveOptions{MeshFormat::kAuto, true, {}});
  SaveMesh(dir.File("a.ply"), m);
  SaveMesh(dir.File("c.off"), m, Colors(4));
  SaveMesh(dir.File("c.obj"), m);
  SaveMesh(dir.File("c.off.xz"), m);
  Bytes boff(true);
  boff.Raw("OFF BINARY\n").Put<std::int32_t>(4).Put<std::int32_t>(4).Put<std::int32_t>(0);
  for (int i = 0; i < 12; ++i) boff.Put<float>(static_cast<float>(i % 4 == 0));
  for (int f = 0; f < 4; ++f) {
    boff.Put<std::int32_t>(3);
    for (int k = 0; k < 3; ++k) boff.Put<std::int32_t>(m.F(f, k));
    boff.Put<std::int32_t>(0);
  }
  const std::vector<std::pair<std::string, std::string>> seeds = {
      {"b.ply", testing::ReadFile(dir.File("b.ply"))},
      {"a.ply", testing::ReadFile(dir.File("a.ply"))},
      {"c.off", testing::ReadFile(dir.File("c.off"))},
      {"c.obj", testing::ReadFile(dir.File("c.obj"))},
      {"c.off.xz", testing::ReadFile(dir.File("c.off.xz"))},
      {"b.off", boff.str()},
      {"c.stl", BinaryStl(m)},
      {"a.stl", AsciiStl(m)}};
  std::mt19937 rng(12345);
  int loaded = 0, rejected = 0;
  for (const auto& [name, seed] : seeds) {
    for (int trial = 0; trial < 400; ++trial) {
      std::string s = seed;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits && !s.empty(); ++e) {
        const size_t at = rng() % s.size();
        switch (rng() % 5) {
          case 0:
            s[at] = static_cast<char>(rng());
            break;
          case 1:
            s[at] = "0123456789-+.e \n#"[rng() % 17];
            break;
          case 2:
            s.erase(at, 1 + rng() % 8);
            break;
          case 3:
            s.insert(at, std::string(1 + rng() % 4, static_cast<char>(rng())));
            break;
          default:
            s.insert(at, std::to_string(static_cast<std::int32_t>(rng())));
            break;
        }
      }
      try {
        Eigen::MatrixXd colors;
        LoadOptions o;
        o.max_vertices = 100000;
        o.max_faces = 100000;
        const Mesh r = ReadMesh(s, name, o, &colors);
        ASSERT_GE(r.num_vertices(), 4);
        ASSERT_GE(r.num_faces(), 1);
        ASSERT_EQ(r.V.cols(), 3);
        ASSERT_EQ(r.F.cols(), 3);
        ASSERT_TRUE(r.V.allFinite());
        ASSERT_GE(r.F.minCoeff(), 0);
        ASSERT_LT(r.F.maxCoeff(), r.num_vertices());
        if (colors.size() > 0) {
          ASSERT_EQ(colors.rows(), r.num_vertices());
          ASSERT_GE(colors.minCoeff(), 0.0);
          ASSERT_LE(colors.maxCoeff(), 1.0);
        }
        ++loaded;
      } catch (const Error& e) {
        ASSERT_EQ(e.subject(), name);
        ASSERT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        ++rejected;
      }
    }
  }
  EXPECT_GT(rejected, 100);
  EXPECT_GT(loaded, 10);
}

// ---- writing --------------------------------------------------------------------------

TEST(SaveMesh, Errors) {
  TempDir dir;
  const Mesh cube = UnitCube();
  auto problem = [&](const std::string& path, const Mesh& m, const Eigen::MatrixXd& c,
                     const SaveOptions& o, std::string* subject) {
    try {
      SaveMesh(path, m, c, o);
    } catch (const Error& e) {
      *subject = e.subject();
      return e.problem();
    }
    return std::string();
  };
  std::string subject;
  EXPECT_EQ(problem(dir.File("no/such/dir/m.off"), cube, {}, {}, &subject),
            "directory '" + dir.File("no/such/dir") + "' does not exist");
  EXPECT_EQ(subject, dir.File("no/such/dir/m.off"));
  EXPECT_EQ(problem(dir.File("m.xyz"), cube, {}, {}, &subject),
            "unknown output format (expected .off, .obj or .ply)");
  EXPECT_EQ(problem(dir.File("m.stl"), cube, {}, {}, &subject),
            "writing STL is not supported (use .off, .obj or .ply)");
  EXPECT_EQ(
      problem(dir.File("m.off"), cube, {}, SaveOptions{MeshFormat::kAuto, true, {}}, &subject),
      "binary output is only available for PLY");
  EXPECT_EQ(problem(dir.File("m.off"), cube, Eigen::MatrixXd::Zero(7, 3), {}, &subject),
            "expected 8 x 3, got 7 x 3");
  EXPECT_EQ(subject, "vertex_colors");
  EXPECT_EQ(problem(dir.File("m.off"), cube, Eigen::MatrixXd::Constant(8, 3, 1.5), {}, &subject),
            "values must lie in [0, 1]");
  Mesh bad = cube;
  bad.F(0, 0) = 8;
  EXPECT_EQ(problem(dir.File("m.off"), bad, {}, {}, &subject),
            "F refers to vertices outside [0, 8)");
  EXPECT_EQ(subject, "mesh");
  bad = cube;
  bad.V(0, 0) = NAN;
  EXPECT_EQ(problem(dir.File("m.off"), bad, {}, {}, &subject), "V has non-finite coordinates");
  EXPECT_EQ(problem(dir.path(), cube, {}, SaveOptions{MeshFormat::kOff, false, {}}, &subject),
            "is a directory");
  // Nothing was written.
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  // An explicit format wins over the extension.
  SaveMesh(dir.File("m.txt"), cube, {}, SaveOptions{MeshFormat::kPly, true, {}});
  EXPECT_TRUE(testing::Same(LoadMesh(dir.File("m.txt"), LoadOptions{MeshFormat::kPly}).F, cube.F));
}

TEST(SaveMesh, PlyVertexScalarsAreWrittenAfterTheColoursAndReadersSkipThem) {
  TempDir dir;
  const Mesh cube = UnitCube();
  const Eigen::MatrixXd colors = Eigen::MatrixXd::Constant(8, 3, 0.5);
  SaveOptions o;
  Eigen::VectorXd quality(8), label(8);
  for (int i = 0; i < 8; ++i) {
    quality(i) = 0.25 * i;
    label(i) = i % 2 ? -1.0 : 3.0;
  }
  o.vertex_scalars = {{"quality", quality}, {"label", label}};
  SaveMesh(dir.File("a.ply"), cube, colors, o);
  const std::string text = testing::ReadFile(dir.File("a.ply"));
  EXPECT_THAT(text, HasSubstr("property uchar blue\nproperty float quality\nproperty float label\n"
                              "element face 12\n"));
  // Vertex 3: x y z r g b quality label.
  std::istringstream in(text.substr(text.find("end_header\n") + 11));
  std::string line;
  for (int i = 0; i <= 3; ++i) std::getline(in, line);
  std::istringstream row(line);
  std::vector<double> values;
  for (double x; row >> x;) values.push_back(x);
  ASSERT_EQ(values.size(), 8u) << line;
  EXPECT_EQ(values[6], 0.75);
  EXPECT_EQ(values[7], -1.0);
  // The readers (ours, in both encodings) skip the extra columns.
  o.binary = true;
  SaveMesh(dir.File("b.ply.xz"), cube, colors, o);
  for (const char* name : {"a.ply", "b.ply.xz"}) {
    Eigen::MatrixXd read_colors;
    const Mesh m = LoadMesh(dir.File(name), {}, &read_colors);
    EXPECT_TRUE(testing::Same(m.F, cube.F)) << name;
    EXPECT_EQ((m.V - cube.V).cwiseAbs().maxCoeff(), 0.0) << name;
    EXPECT_NEAR((read_colors.array() - 128.0 / 255.0).abs().maxCoeff(), 0.0, 0.003) << name;
  }
}

TEST(SaveMesh, PlyVertexScalarErrors) {
  TempDir dir;
  const Mesh cube = UnitCube();
  auto problem = [&](const std::string& path, const std::string& name, Eigen::VectorXd v) {
    SaveOptions o;
    o.vertex_scalars = {{name, std::move(v)}};
    try {
      SaveMesh(path, cube, {}, o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const Eigen::VectorXd ok = Eigen::VectorXd::Zero(8);
  EXPECT_THAT(problem(dir.File("m.off"), "quality", ok), HasSubstr("need PLY output"));
  EXPECT_THAT(problem(dir.File("m.ply"), "quality", Eigen::VectorXd::Zero(7)),
              HasSubstr("'quality' has 7 values for 8 vertices"));
  EXPECT_THAT(problem(dir.File("m.ply"), "2bad", ok), HasSubstr("bad property name '2bad'"));
  EXPECT_THAT(problem(dir.File("m.ply"), "red", ok), HasSubstr("built-in"));
  Eigen::VectorXd nan = ok;
  nan(2) = NAN;
  EXPECT_THAT(problem(dir.File("m.ply"), "q", nan), HasSubstr("non-finite"));
  SaveOptions twice;
  twice.vertex_scalars = {{"q", ok}, {"q", ok}};
  EXPECT_THROW(SaveMesh(dir.File("m.ply"), cube, {}, twice), Error);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(SaveMesh, ReplacesAnExistingFile) {
  TempDir dir;
  const std::string path = dir.File("m.off");
  SaveMesh(path, UnitCube());
  SaveMesh(path, testing::Tetrahedron());
  EXPECT_EQ(LoadMesh(path).num_vertices(), 4);
}

}  // namespace
}  // namespace pcofm
