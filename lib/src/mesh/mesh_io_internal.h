// Internal to the mesh readers and writers: a text cursor, a binary reader and
// the builder that collects a mesh while checking it. Not part of the public API.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pcofm/error.h"
#include "pcofm/mesh/mesh.h"
#include "pcofm/mesh/mesh_io.h"

namespace pcofm::internal {

// A token quoted for an error message: at most 24 characters, control and
// non-ASCII bytes shown as '?', so that a message stays one printable line.
std::string Quote(std::string_view token);

// Strict number parsing of a whole token (locale-independent; a leading '+'
// is allowed). Non-finite values parse; callers check.
bool ParseDouble(std::string_view token, double* out);
bool ParseInt64(std::string_view token, std::int64_t* out);

// True if the bytes hold a NUL or other control characters that no text mesh
// format contains (tab, CR, LF, FF, VT are fine).
bool LooksBinary(std::string_view bytes);

// Walks text one token at a time, counting lines for error messages.
class TextCursor {
 public:
  TextCursor(const char* begin, const char* end) : p_(begin), end_(end) {}

  bool AtEnd() const { return p_ >= end_; }
  int line() const { return line_; }
  const char* pos() const { return p_; }
  std::int64_t remaining() const { return end_ - p_; }

  // Skips spaces and tabs (and CR, and "\" + newline if continuations are on)
  // but not newlines.
  void SkipBlanks() {
    while (p_ < end_) {
      const char c = *p_;
      if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++p_;
      } else if (c == '\\' && continuation_ && p_ + 1 < end_ &&
                 (p_[1] == '\n' || (p_[1] == '\r' && p_ + 2 < end_ && p_[2] == '\n'))) {
        p_ += p_[1] == '\n' ? 2 : 3;
        ++line_;
      } else {
        break;
      }
    }
  }
  // Skips whitespace, newlines and `comment`-to-end-of-line comments.
  void SkipSpaceAndComments(char comment = '#') {
    for (;;) {
      SkipBlanks();
      if (p_ >= end_) return;
      if (*p_ == '\n') {
        ++p_;
        ++line_;
      } else if (comment != '\0' && *p_ == comment) {
        SkipLine();
      } else {
        return;
      }
    }
  }
  // Moves past the next newline (or to the end).
  void SkipLine() {
    const void* nl = std::memchr(p_, '\n', static_cast<size_t>(end_ - p_));
    if (nl == nullptr) {
      p_ = end_;
    } else {
      p_ = static_cast<const char*>(nl) + 1;
      ++line_;
    }
  }
  // The next token on the current line, stopping at whitespace or `comment`;
  // false at the end of the line (the newline is not consumed).
  bool NextOnLine(std::string_view* token, char comment = '#') {
    SkipBlanks();
    if (p_ >= end_ || *p_ == '\n' || (comment != '\0' && *p_ == comment)) return false;
    const char* b = p_;
    while (p_ < end_) {
      const char c = *p_;
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v' ||
          (comment != '\0' && c == comment))
        break;
      ++p_;
    }
    *token = std::string_view(b, static_cast<size_t>(p_ - b));
    return true;
  }
  // The next token anywhere (newlines are whitespace; no comments); false at the end.
  bool Next(std::string_view* token) {
    for (;;) {
      SkipBlanks();
      if (p_ < end_ && *p_ == '\n') {
        ++p_;
        ++line_;
        continue;
      }
      break;
    }
    return NextOnLine(token, '\0');
  }
  void set_continuation(bool on) { continuation_ = on; }

 private:
  const char* p_;
  const char* end_;
  int line_ = 1;
  bool continuation_ = false;
};

