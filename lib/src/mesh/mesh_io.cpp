// Mesh loading (dispatch, decompression, shared checks) and writing.
#include "pcofm/mesh/mesh_io.h"

#include <glog/logging.h>
#include <lzma.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <ostream>
#include <string_view>

#include "mesh/mesh_io_internal.h"
#include "pcofm/error.h"
#include "pcofm/mesh/atomic_file.h"

namespace pcofm {
namespace internal {

namespace {
constexpr std::uint16_t kEndianProbe = 1;
}  // namespace
const bool ByteReader::kHostBigEndian = *reinterpret_cast<const unsigned char*>(&kEndianProbe) == 0;

std::string Quote(std::string_view token) {
  std::string out = "'";
  const size_t n = std::min<size_t>(token.size(), 24);
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > n) out += "...";
  return out + "'";
}

bool ParseDouble(std::string_view t, double* out) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), *out);
  if (r.ec == std::errc::result_out_of_range && r.ptr == t.data() + t.size()) {
    // Rare: let strtod decide between overflow (+-inf, reported as non-finite
    // by the caller) and underflow (0 or a denormal).
    *out = std::strtod(std::string(t).c_str(), nullptr);
    return true;
  }
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool ParseInt64(std::string_view t, std::int64_t* out) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), *out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool LooksBinary(std::string_view bytes) {
  if (std::memchr(bytes.data(), '\0', bytes.size()) != nullptr) return true;
  const size_t n = std::min<size_t>(bytes.size(), 4096);
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(bytes[i]);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v') return true;
    if (c == 0x7f) return true;
  }
  return false;
}

// ---- MeshBuilder -----------------------------------------------------------

void MeshBuilder::Fail(const std::string& problem) const { throw Error(name_, problem); }

void MeshBuilder::FailAt(int line, const std::string& problem) const {
  if (line > 0) throw Error(name_, "line " + std::to_string(line) + ": " + problem);
  throw Error(name_, problem);
}

void MeshBuilder::CheckAndReserve(std::int64_t nv, std::int64_t nf, std::int64_t min_vertex_bytes,
                                  std::int64_t min_face_bytes, std::int64_t bytes_left,
                                  const char* what) {
  const std::string w = what;
  if (nv < 0 || nf < 0) Fail(w + " announces a negative count");
  const std::int64_t vmax = std::min<std::int64_t>(options_.max_vertices, INT_MAX);
  const std::int64_t fmax = std::min<std::int64_t>(options_.max_faces, INT_MAX);
  if (nv > vmax)
    Fail(w + " announces " + std::to_string(nv) + " vertices, more than the limit of " +
         std::to_string(vmax));
  if (nf > fmax)
    Fail(w + " announces " + std::to_string(nf) + " faces, more than the limit of " +
         std::to_string(fmax));
  // The last separator may be missing, hence the one byte of slack. Divisions
  // first, so that no product can overflow.
  const std::int64_t room = std::max<std::int64_t>(bytes_left, 0) + 1;
  const bool fits =
      (min_vertex_bytes <= 0 || nv <= room / min_vertex_bytes) &&
      (min_face_bytes <= 0 ||
       nf <= (room - nv * std::max<std::int64_t>(min_vertex_bytes, 0)) / min_face_bytes);
  if (!fits)
    Fail("truncated: " + w + " announces " + std::to_string(nv) + " vertices and " +
         std::to_string(nf) + " faces, more than the remaining " + std::to_string(bytes_left) +
         " bytes can hold");
  v_.reserve(static_cast<size_t>(3 * nv));
  f_.reserve(static_cast<size_t>(3 * nf));
}

void MeshBuilder::AddVertex(double x, double y, double z, int line) {
  const std::int64_t index = num_vertices();
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    FailAt(line, "vertex " + std::to_string(index) + " has a non-finite coordinate");
  if (index >= std::min<std::int64_t>(options_.max_vertices, INT_MAX))
    Fail("more than " + std::to_string(options_.max_vertices) + " vertices");
  v_.push_back(x);
  v_.push_back(y);
  v_.push_back(z);
}

std::string MeshBuilder::FaceWhere() const {
  std::string s;
  if (face_line_ > 0) s = "line " + std::to_string(face_line_) + ": ";
  return s + "face " + std::to_string(face_);
}

