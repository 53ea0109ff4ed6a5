// PLY reader: ascii, binary_little_endian, binary_big_endian; any elements.
#include <cmath>
#include <string>
#include <vector>

#include "mesh/mesh_io_internal.h"

namespace pcofm::internal {
namespace {

enum class PlyType {
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kInt64,
  kUint64,
  kFloat32,
  kFloat64
};

bool ParsePlyType(std::string_view s, PlyType* t) {
  struct Name {
    const char* a;
    const char* b;
    PlyType t;
  };
  static const Name kNames[] = {
      {"char", "int8", PlyType::kInt8},        {"uchar", "uint8", PlyType::kUint8},
      {"short", "int16", PlyType::kInt16},     {"ushort", "uint16", PlyType::kUint16},
      {"int", "int32", PlyType::kInt32},       {"uint", "uint32", PlyType::kUint32},
      {"long", "int64", PlyType::kInt64},      {"ulong", "uint64", PlyType::kUint64},
      {"float", "float32", PlyType::kFloat32}, {"double", "float64", PlyType::kFloat64}};
  for (const auto& n : kNames)
    if (s == n.a || s == n.b) {
      *t = n.t;
      return true;
    }
  return false;
}

int SizeOf(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kInt64:
    case PlyType::kUint64:
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

bool IsInteger(PlyType t) { return t != PlyType::kFloat32 && t != PlyType::kFloat64; }

// What a property means to us.
enum class Role { kIgnore, kX, kY, kZ, kRed, kGreen, kBlue, kFaceIndices };

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType type = PlyType::kFloat32;  // value type
  PlyType count = PlyType::kUint8;   // list count type
  Role role = Role::kIgnore;
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::vector<PlyProperty> props;
};

enum class PlyFormat { kAscii, kLittle, kBig };

// Reads one binary value of type t as a double.
bool ReadBinary(ByteReader& r, PlyType t, double* out) {
  switch (t) {
#define PCOFM_PLY_CASE(E, T)       \
  case PlyType::E: {               \
    T v;                           \
    if (!r.Get(&v)) return false;  \
    *out = static_cast<double>(v); \
    return true;                   \
  }
    PCOFM_PLY_CASE(kInt8, std::int8_t)
    PCOFM_PLY_CASE(kUint8, std::uint8_t)
    PCOFM_PLY_CASE(kInt16, std::int16_t)
    PCOFM_PLY_CASE(kUint16, std::uint16_t)
    PCOFM_PLY_CASE(kInt32, std::int32_t)
    PCOFM_PLY_CASE(kUint32, std::uint32_t)
    PCOFM_PLY_CASE(kInt64, std::int64_t)
    PCOFM_PLY_CASE(kUint64, std::uint64_t)
    PCOFM_PLY_CASE(kFloat32, float)
    PCOFM_PLY_CASE(kFloat64, double)
#undef PCOFM_PLY_CASE
  }
  return false;
}

// Colour scale of an integer channel: uchar 0..255, ushort 0..65535; floats are 0..1.
double ColorScale(PlyType t) {
  switch (t) {
    case PlyType::kUint8:
    case PlyType::kInt8:
      return 1.0 / 255.0;
    case PlyType::kUint16:
    case PlyType::kInt16:
      return 1.0 / 65535.0;
    case PlyType::kFloat32:
    case PlyType::kFloat64:
      return 1.0;
    default:
      return 1.0 / 255.0;
  }
}

// A value as an index or count: integral and within int64. NaN fails.
bool AsInteger(double v, std::int64_t* out) {
  if (!(v >= -9.2e18 && v <= 9.2e18) || v != std::floor(v)) return false;
  *out = static_cast<std::int64_t>(v);
  return true;
}

}  // namespace

Mesh ReadPly(std::string_view data, MeshBuilder& b, Eigen::MatrixXd* colors) {
  const char* const begin = data.data();
  const char* const end = begin + data.size();
  // ---- header: lines up to "end_header".
  const char* p = begin;
  int line = 0;
  PlyFormat format = PlyFormat::kAscii;
  bool have_format = false;
  std::vector<PlyElement> elements;
  bool done = false;
  while (!done) {
    if (p >= end) b.Fail("truncated: the header has no 'end_header'");
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    const char* eol = nl ? nl : end;
    std::string_view l(p, static_cast<size_t>(eol - p));
    p = nl ? nl + 1 : end;
    ++line;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    if (LooksBinary(l)) {
      if (line == 1) b.Fail("not a PLY file (binary data where the 'ply' header should be)");
      b.FailAt(line, "binary data in the PLY header");
    }
    TextCursor cur(l.data(), l.data() + l.size());
    std::string_view w[6];
    int n = 0;
    while (n < 6 && cur.NextOnLine(&w[n], '\0')) ++n;
    if (line == 1) {
      if (!(n == 1 && w[0] == "ply"))
        b.Fail("not a PLY file (it starts with " + Quote(l) + ", not 'ply')");
      continue;
    }
    if (n == 0) continue;
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (n < 2) b.FailAt(line, "the format line names no format");
      if (w[1] == "ascii")
        format = PlyFormat::kAscii;
      else if (w[1] == "binary_little_endian")
        format = PlyFormat::kLittle;
      else if (w[1] == "binary_big_endian")
        format = PlyFormat::kBig;
      else
        b.FailAt(line, "unknown PLY format " + Quote(w[1]));
      have_format = true;
    } else if (w[0] == "element") {
      if (n != 3) b.FailAt(line, "expected 'element NAME COUNT'");
      PlyElement e;
      e.name = std::string(w[1]);
      if (!ParseInt64(w[2], &e.count) || e.count < 0)
        b.FailAt(line, "bad element count " + Quote(w[2]));
      elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (elements.empty()) b.FailAt(line, "a property before any element");
      PlyProperty prop;
      if (n >= 2 && w[1] == "list") {
        if (n != 5) b.FailAt(line, "expected 'property list COUNT_TYPE TYPE NAME'");
        prop.is_list = true;
        if (!ParsePlyType(w[2], &prop.count) || !IsInteger(prop.count))
          b.FailAt(line, "bad list count type " + Quote(w[2]));
        if (!ParsePlyType(w[3], &prop.type)) b.FailAt(line, "unknown type " + Quote(w[3]));
        prop.name = std::string(w[4]);
      } else {
        if (n != 3) b.FailAt(line, "expected 'property TYPE NAME'");
        if (!ParsePlyType(w[1], &prop.type)) b.FailAt(line, "unknown type " + Quote(w[1]));
        prop.name = std::string(w[2]);
      }
      elements.back().props.push_back(std::move(prop));
    } else if (w[0] == "end_header") {
      done = true;
    } else {
      b.FailAt(line, "unexpected " + Quote(w[0]) + " in the PLY header");
    }
  }
  if (!have_format) b.Fail("the PLY header has no format line");