// Reads fixed-size binary values with bounds checks.
class ByteReader {
 public:
  ByteReader(const char* begin, const char* end, bool big_endian)
      : begin_(begin), p_(begin), end_(end), big_endian_(big_endian) {}
  std::int64_t remaining() const { return end_ - p_; }
  std::int64_t offset() const { return p_ - begin_; }
  bool AtEnd() const { return p_ >= end_; }
  // Copies n bytes into out (host order after a swap if needed); false if short.
  bool Read(void* out, int n) {
    if (end_ - p_ < n) return false;
    unsigned char* o = static_cast<unsigned char*>(out);
    if (big_endian_ != kHostBigEndian) {
      for (int i = 0; i < n; ++i) o[i] = static_cast<unsigned char>(p_[n - 1 - i]);
    } else {
      std::memcpy(o, p_, static_cast<size_t>(n));
    }
    p_ += n;
    return true;
  }
  template <typename T>
  bool Get(T* out) {
    return Read(out, sizeof(T));
  }
  // Moves n bytes on; false (and no move) if fewer remain.
  bool Skip(std::int64_t n) {
    if (n < 0 || n > end_ - p_) return false;
    p_ += n;
    return true;
  }

  static const bool kHostBigEndian;

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
  bool big_endian_;
};

// Collects vertices and triangles, enforcing LoadOptions; every reader ends with
// Finish, which makes the last checks and hands over the mesh.
class MeshBuilder {
 public:
  MeshBuilder(std::string name, const LoadOptions& options)
      : name_(std::move(name)), options_(options) {}

  [[noreturn]] void Fail(const std::string& problem) const;
  [[noreturn]] void FailAt(int line, const std::string& problem) const;

  const std::string& name() const { return name_; }
  const LoadOptions& options() const { return options_; }

  // Checks announced counts against the options and against `bytes_left`, given
  // the fewest bytes one vertex and one face can take; then reserves storage.
  void CheckAndReserve(std::int64_t num_vertices, std::int64_t num_faces,
                       std::int64_t min_vertex_bytes, std::int64_t min_face_bytes,
                       std::int64_t bytes_left, const char* what = "the header");

  std::int64_t num_vertices() const { return static_cast<std::int64_t>(v_.size() / 3); }
  std::int64_t num_triangles() const { return static_cast<std::int64_t>(f_.size() / 3); }

  // `line` (> 0) is quoted in errors, else `index` (the vertex number).
  void AddVertex(double x, double y, double z, int line);
  void AddColor(double r, double g, double b) {
    c_.push_back(r);
    c_.push_back(g);
    c_.push_back(b);
  }
  void DropColors() { drop_colors_ = true; }
  void ScaleColors(double s) {
    for (double& c : c_) c *= s;
  }

  // Polygon corners, validated against [0, num_vertices): Begin, Corner..., End.
  // `face` is the 0-based face number in the file, `line` its line (0 if binary).
  void BeginFace(std::int64_t face, int line) {
    face_ = face;
    face_line_ = line;
    corners_ = 0;
  }
  void Corner(std::int64_t index, std::int64_t num_vertices);
  void EndFace();

  // Checks min_vertices and at least one face; moves the data into a Mesh.
  Mesh Finish(Eigen::MatrixXd* vertex_colors);

 private:
  std::string FaceWhere() const;

  std::string name_;
  LoadOptions options_;
  std::vector<double> v_;
  std::vector<int> f_;
  std::vector<double> c_;
  bool drop_colors_ = false;
  std::int64_t face_ = 0;
  int face_line_ = 0;
  int corners_ = 0;
  int first_ = 0, prev_ = 0;
};

// The readers: `data` is the whole (decompressed) file.
Mesh ReadOff(std::string_view data, MeshBuilder& builder, Eigen::MatrixXd* colors);
Mesh ReadObj(std::string_view data, MeshBuilder& builder, Eigen::MatrixXd* colors);
Mesh ReadPly(std::string_view data, MeshBuilder& builder, Eigen::MatrixXd* colors);
Mesh ReadStl(std::string_view data, MeshBuilder& builder, Eigen::MatrixXd* colors);

// xz: magic bytes, and in-memory (de)compression.
bool IsXz(std::string_view data);
std::string DecompressXz(std::string_view data, const std::string& name, std::int64_t max_bytes);
std::string CompressXz(std::string_view data, const std::string& name);

}  // namespace pcofm::internal
