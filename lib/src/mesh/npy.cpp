#include "pcofm/mesh/npy.h"

#include <cstdint>
#include <cstring>
#include <regex>
#include <sstream>
#include <vector>

#include "pcofm/error.h"
#include "pcofm/mesh/atomic_file.h"

namespace pcofm {
namespace {

constexpr char kMagic[] = "\x93NUMPY";

template <typename Scalar>
void Save(const std::string& path, const char* descr, const Scalar* data, Eigen::Index rows,
          Eigen::Index cols) {
  std::string header = std::string("{'descr': '") + descr + "', 'fortran_order': True, 'shape': (" +
                       std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n', padded to a multiple of 64.
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  WriteFileAtomically(
      path,
      [&](std::ostream& os) {
        os.write(kMagic, 6);
        const char version[2] = {1, 0};
        os.write(version, 2);
        const std::uint16_t len = static_cast<std::uint16_t>(header.size());
        const char len_le[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
        os.write(len_le, 2);
        os.write(header.data(), static_cast<std::streamsize>(header.size()));
        os.write(reinterpret_cast<const char*>(data),
                 static_cast<std::streamsize>(sizeof(Scalar) * rows * cols));
      },
      /*binary=*/true);
}

template <typename Scalar>
void Convert(const char* bytes, Eigen::Index n, double* out) {
  for (Eigen::Index i = 0; i < n; ++i) {
    Scalar v;
    std::memcpy(&v, bytes + i * sizeof(Scalar), sizeof(Scalar));
    out[i] = static_cast<double>(v);
  }
}

}  // namespace

void SaveNpy(const std::string& path, const Eigen::MatrixXd& M) {
  Save(path, "<f8", M.data(), M.rows(), M.cols());
}

void SaveNpy(const std::string& path, const Eigen::MatrixXi& M) {
  static_assert(sizeof(int) == 4, "int32 expected");
  Save(path, "<i4", M.data(), M.rows(), M.cols());
}

Eigen::MatrixXd LoadNpy(const std::string& path) {
  const std::string s = ReadFileToString(path);
  auto bad = [&](const std::string& problem) { return Error(path, problem); };
  if (s.size() < 10 || s.compare(0, 6, kMagic, 6) != 0) throw bad("not a .npy file (no magic)");
  const int major = static_cast<unsigned char>(s[6]);
  size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(s[8]) | (static_cast<unsigned char>(s[9]) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (s.size() < 12) throw bad("truncated .npy header");
    for (int b = 0; b < 4; ++b)
      header_len |= size_t(static_cast<unsigned char>(s[8 + b])) << (8 * b);
    offset = 12;
  } else {
    throw bad("unsupported .npy version " + std::to_string(major));
  }
  if (offset + header_len > s.size()) throw bad("truncated .npy header");
  const std::string header = s.substr(offset, header_len);
  std::smatch m;
  if (!std::regex_search(header, m, std::regex("'descr'\\s*:\\s*'([^']*)'")))
    throw bad("the .npy header has no descr");
  const std::string descr = m[1];
  if (!std::regex_search(header, m, std::regex("'fortran_order'\\s*:\\s*(True|False)")))
    throw bad("the .npy header has no fortran_order");
  const bool fortran = m[1] == "True";
  if (!std::regex_search(header, m, std::regex("'shape'\\s*:\\s*\\(([^)]*)\\)")))
    throw bad("the .npy header has no shape");
  std::vector<long long> shape;
  {
    std::string dims = m[1];
    std::stringstream ss(dims);
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (item.find_first_not_of(" \t") == std::string::npos) continue;
      try {
        const long long d = std::stoll(item);
        if (d < 0) throw bad("negative dimension in the .npy shape");
        shape.push_back(d);
      } catch (const std::logic_error&) {
        throw bad("bad dimension '" + item + "' in the .npy shape");
      }
    }
  }
  if (shape.size() > 2)
    throw bad("has " + std::to_string(shape.size()) + " dimensions (1 or 2 are supported)");
  const long long rows = shape.empty() ? 1 : shape[0];
  const long long cols = shape.size() == 2 ? shape[1] : 1;
  if (rows > (1LL << 31) || cols > (1LL << 31) || rows * cols > (1LL << 34))
    throw bad("the .npy array is too large");
  size_t width = 0;
  if (descr == "<f8" || descr == "<i8")
    width = 8;
  else if (descr == "<f4" || descr == "<i4")
    width = 4;
  else
    throw bad("unsupported .npy dtype '" + descr + "' (float64, float32, int32, int64 are read)");
  const size_t data_offset = offset + header_len;
  const size_t n = static_cast<size_t>(rows * cols);
  if (s.size() - data_offset < n * width) throw bad("truncated .npy data");
  const char* bytes = s.data() + data_offset;
  std::vector<double> values(n);
  if (descr == "<f8")
    Convert<double>(bytes, static_cast<Eigen::Index>(n), values.data());
  else if (descr == "<f4")
    Convert<float>(bytes, static_cast<Eigen::Index>(n), values.data());
  else if (descr == "<i4")
    Convert<std::int32_t>(bytes, static_cast<Eigen::Index>(n), values.data());
  else
    Convert<std::int64_t>(bytes, static_cast<Eigen::Index>(n), values.data());
  Eigen::MatrixXd M(rows, cols);
  for (long long i = 0; i < rows; ++i)
    for (long long j = 0; j < cols; ++j)
      M(i, j) = fortran ? values[static_cast<size_t>(j * rows + i)]
                        : values[static_cast<size_t>(i * cols + j)];
  return M;
}

}  // namespace pcofm