  // ---- roles and checks against the size of the body.
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  for (auto& e : elements) {
    if (e.name == "vertex" && vertex == nullptr) {
      vertex = &e;
      for (auto& q : e.props) {
        if (q.is_list) continue;
        if (q.name == "x") q.role = Role::kX;
        if (q.name == "y") q.role = Role::kY;
        if (q.name == "z") q.role = Role::kZ;
        if (q.name == "red" || q.name == "diffuse_red" || q.name == "r") q.role = Role::kRed;
        if (q.name == "green" || q.name == "diffuse_green" || q.name == "g") q.role = Role::kGreen;
        if (q.name == "blue" || q.name == "diffuse_blue" || q.name == "b") q.role = Role::kBlue;
      }
    } else if (e.name == "face" && face == nullptr) {
      face = &e;
      for (auto& q : e.props)
        if (q.is_list && (q.name == "vertex_indices" || q.name == "vertex_index")) {
          if (!IsInteger(q.type)) b.Fail("face vertex indices must have an integer type");
          q.role = Role::kFaceIndices;
          break;
        }
    }
  }
  if (vertex == nullptr) b.Fail("the PLY header declares no vertex element");
  bool has[8] = {};
  for (const auto& q : vertex->props) has[static_cast<int>(q.role)] = true;
  for (Role r : {Role::kX, Role::kY, Role::kZ})
    if (!has[static_cast<int>(r)])
      b.Fail(std::string("the vertex element has no '") + "xyz"[static_cast<int>(r) - 1] +
             "' property");
  const bool with_color = has[static_cast<int>(Role::kRed)] &&
                          has[static_cast<int>(Role::kGreen)] && has[static_cast<int>(Role::kBlue)];
  if (face == nullptr || face->count == 0) b.Fail("no faces");
  bool face_has_indices = false;
  for (const auto& q : face->props) face_has_indices |= q.role == Role::kFaceIndices;
  if (!face_has_indices) b.Fail("the face element has no vertex_indices list");

  const bool binary = format != PlyFormat::kAscii;
  // The fewest bytes an item can take: binary, the fixed part; ASCII, one
  // character and one separator per value.
  auto min_bytes = [&](const PlyElement& e) {
    std::int64_t s = 0;
    for (const auto& q : e.props) s += binary ? SizeOf(q.is_list ? q.count : q.type) : 2;
    return s;
  };
  const std::int64_t body = end - p;
  std::int64_t need_other = 0;
  for (const auto& e : elements) {
    if (&e == vertex || &e == face) continue;
    const std::int64_t m = min_bytes(e);
    if (m > 0 && e.count > body / m + 1)
      b.Fail("truncated: element '" + e.name + "' announces " + std::to_string(e.count) +
             " items, more than the remaining " + std::to_string(body) + " bytes can hold");
    need_other += m * e.count;
  }
  if (need_other > body + 1)
    b.Fail("truncated: the header announces more data than the remaining " + std::to_string(body) +
           " bytes can hold");
  b.CheckAndReserve(vertex->count, face->count, min_bytes(*vertex), min_bytes(*face),
                    body - need_other);
  const std::int64_t nv = vertex->count;