void MeshBuilder::Corner(std::int64_t index, std::int64_t nv) {
  if (index < 0) Fail(FaceWhere() + " has a negative vertex index (" + std::to_string(index) + ")");
  if (index >= nv)
    Fail(FaceWhere() + " refers to vertex " + std::to_string(index) + ", but there are only " +
         std::to_string(nv) + " vertices");
  const int i = static_cast<int>(index);
  if (corners_ == 0) {
    first_ = i;
  } else if (corners_ >= 2) {
    if (num_triangles() >= std::min<std::int64_t>(options_.max_faces, INT_MAX))
      Fail("more than " + std::to_string(options_.max_faces) + " faces");
    f_.push_back(first_);
    f_.push_back(prev_);
    f_.push_back(i);
  }
  prev_ = i;
  if (corners_ < INT_MAX) ++corners_;
}

void MeshBuilder::EndFace() {
  if (corners_ < 3)
    Fail(FaceWhere() + " has " + std::to_string(corners_) +
         (corners_ == 1 ? " corner" : " corners") + "; at least 3 are needed");
}

Mesh MeshBuilder::Finish(Eigen::MatrixXd* vertex_colors) {
  const std::int64_t nv = num_vertices();
  if (nv < options_.min_vertices)
    Fail((nv == 0 ? std::string("no vertices") : "only " + std::to_string(nv) + " vertices") +
         "; at least " + std::to_string(options_.min_vertices) + " are needed");
  if (f_.empty()) Fail("no faces");
  Mesh m;
  m.V.resize(nv, 3);
  for (std::int64_t i = 0; i < nv; ++i)
    for (int j = 0; j < 3; ++j) m.V(i, j) = v_[static_cast<size_t>(3 * i + j)];
  const std::int64_t nf = num_triangles();
  m.F.resize(nf, 3);
  for (std::int64_t i = 0; i < nf; ++i)
    for (int j = 0; j < 3; ++j) m.F(i, j) = f_[static_cast<size_t>(3 * i + j)];
  if (vertex_colors != nullptr) {
    vertex_colors->resize(0, 0);
    if (!drop_colors_ && c_.size() == v_.size()) {
      vertex_colors->resize(nv, 3);
      for (std::int64_t i = 0; i < nv; ++i)
        for (int j = 0; j < 3; ++j)
          (*vertex_colors)(i, j) = std::clamp(c_[static_cast<size_t>(3 * i + j)], 0.0, 1.0);
    }
  }
  return m;
}

// ---- xz ---------------------------------------------------------------------

bool IsXz(std::string_view d) {
  static const char kMagic[6] = {'\xFD', '7', 'z', 'X', 'Z', '\0'};
  return d.size() >= 6 && std::memcmp(d.data(), kMagic, 6) == 0;
}

namespace {
struct LzmaGuard {
  lzma_stream* s;
  ~LzmaGuard() { lzma_end(s); }
};
}  // namespace

std::string DecompressXz(std::string_view data, const std::string& name, std::int64_t max_bytes) {
  lzma_stream strm = LZMA_STREAM_INIT;
  // xz's presets need at most 65 MiB to decompress; a header asking for more
  // than kMemLimit is refused rather than allocated.
  constexpr std::uint64_t kMemLimit = std::uint64_t{256} << 20;
  if (lzma_stream_decoder(&strm, kMemLimit, LZMA_CONCATENATED) != LZMA_OK)
    throw Error(name, "cannot start the xz decoder");
  LzmaGuard guard{&strm};
  strm.next_in = reinterpret_cast<const uint8_t*>(data.data());
  strm.avail_in = data.size();
  std::string out;
  // Text meshes compress about 4:1; grow geometrically from there.
  size_t cap = std::max<size_t>(1 << 16, std::min<size_t>(data.size() * 5, size_t{1} << 30));
  if (static_cast<std::int64_t>(cap) > max_bytes) cap = static_cast<size_t>(max_bytes) + 1;
  out.resize(cap);
  size_t pos = 0;
  for (;;) {
    strm.next_out = reinterpret_cast<uint8_t*>(&out[pos]);
    strm.avail_out = out.size() - pos;
    const lzma_ret ret = lzma_code(&strm, LZMA_FINISH);
    pos = out.size() - strm.avail_out;
    if (static_cast<std::int64_t>(pos) > max_bytes)
      throw Error(name, "decompresses to more than " + std::to_string(max_bytes) + " bytes");
    if (ret == LZMA_STREAM_END) break;
    if (ret == LZMA_OK) {
      if (strm.avail_out == 0) {
        size_t next = out.size() * 2;
        if (static_cast<std::int64_t>(next) > max_bytes) next = static_cast<size_t>(max_bytes) + 1;
        if (next <= out.size()) next = out.size() + 1;
        out.resize(next);
      }
      continue;
    }
    switch (ret) {
      case LZMA_FORMAT_ERROR:
        throw Error(name, "not valid xz data");
      case LZMA_DATA_ERROR:
        throw Error(name, "corrupt xz data");
      case LZMA_BUF_ERROR:
        throw Error(name, "truncated xz data");
      case LZMA_MEMLIMIT_ERROR:
        throw Error(name, "xz data needs more than 256 MiB of memory to decompress");
      case LZMA_MEM_ERROR:
        throw Error(name, "out of memory while decompressing");
      case LZMA_OPTIONS_ERROR:
        throw Error(name, "unsupported xz options");
      default:
        throw Error(name, "xz decompression failed (code " + std::to_string(ret) + ")");
    }
  }
  out.resize(pos);
  return out;
}

