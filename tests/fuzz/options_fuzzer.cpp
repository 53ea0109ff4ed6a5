// libFuzzer target for the options-file parser (JSON, and the YAML subset when
// the first byte is odd): parse errors are one-line pcofm::Errors, and what
// parses prints as JSON that reads back to the same options.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  pcofm::fuzz::FuzzOptionsInput(data, size);
  return 0;
}
