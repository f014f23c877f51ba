// Options every command shares, checked through the real process: unsigned values refuse a
// minus sign instead of wrapping around to a huge number.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_support.hpp"

namespace graspmap {
namespace {

// Each of these would run (and, before the check, did run: `--seed -1` planned with seed
// 2^64 - 1, `--export-count -1` asked for 2^64 - 1 hands) if the value wrapped around.
TEST(CliOptions, NegativeUnsignedValuesAreRefusedWithTheOptionNamed) {
  const auto dir = test::temp_dir("cli-options");
  const std::string out = (dir / "grasps.jsonl").string();
  const std::vector<std::vector<std::string>> commands = {
      {"plan", "--object", "mug", "--count", "1", "--seed", "-1", "--out", out},
      {"plan", "--object", "mug", "--count", "1", "--export-count", "-1", "--out", out},
      {"plan", "--object", "mug", "--count", "1", "--max-attempts", " -3", "--out", out},
      {"map", "build", "--object", "mug", "--grasps", "1", "--seed", "-2", "--out", out},
      {"map", "tune", out, "--object", "mug", "--max-attempts", "-1"},
      {"arm", "ik", "--arm", "default", "--seed", "-7"},
  };
  for (const auto& args : commands) {
    std::string line;
    for (const auto& a : args) line += a + ' ';
    SCOPED_TRACE(line);
    const auto run = test::run_cli(args);
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_NE(run.err.find("must not be negative"), std::string::npos) << run.err;
  }
  // Nothing was written by the refused commands.
  EXPECT_FALSE(std::filesystem::exists(out));
  // Zero and positive values still parse (a plan of one grasp with seed 0).
  const auto fine = test::run_cli({"plan", "--object", "mug", "--count", "1", "--seed", "0",
                                   "--export-count", "0", "--out", out});
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_TRUE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace graspmap