std::string CompressXz(std::string_view data, const std::string& name) {
  std::string out(lzma_stream_buffer_bound(data.size()), '\0');
  size_t pos = 0;
  const lzma_ret ret = lzma_easy_buffer_encode(
      6, LZMA_CHECK_CRC64, nullptr, reinterpret_cast<const uint8_t*>(data.data()), data.size(),
      reinterpret_cast<uint8_t*>(out.data()), &pos, out.size());
  if (ret != LZMA_OK) throw Error(name, "xz compression failed (code " + std::to_string(ret) + ")");
  out.resize(pos);
  return out;
}

}  // namespace internal

// ---- formats ------------------------------------------------------------------

namespace {

using internal::MeshBuilder;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Recognises OFF, PLY, ASCII STL and OBJ by their first bytes; kAuto if unsure.
MeshFormat SniffFormat(std::string_view d) {
  if (d.size() >= 3 && d.substr(0, 3) == "\xEF\xBB\xBF") d.remove_prefix(3);
  size_t i = 0;
  while (i < d.size() && std::isspace(static_cast<unsigned char>(d[i]))) ++i;
  d.remove_prefix(i);
  if (d.size() >= 4 && d.substr(0, 3) == "ply" && (d[3] == '\n' || d[3] == '\r'))
    return MeshFormat::kPly;
  size_t n = 0;
  while (n < d.size() && std::isalnum(static_cast<unsigned char>(d[n]))) ++n;
  const std::string_view word = d.substr(0, n);
  if (word.size() >= 3 && word.substr(word.size() - 3) == "OFF" &&
      word.find_first_not_of("STCN4nOF") == std::string_view::npos)
    return MeshFormat::kOff;
  if (word == "solid") return MeshFormat::kStl;
  // OBJ: the first statement (after comments) is one of the common keywords.
  internal::TextCursor cur(d.data(), d.data() + d.size());
  cur.SkipSpaceAndComments('#');
  std::string_view kw;
  if (cur.NextOnLine(&kw)) {
    static const char* kObjWords[] = {"v", "vt", "vn", "f", "o", "g", "s", "mtllib", "usemtl"};
    for (const char* w : kObjWords)
      if (kw == w) return MeshFormat::kObj;
  }
  return MeshFormat::kAuto;
}

}  // namespace

MeshFormat FormatFromName(const std::string& name) {
  const std::string n = Lower(name);
  if (n == "off") return MeshFormat::kOff;
  if (n == "obj") return MeshFormat::kObj;
  if (n == "ply") return MeshFormat::kPly;
  if (n == "stl") return MeshFormat::kStl;
  return MeshFormat::kAuto;
}

const char* FormatName(MeshFormat format) {
  switch (format) {
    case MeshFormat::kOff:
      return "off";
    case MeshFormat::kObj:
      return "obj";
    case MeshFormat::kPly:
      return "ply";
    case MeshFormat::kStl:
      return "stl";
    case MeshFormat::kAuto:
      break;
  }
  return "auto";
}

