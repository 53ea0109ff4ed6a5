// OFF reader: [ST][C][N][4][n]OFF, ASCII and "OFF BINARY".
#include <string>

#include "mesh/mesh_io_internal.h"

namespace pcofm::internal {
namespace {

struct OffHeader {
  bool st = false, color = false, normal = false, four = false, ndim = false;
};

bool ParseOffKeyword(std::string_view w, OffHeader* h) {
  if (w.substr(0, 2) == "ST") {
    h->st = true;
    w.remove_prefix(2);
  }
  if (!w.empty() && w[0] == 'C') {
    h->color = true;
    w.remove_prefix(1);
  }
  if (!w.empty() && w[0] == 'N') {
    h->normal = true;
    w.remove_prefix(1);
  }
  if (!w.empty() && w[0] == '4') {
    h->four = true;
    w.remove_prefix(1);
  }
  if (!w.empty() && w[0] == 'n') {
    h->ndim = true;
    w.remove_prefix(1);
  }
  return w == "OFF";
}

std::string Count(std::int64_t n, const char* what) { return std::to_string(n) + " " + what; }

Mesh ReadBinaryOff(const char* p, const char* end, const OffHeader& h, MeshBuilder& b,
                   Eigen::MatrixXd* colors) {
  ByteReader r(p, end, /*big_endian=*/true);
  std::int32_t nv = 0, nf = 0, ne = 0;
  if (!r.Get(&nv) || !r.Get(&nf) || !r.Get(&ne)) b.Fail("truncated: binary OFF counts are missing");
  const int extra = (h.normal ? 3 : 0) + (h.color ? 4 : 0) + (h.st ? 2 : 0);
  const int per_vertex = (h.four ? 4 : 3) + extra;
  b.CheckAndReserve(nv, nf, 4 * per_vertex, 20, r.remaining());
  for (std::int32_t i = 0; i < nv; ++i) {
    float x[4] = {0, 0, 0, 1};
    float e[9] = {};
    bool ok = true;
    for (int k = 0; k < (h.four ? 4 : 3); ++k) ok = r.Get(&x[k]) && ok;
    for (int k = 0; k < extra; ++k) ok = r.Get(&e[k]) && ok;
    if (!ok) b.Fail("truncated: the file ends in vertex " + std::to_string(i));
    const double w = h.four ? x[3] : 1.0;
    b.AddVertex(x[0] / w, x[1] / w, x[2] / w, 0);
    if (h.color) {
      const int c0 = h.normal ? 3 : 0;
      b.AddColor(e[c0], e[c0 + 1], e[c0 + 2]);
    }
  }
  for (std::int32_t f = 0; f < nf; ++f) {
    std::int32_t k = 0;
    if (!r.Get(&k))
      b.Fail("truncated: the file ends after " + Count(f, "of ") + Count(nf, "faces"));
    if (k < 3)
      b.Fail("face " + std::to_string(f) + " has " + std::to_string(k) +
             " corners; at least 3 are needed");
    if (r.remaining() < 4 * static_cast<std::int64_t>(k) + 4)
      b.Fail("truncated: face " + std::to_string(f) + " announces " + std::to_string(k) +
             " corners");
    b.BeginFace(f, 0);
    for (std::int32_t j = 0; j < k; ++j) {
      std::int32_t idx = 0;
      r.Get(&idx);
      b.Corner(idx, nv);
    }
    b.EndFace();
    std::int32_t ncol = 0;
    r.Get(&ncol);
    if (ncol < 0 || ncol > 4 || r.remaining() < 4 * ncol)
      b.Fail("face " + std::to_string(f) + " has a bad colour count (" + std::to_string(ncol) +
             ")");
    r.Skip(4 * ncol);  // checked above
  }
  if (!r.AtEnd())
    b.Fail(std::to_string(r.remaining()) + " bytes of data after the " + Count(nf, "faces") +
           " the header announces");
  return b.Finish(colors);
}

}  // namespace

Mesh ReadOff(std::string_view data, MeshBuilder& b, Eigen::MatrixXd* colors) {
  const char* begin = data.data();
  const char* end = begin + data.size();
  if (data.substr(0, 3) == "\xEF\xBB\xBF") begin += 3;
  TextCursor cur(begin, end);
  cur.SkipSpaceAndComments();
  std::string_view head;
  OffHeader h;
  if (!cur.NextOnLine(&head) || !ParseOffKeyword(head, &h)) {
    if (LooksBinary(data.substr(0, 4096)))
      b.Fail("not an OFF file (binary data where the 'OFF' header should be)");
    b.Fail("not an OFF file (it starts with " + Quote(head) + ", not 'OFF')");
  }
  std::string_view t;
  std::string_view counts[3];
  int ncounts = 0;
  bool binary = false;
  while (cur.NextOnLine(&t)) {
    if (ncounts == 0 && t == "BINARY") {
      binary = true;
      break;
    }
    if (ncounts < 3) counts[ncounts++] = t;
  }
  if (binary) {
    if (h.ndim) b.Fail("binary nOFF files are not supported");
    cur.SkipLine();
    return ReadBinaryOff(cur.pos(), end, h, b, colors);
  }
  if (LooksBinary(data)) b.Fail("binary data in a text OFF file");
  int next = 0;  // counts[next] is the next unread header token
  auto next_header_line = [&]() {
    if (next < ncounts) return;
    cur.SkipLine();
    cur.SkipSpaceAndComments();
    if (cur.AtEnd()) b.Fail("header only: the vertex and face counts are missing");
    ncounts = 0;
    next = 0;
    while (ncounts < 3 && cur.NextOnLine(&t)) counts[ncounts++] = t;
  };
  if (h.ndim) {
    next_header_line();
    std::int64_t dim = 0;
    if (!ParseInt64(counts[next], &dim) || dim != 3)
      b.FailAt(cur.line(),
               "only 3-dimensional nOFF files are supported, got dimension " + Quote(counts[next]));
    ++next;
  }
  next_header_line();
  const int counts_line = cur.line();
  std::int64_t nv = 0, nf = 0;
  if (ncounts - next < 2)
    b.FailAt(counts_line, "expected the vertex and face counts after the header");
  if (!ParseInt64(counts[next], &nv))
    b.FailAt(counts_line, "bad vertex count " + Quote(counts[next]));
  if (!ParseInt64(counts[next + 1], &nf))
    b.FailAt(counts_line, "bad face count " + Quote(counts[next + 1]));
  cur.SkipLine();
  b.CheckAndReserve(nv, nf, 6, 8, cur.remaining());

  bool decimal_colors = false;
  const int ncoords = h.four ? 4 : 3;
  for (std::int64_t i = 0; i < nv; ++i) {
    cur.SkipSpaceAndComments();
    if (cur.AtEnd())
      b.Fail("truncated: the file ends after " + Count(i, "of ") + Count(nv, "vertices"));
    const int line = cur.line();
    double x[4] = {0, 0, 0, 1};
    for (int k = 0; k < ncoords; ++k) {
      if (!cur.NextOnLine(&t))
        b.FailAt(line, "vertex " + std::to_string(i) + " has " + std::to_string(k) +
                           " coordinates; " + std::to_string(ncoords) + " are needed");
      if (!ParseDouble(t, &x[k])) b.FailAt(line, "expected a number, got " + Quote(t));
    }
    if (h.four) {
      x[0] /= x[3];
      x[1] /= x[3];
      x[2] /= x[3];
    }
    b.AddVertex(x[0], x[1], x[2], line);
    if (h.normal)
      for (int k = 0; k < 3; ++k) cur.NextOnLine(&t);
    if (h.color) {
      double c[3];
      int k = 0;
      for (; k < 3 && cur.NextOnLine(&t) && ParseDouble(t, &c[k]); ++k)
        if (t.find_first_of(".eE") != std::string_view::npos) decimal_colors = true;
      if (k == 3)
        b.AddColor(c[0], c[1], c[2]);
      else
        b.DropColors();
    }
    cur.SkipLine();
  }
  if (!decimal_colors) b.ScaleColors(1.0 / 255.0);  // integer colours are 0..255

  for (std::int64_t f = 0; f < nf; ++f) {
    cur.SkipSpaceAndComments();
    if (cur.AtEnd())
      b.Fail("truncated: the file ends after " + Count(f, "of ") + Count(nf, "faces"));
    const int line = cur.line();
    std::int64_t k = 0;
    cur.NextOnLine(&t);
    if (!ParseInt64(t, &k)) b.FailAt(line, "expected the corner count of a face, got " + Quote(t));
    if (k < 3)
      b.FailAt(line, "face " + std::to_string(f) + " has " + std::to_string(k) +
                         " corners; at least 3 are needed");
    b.BeginFace(f, line);
    for (std::int64_t j = 0; j < k; ++j) {
      if (!cur.NextOnLine(&t))
        b.FailAt(line, "face " + std::to_string(f) + " announces " + std::to_string(k) +
                           " corners but lists " + std::to_string(j));
      std::int64_t idx = 0;
      if (!ParseInt64(t, &idx)) b.FailAt(line, "expected a vertex index, got " + Quote(t));
      b.Corner(idx, nv);
    }
    b.EndFace();
    cur.SkipLine();  // a face colour, if any
  }
  cur.SkipSpaceAndComments();
  if (!cur.AtEnd())
    b.FailAt(cur.line(), "more data after the " + Count(nf, "faces") + " the header announces");
  return b.Finish(colors);
}

}  // namespace pcofm::internal
