// pcofm/atomic_file.h - write a file so that readers never see half of it.
//
// WriteFileAtomically(path, writer) opens "<path>.tmp.<pid>.<n>" in the target
// directory, lets `writer` fill the stream, flushes, and renames it over `path`.
// If the writer throws or the stream fails, the temporary is removed and a
// pcofm::Error(path, problem) is thrown; `path` is untouched.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace pcofm {

void WriteFileAtomically(const std::string& path,
                         const std::function<void(std::ostream&)>& writer,
                         bool binary = false);

// Reads a whole file into memory. \throw pcofm::Error(path, problem).
std::string ReadFileToString(const std::string& path);

}  // namespace pcofm
