// The map commands on the real binary: info and export of a saved map, and their errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

TEST(GraspMapCli, InfoAndExportOfASavedMap) {
  const fs::path dir = test::temp_dir("map-cli");
  save_mesh(test::grid_mesh(3), dir / "grid.ply");
  const TriangleMesh mesh = load_mesh(dir / "grid.ply").mesh;  // as the CLI will see it
  const GraspMap map = test::random_map(mesh, 40, 6);
  save_grasp_map(map, dir / "map.h5");

  const test::CommandResult info = test::run_cli({"map", "info", (dir / "map.h5").string()});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json summary = nlohmann::json::parse(info.out);
  EXPECT_EQ(summary["faces"], mesh.num_faces());
  EXPECT_EQ(summary["grasps"], 40);
  EXPECT_DOUBLE_EQ(summary["coverage"].get<double>(), map.coverage());
  EXPECT_EQ(summary["parameters"]["hand"], "test-hand");
  EXPECT_EQ(summary["runs"][0]["seed"], 6);

  for (const std::string attribute : {"frequency", "mean", "probability"}) {
    const fs::path out = dir / (attribute + ".ply");
    const test::CommandResult exported = test::run_cli(
        {"map", "export", (dir / "map.h5").string(), "--object", (dir / "grid.ply").string(),
         "--attribute", attribute, "--out", out.string()});
    ASSERT_EQ(exported.exit_code, 0) << exported.err;
    // The PLY names the face property and holds the faces of the mesh.
    const std::string ply = read_file(out);
    EXPECT_NE(ply.find("element face " + std::to_string(mesh.num_faces())), std::string::npos);
    EXPECT_NE(ply.find(attribute), std::string::npos);
  }
}

TEST(GraspMapCli, ErrorsAreReportedNotCrashes) {
  const fs::path dir = test::temp_dir("map-cli");
  save_mesh(test::grid_mesh(3), dir / "grid.ply");
  save_grasp_map(test::random_map(load_mesh(dir / "grid.ply").mesh, 10, 1), dir / "map.h5");
  const test::CommandResult wrong_mesh =
      test::run_cli({"map", "export", (dir / "map.h5").string(), "--object", "sphere", "--out",
                     (dir / "x.ply").string()});
  EXPECT_EQ(wrong_mesh.exit_code, 1);
  EXPECT_NE(wrong_mesh.err.find("graspmap: error:"), std::string::npos) << wrong_mesh.err;
  EXPECT_FALSE(fs::exists(dir / "x.ply"));
  test::write_bytes(dir / "broken.h5", read_file(dir / "map.h5").substr(0, 700));
  const test::CommandResult broken = test::run_cli({"map", "info", (dir / "broken.h5").string()});
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_NE(broken.err.find("truncated"), std::string::npos) << broken.err;
}

}  // namespace
}  // namespace graspmap
