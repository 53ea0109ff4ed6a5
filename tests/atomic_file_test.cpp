#include "pcofm/mesh/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

#include "pcofm/error.h"
#include "support/mesh_fixtures.h"
#include "support/testing.h"

namespace pcofm {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

int CountFiles(const std::string& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++n;
  }
  return n;
}

TEST(WriteFileAtomically, WritesAndReplaces) {
  TempDir dir;
  const std::string path = dir.File("out.txt");
  WriteFileAtomically(path, [](std::ostream& os) { os << "first"; });
  EXPECT_EQ(ReadFileToString(path), "first");
  ::chmod(path.c_str(), 0600);
  std::string big(300000, 'x');  // larger than the stream buffer
  big[12345] = '\0';
  WriteFileAtomically(
      path, [&](std::ostream& os) { os << big; }, true);
  EXPECT_EQ(ReadFileToString(path), big);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u) << "an existing file's permissions are kept";
  EXPECT_EQ(CountFiles(dir.path()), 1);
}

// A pipe (like /dev/null or /dev/stdout, a device) is written in place: a rename over it
// would replace it by a regular file (as root, /dev/null itself).
TEST(WriteFileAtomically, WritesAFifoInPlace) {
  TempDir dir;
  const std::string path = dir.File("pipe");
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  EXPECT_NO_THROW(CheckOutputPath(path));
  std::string received;
  std::thread reader([&] { received = ReadFileToString(path); });
  WriteFileAtomically(path, [](std::ostream& os) { os << "through the pipe"; });
  reader.join();
  EXPECT_EQ(received, "through the pipe");
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the pipe is still a pipe";
  EXPECT_EQ(CountFiles(dir.path()), 1);
}

TEST(WriteFileAtomically, FailureLeavesTheOldFileAndNoTemporary) {
  TempDir dir;
  const std::string path = dir.File("out.txt");
  WriteFileAtomically(path, [](std::ostream& os) { os << "old"; });
  try {
    WriteFileAtomically(path, [](std::ostream& os) {
      os << std::string(200000, 'y');
      throw std::runtime_error("disk on fire");
    });
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), path);
    EXPECT_EQ(e.problem(), "writing failed: disk on fire");
  }
  try {
    WriteFileAtomically(path, [](std::ostream&) { throw Error("mesh", "bad mesh"); });
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "mesh: bad mesh");  // passed on as it is
  }
  try {
    WriteFileAtomically(path, [](std::ostream& os) { os.setstate(std::ios::badbit); });
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.problem(), "writing failed");
  }
  EXPECT_EQ(ReadFileToString(path), "old");
  EXPECT_EQ(CountFiles(dir.path()), 1);
}

TEST(WriteFileAtomically, BadTargets) {
  TempDir dir;
  try {
    WriteFileAtomically(dir.File("missing/out.txt"), [](std::ostream& os) { os << "x"; });
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), dir.File("missing/out.txt"));
    EXPECT_EQ(e.problem(), "directory '" + dir.File("missing") + "' does not exist");
  }
  testing::WriteFile(dir.File("file"), "x");
  try {
    WriteFileAtomically(dir.File("file/out.txt"), [](std::ostream& os) { os << "x"; });
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.problem(), HasSubstr("is not a directory"));
  }
  try {
    WriteFileAtomically(dir.path(), [](std::ostream& os) { os << "x"; });
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.problem(), "is a directory");
  }
  EXPECT_THROW(WriteFileAtomically("", [](std::ostream&) {}), Error);
  EXPECT_EQ(CountFiles(dir.path()), 1);
  // A relative path writes into the current directory.
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  WriteFileAtomically("relative.txt", [](std::ostream& os) { os << "here"; });
  std::filesystem::current_path(cwd);
  EXPECT_EQ(ReadFileToString(dir.File("relative.txt")), "here");
}

TEST(CheckOutputPath, SameErrorsAsWritingAndCreatesNothing) {
  TempDir dir;
  testing::WriteFile(dir.File("file"), "x");
  for (const std::string& bad :
       {dir.File("missing/out.txt"), dir.File("file/out.txt"), dir.path(), std::string()}) {
    SCOPED_TRACE(bad);
    std::string check, write;
    try {
      CheckOutputPath(bad);
    } catch (const Error& e) {
      check = e.what();
    }
    try {
      WriteFileAtomically(bad, [](std::ostream& os) { os << "x"; });
    } catch (const Error& e) {
      write = e.what();
    }
    EXPECT_FALSE(check.empty());
    EXPECT_EQ(check, write);
  }
  CheckOutputPath(dir.File("new.txt"));  // fine, and not created
  CheckOutputPath(dir.File("file"));     // an existing file is replaced later
  EXPECT_EQ(CountFiles(dir.path()), 1);
  if (::geteuid() != 0) {  // root writes anywhere
    std::filesystem::create_directory(dir.File("ro"));
    std::filesystem::permissions(
        dir.File("ro"), std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    EXPECT_THROW(CheckOutputPath(dir.File("ro/out.txt")), Error);
    std::filesystem::permissions(dir.File("ro"), std::filesystem::perms::owner_all);
  }
}

TEST(ReadFileToString, Errors) {
  TempDir dir;
  try {
    ReadFileToString(dir.File("nope"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), dir.File("nope") + ": no such file");
  }
  try {
    ReadFileToString(dir.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.problem(), "is a directory");
  }
  try {
    ReadFileToString("/dev/zero");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.problem(), "is a device, not a file");
  }
  testing::WriteFile(dir.File("ten"), "0123456789");
  EXPECT_EQ(ReadFileToString(dir.File("ten"), 10), "0123456789");
  try {
    ReadFileToString(dir.File("ten"), 9);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.problem(), "larger than 9 bytes");
  }
}

}  // namespace
}  // namespace pcofm