  // ---- body.
  double xyz[3] = {0, 0, 0}, rgb[3] = {0, 0, 0};
  double color_scale[3] = {1, 1, 1};
  for (const auto& q : vertex->props) {
    if (q.role == Role::kRed) color_scale[0] = ColorScale(q.type);
    if (q.role == Role::kGreen) color_scale[1] = ColorScale(q.type);
    if (q.role == Role::kBlue) color_scale[2] = ColorScale(q.type);
  }
  if (!with_color) b.DropColors();

  ByteReader reader(p, end, format == PlyFormat::kBig);
  TextCursor text(p, end);
  const int header_lines = line;
  // "line 12: " in ASCII files (where the cursor is), nothing in binary ones.
  auto at = [&]() {
    return binary ? std::string() : "line " + std::to_string(header_lines + text.line()) + ": ";
  };
  auto item = [](const PlyElement& e, std::int64_t i) { return e.name + " " + std::to_string(i); };
  // One value of type t; fails with a message naming the item.
  auto value = [&](const PlyElement& e, std::int64_t i, PlyType t) {
    double v = 0;
    if (binary) {
      if (!ReadBinary(reader, t, &v)) b.Fail("truncated: the file ends in " + item(e, i));
    } else {
      std::string_view tok;
      if (!text.Next(&tok)) b.Fail("truncated: the file ends in " + item(e, i));
      if (!ParseDouble(tok, &v))
        b.Fail(at() + item(e, i) + ": expected a number, got " + Quote(tok));
      if (IsInteger(t) && v != std::floor(v))
        b.Fail(at() + item(e, i) + ": expected an integer, got " + Quote(tok));
    }
    return v;
  };

  for (const auto& e : elements) {
    if (e.props.empty()) continue;  // nothing to read, however many items
    const bool is_vertex = &e == vertex, is_face = &e == face;
    for (std::int64_t i = 0; i < e.count; ++i) {
      if (!binary) text.SkipSpaceAndComments('\0');  // so that line() is this item's line
      if (is_face) b.BeginFace(i, binary ? 0 : header_lines + text.line());
      for (const auto& q : e.props) {
        if (!q.is_list) {
          const double v = value(e, i, q.type);
          if (is_vertex) switch (q.role) {
              case Role::kX:
              case Role::kY:
              case Role::kZ:
                xyz[static_cast<int>(q.role) - 1] = v;
                break;
              case Role::kRed:
              case Role::kGreen:
              case Role::kBlue:
                rgb[static_cast<int>(q.role) - static_cast<int>(Role::kRed)] = v;
                break;
              default:
                break;
            }
          continue;
        }
        std::int64_t k = 0;
        if (!AsInteger(value(e, i, q.count), &k) || k < 0)
          b.Fail(at() + item(e, i) + ": bad list length");
        const std::int64_t left = binary ? reader.remaining() : text.remaining();
        if (k > left / (binary ? SizeOf(q.type) : 2) + 1)
          b.Fail("truncated: " + item(e, i) + " announces a list of " + std::to_string(k) +
                 " values");
        if (is_face && q.role == Role::kFaceIndices) {
          if (k < 3)
            b.Fail(at() + item(e, i) + " has " + std::to_string(k) +
                   " corners; at least 3 are needed");
          for (std::int64_t j = 0; j < k; ++j) {
            std::int64_t idx = 0;
            const double v = value(e, i, q.type);
            if (!AsInteger(v, &idx)) b.Fail(at() + item(e, i) + ": bad vertex index");
            b.Corner(idx, nv);
          }
        } else if (binary) {
          if (!reader.Skip(k * SizeOf(q.type))) b.Fail("truncated: the file ends in " + item(e, i));
        } else {
          for (std::int64_t j = 0; j < k; ++j) value(e, i, q.type);
        }
      }
      if (is_vertex) {
        b.AddVertex(xyz[0], xyz[1], xyz[2], binary ? 0 : header_lines + text.line());
        if (with_color)
          b.AddColor(rgb[0] * color_scale[0], rgb[1] * color_scale[1], rgb[2] * color_scale[2]);
      }
      if (is_face) b.EndFace();
    }
  }
  if (binary) {
    if (!reader.AtEnd())
      b.Fail(std::to_string(reader.remaining()) + " bytes of data after the last element");
  } else {
    text.SkipSpaceAndComments('\0');
    if (!text.AtEnd())
      b.Fail("line " + std::to_string(header_lines + text.line()) +
             ": more data after the last element");
  }
  return b.Finish(colors);
}

}  // namespace pcofm::internal
