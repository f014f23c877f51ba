// The libFuzzer entry point: the target named by the environment variable GRASPMAP_FUZZ_TARGET
// (fuzz_targets.hpp lists them; ./graspmap.sh fuzz sets it).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "fuzz_targets.hpp"

namespace {
const graspmap::fuzz::Target* chosen = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* name = std::getenv("GRASPMAP_FUZZ_TARGET");
  try {
    chosen = &graspmap::fuzz::target(name != nullptr ? name : "");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_graspmap: set GRASPMAP_FUZZ_TARGET to a target: %s\n", e.what());
    std::exit(2);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  chosen->run({data, size});
  return 0;
}
