// Helpers shared by the test suites.
#pragma once

#include <string>

namespace pcofm::testing {

// A fresh empty directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// Writes `contents` to `path` (binary). Aborts the test on failure.
void WriteFile(const std::string& path, const std::string& contents);

// Runs a shell command, returns its exit status; stdout/stderr captured if non-null.
int RunCommand(const std::string& command, std::string* out = nullptr, std::string* err = nullptr);

}  // namespace pcofm::testing