MeshFormat FormatFromPath(const std::string& path) {
  std::string p = Lower(path);
  const auto slash = p.find_last_of('/');
  if (slash != std::string::npos) p = p.substr(slash + 1);
  if (EndsWith(p, ".xz")) p.resize(p.size() - 3);
  const auto dot = p.find_last_of('.');
  if (dot == std::string::npos || dot == 0) return MeshFormat::kAuto;
  return FormatFromName(p.substr(dot + 1));
}

Mesh ReadMesh(const std::string& bytes, const std::string& name, const LoadOptions& options,
              Eigen::MatrixXd* vertex_colors) {
  std::string_view data(bytes);
  std::string decompressed;
  constexpr const char* kSpace = " \t\r\n\f\v";
  if (data.find_first_not_of(kSpace) == std::string_view::npos) throw Error(name, "empty file");
  if (internal::IsXz(data)) {
    decompressed = internal::DecompressXz(data, name, options.max_bytes);
    data = decompressed;
  } else if (EndsWith(Lower(name), ".xz")) {
    throw Error(name, "not valid xz data");
  } else if (data.size() >= 2 && data[0] == '\x1f' && data[1] == '\x8b') {
    throw Error(name, "gzip-compressed data is not supported (decompress it, or use xz)");
  }
  if (data.find_first_not_of(kSpace) == std::string_view::npos) throw Error(name, "empty file");
  MeshFormat format = options.format;
  if (format == MeshFormat::kAuto) format = FormatFromPath(name);
  if (format == MeshFormat::kAuto) format = SniffFormat(data);
  if (format == MeshFormat::kAuto)
    throw Error(name, "unknown mesh format (expected .off, .obj, .ply or .stl)");
  MeshBuilder builder(name, options);
  Eigen::MatrixXd colors;
  Mesh mesh;
  switch (format) {
    case MeshFormat::kOff:
      mesh = internal::ReadOff(data, builder, &colors);
      break;
    case MeshFormat::kObj:
      mesh = internal::ReadObj(data, builder, &colors);
      break;
    case MeshFormat::kPly:
      mesh = internal::ReadPly(data, builder, &colors);
      break;
    case MeshFormat::kStl:
      mesh = internal::ReadStl(data, builder, &colors);
      break;
    case MeshFormat::kAuto:
      break;
  }
  if (vertex_colors != nullptr) *vertex_colors = std::move(colors);
  return mesh;
}

Mesh LoadMesh(const std::string& path, const LoadOptions& options, Eigen::MatrixXd* vertex_colors) {
  const auto start = std::chrono::steady_clock::now();
  const std::string name = path == "-" ? "<stdin>" : path;
  const std::string bytes = ReadFileToString(path, options.max_bytes);
  LoadOptions o = options;
  if (o.format == MeshFormat::kAuto) o.format = FormatFromPath(path);
  Mesh mesh = ReadMesh(bytes, name, o, vertex_colors);
  VLOG(1) << "loaded " << name << ": " << mesh.num_vertices() << " vertices, " << mesh.num_faces()
          << " faces in "
          << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
          << " s";
  return mesh;
}

// ---- writing --------------------------------------------------------------------

namespace {

// Appends formatted numbers to a buffer that is handed to a stream in large chunks.
class Out {
 public:
  explicit Out(std::ostream* os) : os_(os) { buf_.reserve(kChunk + 256); }
  ~Out() = default;
  void Str(std::string_view s) {
    buf_.append(s);
    MaybeFlush();
  }
  void Char(char c) { buf_.push_back(c); }
  void Float(float x) {
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof(tmp), x);
    buf_.append(tmp, r.ptr);
  }
  void Double(double x) {
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof(tmp), x);
    buf_.append(tmp, r.ptr);
  }
  void Int(std::int64_t x) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof(tmp), x);
    buf_.append(tmp, r.ptr);
  }
  template <typename T>
  void Little(T x) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &x, sizeof(T));
    if (internal::ByteReader::kHostBigEndian) std::reverse(b, b + sizeof(T));
    buf_.append(reinterpret_cast<const char*>(b), sizeof(T));
  }
  void EndLine() {
    buf_.push_back('\n');
    MaybeFlush();
  }
  void MaybeFlush() {
    if (os_ != nullptr && buf_.size() >= kChunk) Flush();
  }
  void Flush() {
    if (os_ != nullptr && !buf_.empty()) {
      os_->write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
      buf_.clear();
    }
  }
  std::string& buffer() { return buf_; }

 private:
  static constexpr size_t kChunk = 1 << 20;
  std::ostream* os_;
  std::string buf_;
};

