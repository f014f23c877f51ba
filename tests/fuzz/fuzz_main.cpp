// The libFuzzer entry point of one target, chosen at build time (GRASPMAP_FUZZ_TARGET).
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const graspmap::fuzz::Target& target = graspmap::fuzz::target(GRASPMAP_FUZZ_TARGET);
  target.run({data, size});
  return 0;
}
