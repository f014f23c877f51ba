// graspmap view on the real binary: a page from a built-in object, and its errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "graspmap/core/atomic_file.hpp"
#include "test_support.hpp"
#include "viewer_page.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

TEST(ViewCli, WritesAPageOfABuiltInObject) {
  GRASPMAP_REQUIRE_VIEWER();
  const fs::path dir = test::temp_dir("view-cli");
  write_text_atomically(dir / "stats.json", R"({"funnel": [{"stage": "a", "in": 4, "out": 2}]})");
  const test::CommandResult r =
      test::run_cli({"view", "--object", "sphere", "--stats", (dir / "stats.json").string(),
                     "--out", (dir / "sphere.html").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(r.out);
  EXPECT_GT(summary["faces"].get<int>(), 100);
  EXPECT_EQ(summary["grasps"], 0);
  const std::string page = read_file(dir / "sphere.html");
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("\"stage\":\"a\""), std::string::npos);
}

TEST(ViewCli, ErrorsAreReportedNotCrashes) {
  const fs::path dir = test::temp_dir("view-cli");
  const auto fails = [&](const std::vector<std::string>& args, const std::string& says) {
    const test::CommandResult r = test::run_cli(args);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  };
  const std::string out = (dir / "x.html").string();
  fails({"view", "--out", out}, "nothing to show");
  fails({"view", "--map", (dir / "none.h5").string(), "--out", out}, "--map needs");
  write_text_atomically(dir / "list.json", "[1, 2]");
  fails({"view", "--stats", (dir / "list.json").string(), "--out", out}, "not a JSON object");
  write_text_atomically(dir / "bad.json", "{");
  fails({"view", "--stats", (dir / "bad.json").string(), "--out", out}, "malformed JSON");
  write_text_atomically(dir / "grasps.jsonl", "{\"attempt\": 1}\n");
  fails({"view", "--grasps", (dir / "grasps.jsonl").string(), "--out", out}, "line 1");
  EXPECT_FALSE(fs::exists(out));
  const test::CommandResult attribute =
      test::run_cli({"view", "--object", "sphere", "--attribute", "median", "--out", out});
  EXPECT_NE(attribute.exit_code, 0);
}

}  // namespace
}  // namespace graspmap
