// OBJ reader: v and f statements; everything else is skipped.
#include <cctype>
#include <string>

#include "mesh/mesh_io_internal.h"

namespace pcofm::internal {

Mesh ReadObj(std::string_view data, MeshBuilder& b, Eigen::MatrixXd* colors) {
  if (LooksBinary(data)) b.Fail("binary data in a text OBJ file");
  const char* begin = data.data();
  if (data.substr(0, 3) == "\xEF\xBB\xBF") begin += 3;
  TextCursor cur(begin, data.data() + data.size());
  cur.set_continuation(true);
  std::string_view kw, t;
  std::int64_t face = 0;
  bool any_color = false, all_color = true;
  // Faces are counted from the file's size only: OBJ has no header to check.
  for (;;) {
    cur.SkipSpaceAndComments('#');
    if (cur.AtEnd()) break;
    const int line = cur.line();
    cur.NextOnLine(&kw);
    if (kw == "v") {
      double x[6];
      int k = 0;
      for (; k < 6 && cur.NextOnLine(&t); ++k)
        if (!ParseDouble(t, &x[k])) b.FailAt(line, "expected a number, got " + Quote(t));
      if (k < 3) b.FailAt(line, "a vertex needs 3 coordinates, this one has " + std::to_string(k));
      b.AddVertex(x[0], x[1], x[2], line);
      if (k == 6) {
        b.AddColor(x[3], x[4], x[5]);
        any_color = true;
      } else {
        all_color = false;
      }
    } else if (kw == "f") {
      const std::int64_t nv = b.num_vertices();
      b.BeginFace(face, line);
      while (cur.NextOnLine(&t)) {
        const std::string_view head = t.substr(0, t.find('/'));
        std::int64_t idx = 0;
        if (!ParseInt64(head, &idx)) b.FailAt(line, "bad face corner " + Quote(t));
        if (idx == 0) b.FailAt(line, "vertex index 0 is invalid (OBJ counts from 1)");
        const std::int64_t resolved = idx > 0 ? idx - 1 : nv + idx;
        if (resolved < 0 || resolved >= nv)
          b.FailAt(line, "face refers to vertex " + std::to_string(idx) + ", but only " +
                             std::to_string(nv) + " vertices are defined above it");
        b.Corner(resolved, nv);
      }
      b.EndFace();
      ++face;
    } else if (!std::isalpha(static_cast<unsigned char>(kw[0]))) {
      b.FailAt(line, "unexpected " + Quote(kw) + " (not an OBJ statement)");
    }
    // vt, vn, vp, g, o, s, l, p, usemtl, mtllib, ...: ignored.
    cur.SkipLine();
  }
  if (!(any_color && all_color)) b.DropColors();
  return b.Finish(colors);
}

}  // namespace pcofm::internal
