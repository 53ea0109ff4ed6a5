// pcofm/mesh/atomic_file.h - write a file so that readers never see half of it.
//
// WriteFileAtomically(path, writer) opens "<path>.tmp.<pid>.<n>" in the target
// directory, lets `writer` fill the stream, flushes it, syncs it to disk and
// renames it over `path` (rename(2) is atomic within a file system). If the
// writer throws or the stream fails, the temporary is removed and a
// pcofm::Error(path, problem) is thrown (a pcofm::Error from the writer is
// passed on as it is); `path` is untouched. A missing directory, a directory
// given as the path, or no permission to write is reported the same way.
// An existing file's permission bits are kept.
// A path that is a device or a pipe (/dev/null, /dev/stdout, a FIFO) is written in
// place instead: a rename would replace it (as root, /dev/null by a regular file).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <ostream>
#include <string>

namespace pcofm {

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer,
                         bool binary = false);

// The checks WriteFileAtomically makes before it writes, and write permission
// on the directory, without creating anything: lets a program fail on a bad
// output path before it does the work.
// \throw pcofm::Error(path, problem) with the message WriteFileAtomically would give.
void CheckOutputPath(const std::string& path);

// Reads a whole file into memory; "-" reads standard input to its end (pipes
// and FIFOs are read as they come, up to max_bytes).
// \throw pcofm::Error(path, problem) if the path is missing, a directory, a
//        device, unreadable, or longer than max_bytes.
std::string ReadFileToString(const std::string& path,
                             std::int64_t max_bytes = std::numeric_limits<std::int64_t>::max());

}  // namespace pcofm
