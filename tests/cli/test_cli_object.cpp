#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "bad_inputs.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

TEST(CliObject, ListMakeInfo) {
  const auto list = test::run_cli({"object", "list"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_EQ(nlohmann::json::parse(list.out).get<std::vector<std::string>>(),
            builtin_object_names());

  const auto dir = test::temp_dir("cli");
  for (const std::string& name : builtin_object_names()) {
    SCOPED_TRACE(name);
    const std::string file = (dir / (name + ".stl")).string();
    const auto made = test::run_cli({"object", "make", name, "--out", file});
    ASSERT_EQ(made.exit_code, 0) << made.err;
    const auto info = test::run_cli({"object", "info", file});
    ASSERT_EQ(info.exit_code, 0) << info.err;
    const auto json = nlohmann::json::parse(info.out);
    EXPECT_TRUE(json["closed"].get<bool>());
    EXPECT_EQ(json["triangles"].get<std::size_t>(), make_builtin_object(name).num_faces());
    for (const char* key :
         {"vertices", "area", "volume", "center", "rho", "bbox_min", "bbox_max", "repairs"})
      EXPECT_TRUE(json.contains(key)) << key;
  }
}

TEST(CliObject, InfoOnBuiltinAndUnits) {
  const auto mm = test::run_cli({"object", "info", "sphere"});
  ASSERT_EQ(mm.exit_code, 0) << mm.err;
  EXPECT_NEAR(nlohmann::json::parse(mm.out)["rho"].get<double>(), 0.04, 1e-9);
  const auto file = (test::temp_dir("cli") / "sphere.obj").string();
  ASSERT_EQ(test::run_cli({"object", "make", "sphere", "--out", file}).exit_code, 0);
  // Read as millimetres, the 4 cm sphere is a 40 micrometre one.
  const auto scaled = test::run_cli({"object", "info", file, "--units", "mm"});
  ASSERT_EQ(scaled.exit_code, 0) << scaled.err;
  EXPECT_NEAR(nlohmann::json::parse(scaled.out)["rho"].get<double>(), 0.04e-3,
              1e-10);  // Assimp reads 32-bit floats
  EXPECT_NE(test::run_cli({"object", "info", file, "--units", "furlong"}).exit_code, 0);
  EXPECT_NE(test::run_cli({"object", "info", file, "--scale", "-2"}).exit_code, 0);
  EXPECT_NE(test::run_cli({"object", "info", file, "--units", "cm", "--scale", "2"}).exit_code, 0);
}

TEST(CliObject, YcbBananaLength) {
  GRASPMAP_REQUIRE_SHARED(path, "objects/ycb_011_banana/textured.obj");
  const auto info = test::run_cli({"object", "info", path.string(), "--units", "cm"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const double length = nlohmann::json::parse(info.out)["length"].get<double>();
  EXPECT_GT(length, 0.18);
  EXPECT_LT(length, 0.20);
}

TEST(CliObject, BadFilesExitNonZeroWithOneLineNamingTheFile) {
  for (const auto& bad : test::make_bad_inputs(test::temp_dir("bad"))) {
    SCOPED_TRACE(bad.file);
    const auto result = test::run_cli({"object", "info", bad.file});
    EXPECT_EQ(result.exit_code, 1) << result.err;
    EXPECT_TRUE(result.out.empty());
    EXPECT_EQ(result.err.rfind("graspmap: error: " + bad.file, 0), 0u) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  }
}

/// The names of the files in `dir`.
std::vector<std::string> files_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// A disk that fills while the mesh is written (a file size limit of 8 blocks, ulimit -f): one
// line naming the file, status 1, and no partial file. SIGXFSZ used to kill the command and leave
// its temporary behind.
TEST(CliObject, DiskFullDuringTheWriteFailsInOneLineAndLeavesNoFile) {
  const auto dir = test::temp_dir("full");
  const auto out = (dir / "mug.ply").string();
  const auto result = test::run_cli({"object", "make", "mug", "--out", out}, "ulimit -f 8; ");
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_EQ(result.err.rfind("graspmap: error: " + out + ": write failed: File too large", 0), 0u)
      << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  EXPECT_TRUE(files_in(dir).empty()) << files_in(dir).front();
}

// Two commands writing the same output at once: each renames its own complete temporary over
// the file, so the file is always one whole mesh and no temporary is left.
TEST(CliObject, TwoCommandsWritingTheSameFileLeaveOneWholeFile) {
  const auto dir = test::temp_dir("race");
  const auto triangles = [](const std::string& file) {
    const auto info = test::run_cli({"object", "info", file});
    EXPECT_EQ(info.exit_code, 0) << info.err;
    return info.exit_code == 0 ? nlohmann::json::parse(info.out)["triangles"].get<int>() : -1;
  };
  std::vector<int> expected;
  for (const char* name : {"mug", "banana"}) {
    const auto alone = (dir / (std::string(name) + ".ply")).string();
    ASSERT_EQ(test::run_cli({"object", "make", name, "--out", alone}).exit_code, 0);
    expected.push_back(triangles(alone));
    std::filesystem::remove(alone);
  }
  const auto out = (dir / "mesh.ply").string();
  const std::string make = test::shell_quote(GRASPMAP_CLI_PATH) + " object make ";
  for (int round = 0; round < 3; ++round) {
    const std::string both = make + "mug --out " + test::shell_quote(out) + " & " + make +
                             "banana --out " + test::shell_quote(out) + " & wait";
    ASSERT_EQ(std::system(both.c_str()), 0);
    const int seen = triangles(out);
    EXPECT_TRUE(seen == expected[0] || seen == expected[1]) << seen;
  }
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"mesh.ply"});
}

// Tests run as root, whom file modes do not stop: /sys refuses new files even to root, and a file
// where the folder should be refuses them to everyone.
TEST(CliObject, UnwritableOutputFoldersFailInOneLine) {
  const auto plain = test::temp_dir("notdir") / "plain.txt";
  test::write_bytes(plain, "x");
  for (const std::string& out :
       {std::string("/sys/graspmap-test-mug.ply"), (plain / "mug.ply").string()}) {
    const auto result = test::run_cli({"object", "make", "mug", "--out", out});
    EXPECT_EQ(result.exit_code, 1) << result.err;
    EXPECT_EQ(result.err.rfind("graspmap: error: " + out + ": ", 0), 0u) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  }
}

TEST(CliObject, NanScaleIsRefusedNotIgnored) {
  // NaN passed CLI::PositiveNumber and then read as "no --scale": the file loaded unscaled.
  const std::string file = (test::temp_dir("nan_scale") / "sphere.stl").string();
  ASSERT_EQ(test::run_cli({"object", "make", "sphere", "--out", file}).exit_code, 0);
  for (const std::string value : {"nan", "inf", "0"}) {
    const auto result = test::run_cli({"object", "info", file, "--scale", value});
    EXPECT_EQ(result.exit_code, 1) << value << ": " << result.err;
    EXPECT_NE(result.err.find("graspmap: error: --scale"), std::string::npos) << result.err;
    EXPECT_TRUE(result.out.empty()) << value;
  }
}

TEST(CliObject, BadOptionsFailLikeAnyCommand) {
  // CLI11's own exit codes (105, 106, ...) and its second line "Run with --help ..." broke the
  // rule that a failing command prints one line and exits with status 1.
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"object", "make", "sphere", "--out", "x.obj", "--resolution", "3"},
           {"object", "info"},
           {"object", "frobnicate"},
           {"plan", "--object", "sphere", "--count", "0"}}) {
    const auto result = test::run_cli(args);
    EXPECT_EQ(result.exit_code, 1) << args[1] << ": " << result.err;
    EXPECT_EQ(result.err.rfind("graspmap: error: ", 0), 0u) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  }
}

TEST(CliObject, HelpAndVersion) {
  EXPECT_EQ(test::run_cli({"--version"}).exit_code, 0);
  for (const auto& args : std::vector<std::vector<std::string>>{{"--help"},
                                                                {"object", "--help"},
                                                                {"object", "info", "--help"},
                                                                {"object", "make", "--help"},
                                                                {"object", "list", "--help"}}) {
    const auto result = test::run_cli(args);
    EXPECT_EQ(result.exit_code, 0);
    EXPECT_NE(result.out.find("Usage"), std::string::npos);
  }
  EXPECT_NE(test::run_cli({"object", "make", "teapot", "--out", "x.obj"}).exit_code, 0);
  EXPECT_NE(test::run_cli({}).exit_code, 0);
}

}  // namespace
}  // namespace graspmap
