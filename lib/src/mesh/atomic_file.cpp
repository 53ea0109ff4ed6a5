#include "pcofm/mesh/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <streambuf>

#include "pcofm/error.h"

namespace pcofm {
namespace {

// strerror(e) as a lower-case sentence fragment: "no space left on device".
std::string ErrnoText(int e) {
  std::string s = std::strerror(e);
  if (!s.empty() && std::isupper(static_cast<unsigned char>(s[0])) &&
      !(s.size() > 1 && std::isupper(static_cast<unsigned char>(s[1]))))
    s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  return s;
}

std::string DirectoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// An output stream buffer over a file descriptor that remembers the first error.
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd) { setp(buf_, buf_ + sizeof(buf_)); }
  int error() const { return error_; }
  bool Drain() {
    const char* p = pbase();
    while (p < pptr() && error_ == 0) {
      const ssize_t n = ::write(fd_, p, static_cast<size_t>(pptr() - p));
      if (n < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
      } else {
        p += n;
      }
    }
    setp(buf_, buf_ + sizeof(buf_));
    return error_ == 0;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!Drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return Drain() ? 0 : -1; }

 private:
  int fd_;
  int error_ = 0;
  char buf_[1 << 16];
};

}  // namespace

namespace {

// The checks CheckOutputPath makes; true if `path` exists (stat in *target).
bool CheckTarget(const std::string& path, struct stat* target) {
  if (path.empty()) throw Error("output", "empty file name");
  const std::string dir = DirectoryOf(path);
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    const int e = errno;
    if (e == ENOENT || e == ENOTDIR) throw Error(path, "directory '" + dir + "' does not exist");
    throw Error(path, "cannot access directory '" + dir + "': " + ErrnoText(e));
  }
  if (!S_ISDIR(st.st_mode)) throw Error(path, "'" + dir + "' is not a directory");
  const bool exists = ::stat(path.c_str(), target) == 0;
  if (exists && S_ISDIR(target->st_mode)) throw Error(path, "is a directory");
  return exists;
}

}  // namespace

void CheckOutputPath(const std::string& path) {
  struct stat target {};
  if (CheckTarget(path, &target) && !S_ISREG(target.st_mode)) {
    // A device or a pipe (/dev/null, /dev/stdout) is written in place.
    if (::access(path.c_str(), W_OK) != 0) {
      const int e = errno;
      throw Error(path, "cannot write: " + ErrnoText(e));
    }
    return;
  }
  const std::string dir = DirectoryOf(path);
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    const int e = errno;
    throw Error(path, "cannot create a file in '" + dir + "': " + ErrnoText(e));
  }
}

namespace {

// A device or a pipe cannot be replaced by a rename (as root, renaming over /dev/null
// would turn it into a regular file): it is written in place.
void WriteInPlace(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    throw Error(path, "cannot write: " + ErrnoText(e));
  }
  FdBuf buf(fd);
  std::ostream os(&buf);
  try {
    writer(os);
  } catch (...) {
    ::close(fd);
    throw;
  }
  os.flush();
  const int error = buf.error();
  const bool ok = static_cast<bool>(os);
  ::close(fd);
  if (error != 0) throw Error(path, "writing failed: " + ErrnoText(error));
  if (!ok) throw Error(path, "writing failed");
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer,
                         bool /*binary*/) {
  struct stat target {};
  const bool exists = CheckTarget(path, &target);
  if (exists && !S_ISREG(target.st_mode)) return WriteInPlace(path, writer);
  const std::string dir = DirectoryOf(path);

  static std::atomic<unsigned> counter{0};
  const std::string tmp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int e = errno;
    throw Error(path, "cannot create a file in '" + dir + "': " + ErrnoText(e));
  }
  auto fail = [&](const std::string& problem) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw Error(path, problem);
  };
  FdBuf buf(fd);
  {
    std::ostream os(&buf);
    try {
      writer(os);
    } catch (const Error&) {
      ::close(fd);
      ::unlink(tmp.c_str());
      throw;
    } catch (const std::exception& e) {
      fail(std::string("writing failed: ") + e.what());
    }
    os.flush();
    if (buf.error() != 0) fail("writing failed: " + ErrnoText(buf.error()));
    if (!os) fail("writing failed");
  }
  if (exists) ::fchmod(fd, target.st_mode & 07777);
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS)
    fail("writing failed: " + ErrnoText(errno));
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw Error(path, "writing failed: " + ErrnoText(e));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw Error(path, "cannot replace the file: " + ErrnoText(e));
  }
}

std::string ReadFileToString(const std::string& path, std::int64_t max_bytes) {
  if (path.empty()) throw Error("input", "empty file name");
  const bool is_stdin = path == "-";
  const std::string subject = is_stdin ? "<stdin>" : path;
  int fd = 0;
  if (!is_stdin) {
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      const int e = errno;
      if (e == ENOENT) throw Error(subject, "no such file");
      if (e == ENOTDIR) throw Error(subject, "no such file (a parent is not a directory)");
      if (e == EACCES) throw Error(subject, "permission denied");
      throw Error(subject, "cannot open: " + ErrnoText(e));
    }
  }
  auto fail = [&](const std::string& problem) {
    if (!is_stdin) ::close(fd);
    throw Error(subject, problem);
  };
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail("cannot read: " + ErrnoText(errno));
  if (S_ISDIR(st.st_mode)) fail("is a directory");
  if (!is_stdin && (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode))) fail("is a device, not a file");
  const std::string too_big = "larger than " + std::to_string(max_bytes) + " bytes";
  std::string data;
  if (S_ISREG(st.st_mode)) {
    if (st.st_size > max_bytes) fail(too_big);
    data.reserve(static_cast<size_t>(st.st_size) + 1);
  }
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof(chunk));
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EISDIR) fail("is a directory");
      fail("cannot read: " + ErrnoText(errno));
    }
    if (n == 0) break;
    if (static_cast<std::int64_t>(data.size()) + n > max_bytes) fail(too_big);
    data.append(chunk, static_cast<size_t>(n));
  }
  if (!is_stdin) ::close(fd);
  return data;
}

}  // namespace pcofm
