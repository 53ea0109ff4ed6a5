// libFuzzer target for the mesh readers: any bytes must give a valid mesh or a
// one-line pcofm::Error, never a crash, a hang or a huge allocation. Built once
// per format (PCOFM_FUZZ_FORMAT = kOff, kObj, kPly, kStl) and once dispatching
// on the first byte (kAuto); see tests/fuzz/CMakeLists.txt and docs/reliability.md.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_targets.h"

#ifndef PCOFM_FUZZ_FORMAT
#define PCOFM_FUZZ_FORMAT kAuto
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  pcofm::fuzz::FuzzMeshInput(pcofm::MeshFormat::PCOFM_FUZZ_FORMAT, data, size);
  return 0;
}
