// STL reader: binary and ASCII; corners welded by exact position.
#include <cctype>
#include <string>
#include <unordered_map>

#include "mesh/mesh_io_internal.h"

namespace pcofm::internal {
namespace {

struct PositionKey {
  std::uint64_t x, y, z;
  bool operator==(const PositionKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct PositionHash {
  size_t operator()(const PositionKey& k) const {
    std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= (k.y + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2));
    h ^= (k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2));
    h ^= h >> 31;
    return static_cast<size_t>(h * 0xBF58476D1CE4E5B9ull);
  }
};

// Gives each distinct position one vertex, in order of first appearance.
class Welder {
 public:
  Welder(MeshBuilder& b, std::int64_t expected_corners) : b_(b) {
    map_.reserve(static_cast<size_t>(expected_corners / 4 + 16));
  }
  std::int64_t Add(double x, double y, double z, int line) {
    // -0 and +0 are the same position.
    x += 0.0;
    y += 0.0;
    z += 0.0;
    PositionKey k;
    std::memcpy(&k.x, &x, 8);
    std::memcpy(&k.y, &y, 8);
    std::memcpy(&k.z, &z, 8);
    auto [it, inserted] = map_.try_emplace(k, b_.num_vertices());
    if (inserted) b_.AddVertex(x, y, z, line);
    return it->second;
  }

 private:
  MeshBuilder& b_;
  std::unordered_map<PositionKey, std::int64_t, PositionHash> map_;
};

bool EqualsNoCase(std::string_view a, const char* b) {
  const size_t n = std::strlen(b);
  if (a.size() != n) return false;
  for (size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != b[i]) return false;
  return true;
}

Mesh ReadBinaryStl(std::string_view data, MeshBuilder& b, Eigen::MatrixXd* colors) {
  ByteReader r(data.data(), data.data() + data.size(), /*big_endian=*/false);
  r.Skip(80);
  std::uint32_t count = 0;
  r.Get(&count);
  const std::int64_t expected = 84 + 50 * static_cast<std::int64_t>(count);
  const std::int64_t size = static_cast<std::int64_t>(data.size());
  if (expected != size)
    b.Fail(std::string(expected > size ? "truncated: " : "") + "the header announces " +
           std::to_string(count) + " triangles (" + std::to_string(expected) +
           " bytes), but the file has " + std::to_string(size) + " bytes");
  b.CheckAndReserve(0, count, 0, 50, r.remaining());
  Welder weld(b, 3 * static_cast<std::int64_t>(count));
  for (std::uint32_t t = 0; t < count; ++t) {
    r.Skip(12);  // the normal
    b.BeginFace(t, 0);
    std::int64_t idx[3];
    for (int c = 0; c < 3; ++c) {
      float x = 0, y = 0, z = 0;
      r.Get(&x);
      r.Get(&y);
      r.Get(&z);
      idx[c] = weld.Add(x, y, z, 0);
    }
    for (int c = 0; c < 3; ++c) b.Corner(idx[c], b.num_vertices());
    b.EndFace();
    r.Skip(2);  // attribute byte count
  }
  return b.Finish(colors);
}

Mesh ReadAsciiStl(std::string_view data, MeshBuilder& b, Eigen::MatrixXd* colors) {
  if (LooksBinary(data)) b.Fail("binary data in an ASCII STL file");
  TextCursor cur(data.data(), data.data() + data.size());
  Welder weld(b, static_cast<std::int64_t>(data.size() / 60));
  std::string_view t;
  auto expect = [&](const char* word) {
    if (!cur.Next(&t))
      b.Fail(std::string("truncated: the file ends where '") + word + "' should be");
    if (!EqualsNoCase(t, word))
      b.FailAt(cur.line(), std::string("expected '") + word + "', got " + Quote(t));
  };
  auto number = [&]() {
    double v = 0;
    if (!cur.Next(&t)) b.Fail("truncated: the file ends inside a facet");
    if (!ParseDouble(t, &v)) b.FailAt(cur.line(), "expected a number, got " + Quote(t));
    return v;
  };
  std::int64_t facet = 0;
  bool in_solid = false;
  for (;;) {
    if (!cur.Next(&t)) {
      if (in_solid) b.Fail("truncated: the file ends before 'endsolid'");
      break;
    }
    if (!in_solid) {
      if (!EqualsNoCase(t, "solid")) b.FailAt(cur.line(), "expected 'solid', got " + Quote(t));
      cur.SkipLine();  // the solid's name
      in_solid = true;
      continue;
    }
    if (EqualsNoCase(t, "endsolid")) {
      cur.SkipLine();
      in_solid = false;
      continue;
    }
    if (!EqualsNoCase(t, "facet"))
      b.FailAt(cur.line(), "expected 'facet' or 'endsolid', got " + Quote(t));
    const int line = cur.line();
    expect("normal");
    for (int k = 0; k < 3; ++k) number();
    expect("outer");
    expect("loop");
    b.BeginFace(facet, line);
    for (;;) {
      if (!cur.Next(&t)) b.Fail("truncated: the file ends inside a facet");
      if (EqualsNoCase(t, "endloop")) break;
      if (!EqualsNoCase(t, "vertex"))
        b.FailAt(cur.line(), "expected 'vertex' or 'endloop', got " + Quote(t));
      const int vline = cur.line();
      const double x = number(), y = number(), z = number();
      const std::int64_t idx = weld.Add(x, y, z, vline);
      b.Corner(idx, b.num_vertices());
    }
    b.EndFace();
    expect("endfacet");
    ++facet;
  }
  return b.Finish(colors);
}

}  // namespace

Mesh ReadStl(std::string_view data, MeshBuilder& b, Eigen::MatrixXd* colors) {
  size_t i = 0;
  while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
  const bool solid = EqualsNoCase(data.substr(i, 5), "solid");
  bool binary_size = false;
  if (data.size() >= 84) {
    std::uint32_t count = 0;
    ByteReader r(data.data() + 80, data.data() + 84, false);
    r.Get(&count);
    binary_size =
        84 + 50 * static_cast<std::int64_t>(count) == static_cast<std::int64_t>(data.size());
  }
  if (solid) {
    // Some binary files start with "solid" too: trust the size, unless the
    // beginning reads like ASCII STL.
    const std::string_view start = data.substr(0, 512);
    const bool looks_ascii =
        !LooksBinary(start) && (start.find("facet") != std::string_view::npos ||
                                start.find("endsolid") != std::string_view::npos);
    if (!binary_size || looks_ascii) return ReadAsciiStl(data, b, colors);
  }
  if (data.size() < 84) b.Fail("not an STL file (too short for binary STL, and no 'solid' header)");
  return ReadBinaryStl(data, b, colors);
}

}  // namespace pcofm::internal
