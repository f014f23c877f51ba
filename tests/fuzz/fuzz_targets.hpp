#pragma once

// The fuzz targets: one function per reader of outside data, fed one input (a file's bytes, or an
// argument list). A target returns normally when the reader accepted the input or refused it with
// graspmap::Error (the one-line error the tool prints); anything else (another exception, a
// crash, a leak, a hang) is a finding. libFuzzer drives them (fuzz_main.cpp, build-fuzz/) and the
// normal test suite replays the inputs of past findings (test_fuzz_regressions.cpp).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

namespace graspmap::fuzz {

using Input = std::span<const std::uint8_t>;

struct Target {
  std::string_view name;
  void (*run)(Input input);
};

/// Every target, by name (the suffix of its fuzz_NAME binary and of tests/fuzz/regressions/NAME).
const std::vector<Target>& targets();
/// The target named `name`; std::invalid_argument when there is none.
const Target& target(std::string_view name);

/// A folder of this process for the files the targets write their input to (readers take paths),
/// under $TMPDIR; removed at exit.
const std::filesystem::path& scratch_dir();

}  // namespace graspmap::fuzz