unsigned char ToByte(double c) { return static_cast<unsigned char>(std::lround(c * 255.0)); }

void WriteOff(Out& o, const Mesh& m, const Eigen::MatrixXd& c) {
  const bool color = c.size() > 0;
  o.Str(color ? "COFF\n" : "OFF\n");
  o.Int(m.V.rows());
  o.Char(' ');
  o.Int(m.F.rows());
  o.Str(" 0");
  o.EndLine();
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    o.Double(m.V(i, 0));
    o.Char(' ');
    o.Double(m.V(i, 1));
    o.Char(' ');
    o.Double(m.V(i, 2));
    if (color) {
      for (int j = 0; j < 3; ++j) {
        o.Char(' ');
        o.Int(ToByte(c(i, j)));
      }
      o.Str(" 255");
    }
    o.EndLine();
  }
  for (Eigen::Index i = 0; i < m.F.rows(); ++i) {
    o.Char('3');
    for (int j = 0; j < 3; ++j) {
      o.Char(' ');
      o.Int(m.F(i, j));
    }
    o.EndLine();
  }
}

void WriteObj(Out& o, const Mesh& m, const Eigen::MatrixXd& c) {
  const bool color = c.size() > 0;
  o.Str("# written by pcofm\n");
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    o.Char('v');
    for (int j = 0; j < 3; ++j) {
      o.Char(' ');
      o.Double(m.V(i, j));
    }
    if (color)
      for (int j = 0; j < 3; ++j) {
        o.Char(' ');
        o.Double(c(i, j));
      }
    o.EndLine();
  }
  for (Eigen::Index i = 0; i < m.F.rows(); ++i) {
    o.Char('f');
    for (int j = 0; j < 3; ++j) {
      o.Char(' ');
      o.Int(std::int64_t{m.F(i, j)} + 1);
    }
    o.EndLine();
  }
}

void WritePly(Out& o, const Mesh& m, const Eigen::MatrixXd& c, bool binary,
              const std::vector<std::pair<std::string, Eigen::VectorXd>>& scalars) {
  const bool color = c.size() > 0;
  o.Str("ply\nformat ");
  o.Str(binary ? "binary_little_endian" : "ascii");
  o.Str(" 1.0\ncomment written by pcofm\nelement vertex ");
  o.Int(m.V.rows());
  o.Str("\nproperty double x\nproperty double y\nproperty double z\n");
  if (color) o.Str("property uchar red\nproperty uchar green\nproperty uchar blue\n");
  for (const auto& [name, values] : scalars) {
    o.Str("property float ");
    o.Str(name);
    o.Char('\n');
  }
  o.Str("element face ");
  o.Int(m.F.rows());
  o.Str("\nproperty list uchar int vertex_indices\nend_header\n");
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    if (binary) {
      for (int j = 0; j < 3; ++j) o.Little(m.V(i, j));
      if (color)
        for (int j = 0; j < 3; ++j) o.Little(ToByte(c(i, j)));
      for (const auto& s : scalars) o.Little(static_cast<float>(s.second(i)));
      o.MaybeFlush();
    } else {
      for (int j = 0; j < 3; ++j) {
        if (j) o.Char(' ');
        o.Double(m.V(i, j));
      }
      if (color)
        for (int j = 0; j < 3; ++j) {
          o.Char(' ');
          o.Int(ToByte(c(i, j)));
        }
      for (const auto& s : scalars) {
        o.Char(' ');
        o.Float(static_cast<float>(s.second(i)));
      }
      o.EndLine();
    }
  }
  for (Eigen::Index i = 0; i < m.F.rows(); ++i) {
    if (binary) {
      o.Little(static_cast<unsigned char>(3));
      for (int j = 0; j < 3; ++j) o.Little(static_cast<std::int32_t>(m.F(i, j)));
      o.MaybeFlush();
    } else {
      o.Char('3');
      for (int j = 0; j < 3; ++j) {
        o.Char(' ');
        o.Int(m.F(i, j));
      }
      o.EndLine();
    }
  }
}

void CheckForSaving(const Mesh& m, const Eigen::MatrixXd& colors) {
  if (m.V.cols() != 3 && m.V.size() > 0)
    throw Error("mesh", "V must be #V x 3, got " + std::to_string(m.V.rows()) + " x " +
                            std::to_string(m.V.cols()));
  if (m.F.cols() != 3 && m.F.size() > 0)
    throw Error("mesh", "F must be #F x 3, got " + std::to_string(m.F.rows()) + " x " +
                            std::to_string(m.F.cols()));
  if (!m.V.allFinite()) throw Error("mesh", "V has non-finite coordinates");
  if (m.F.size() > 0 && (m.F.minCoeff() < 0 || m.F.maxCoeff() >= m.V.rows()))
    throw Error("mesh", "F refers to vertices outside [0, " + std::to_string(m.V.rows()) + ")");
  if (colors.size() == 0) return;
  if (colors.rows() != m.V.rows() || colors.cols() != 3)
    throw Error("vertex_colors", "expected " + std::to_string(m.V.rows()) + " x 3, got " +
                                     std::to_string(colors.rows()) + " x " +
                                     std::to_string(colors.cols()));
  if (!colors.allFinite() || colors.minCoeff() < 0.0 || colors.maxCoeff() > 1.0)
    throw Error("vertex_colors", "values must lie in [0, 1]");
}

void CheckScalars(const Mesh& m,
                  const std::vector<std::pair<std::string, Eigen::VectorXd>>& scalars) {
  std::vector<std::string> names;
  for (const auto& [name, values] : scalars) {
    bool ok =
        !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_');
    for (char ch : name) ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
    if (!ok) throw Error("vertex_scalars", "bad property name '" + name + "'");
    for (const char* taken : {"x", "y", "z", "red", "green", "blue"})
      if (name == taken) throw Error("vertex_scalars", "'" + name + "' is a built-in property");
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw Error("vertex_scalars", "'" + name + "' given twice");
    names.push_back(name);
    if (values.size() != m.V.rows())
      throw Error("vertex_scalars", "'" + name + "' has " + std::to_string(values.size()) +
                                        " values for " + std::to_string(m.V.rows()) + " vertices");
    if (!values.allFinite()) throw Error("vertex_scalars", "'" + name + "' has non-finite values");
  }
}

}  // namespace

void SaveMesh(const std::string& path, const Mesh& mesh, const Eigen::MatrixXd& vertex_colors,
              const SaveOptions& options) {
  MeshFormat format = options.format == MeshFormat::kAuto ? FormatFromPath(path) : options.format;
  if (format == MeshFormat::kAuto)
    throw Error(path, "unknown output format (expected .off, .obj or .ply)");
  if (format == MeshFormat::kStl)
    throw Error(path, "writing STL is not supported (use .off, .obj or .ply)");
  if (options.binary && format != MeshFormat::kPly)
    throw Error(path, "binary output is only available for PLY");
  CheckForSaving(mesh, vertex_colors);
  if (!options.vertex_scalars.empty() && format != MeshFormat::kPly)
    throw Error(path, "per-vertex scalar properties need PLY output (.ply)");
  CheckScalars(mesh, options.vertex_scalars);
  const bool xz = EndsWith(Lower(path), ".xz");
  auto emit = [&](Out& o) {
    switch (format) {
      case MeshFormat::kOff:
        WriteOff(o, mesh, vertex_colors);
        break;
      case MeshFormat::kObj:
        WriteObj(o, mesh, vertex_colors);
        break;
      case MeshFormat::kPly:
        WritePly(o, mesh, vertex_colors, options.binary, options.vertex_scalars);
        break;
      default:
        break;
    }
  };
  if (xz) {
    Out o(nullptr);
    emit(o);
    const std::string packed = internal::CompressXz(o.buffer(), path);
    WriteFileAtomically(
        path,
        [&](std::ostream& os) {
          os.write(packed.data(), static_cast<std::streamsize>(packed.size()));
        },
        true);
    return;
  }
  WriteFileAtomically(
      path,
      [&](std::ostream& os) {
        Out o(&os);
        emit(o);
        o.Flush();
      },
      options.binary);
}

}  // namespace pcofm
