// The Table 1 benchmark: its arithmetic and table on known figures, and one small real run
// through the library and the command line, sharing the map cache.
#include "graspmap/bench/table1_benchmark.hpp"

#include "graspmap/bench/planner_benchmark.hpp"

#include <gtest/gtest.h>

#include "bench_json.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

/// A plan result of `grasps` grasps of quality `quality` each, taking `seconds`.
PlanResult result_of(std::size_t grasps, double quality, double seconds, std::uint64_t attempts) {
  PlanResult result;
  result.grasps.resize(grasps);
  for (Grasp& grasp : result.grasps) grasp.quality = quality;
  result.seconds = seconds;
  result.attempts = attempts;
  return result;
}

TEST(PlannerBenchmark, TableShowsTheTimePerGraspOutsideTheHandConfiguration) {
  PlannerBenchmarkRow row;
  row.object = "mug";
  row.result = result_of(10, 0.1, 2.0, 5000);  // 200 ms per grasp
  row.result.funnel = {{"force_closure", 5000, 900, 1.0, {}},
                       {"hand_configuration", 900, 10, 3.0, {}}};
  const std::string table = planner_benchmark_markdown({row});
  // A quarter of the stage time is outside the hand configuration: 50 of the 200 ms.
  EXPECT_NE(table.find("| 200.000 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| 50.000 |"), std::string::npos) << table;
  row.result.funnel.clear();  // nothing timed: nothing outside either
  EXPECT_NE(planner_benchmark_markdown({row}).find("| 0.000 |"), std::string::npos);
}

TEST(Table1, RatiosAndTableOnKnownFigures) {
  Table1Row row;
  row.object = "mug";
  row.original = result_of(10, 0.1, 2.0, 5000);   // 200 ms per grasp, 500 attempts per grasp
  row.with_map = result_of(10, 0.15, 0.5, 1000);  // 50 ms per grasp, 100 attempts per grasp
  row.has_paper = paper_table1("mug", row.paper);
  ASSERT_TRUE(row.has_paper);
  EXPECT_DOUBLE_EQ(row.speedup(), 4.0);
  EXPECT_DOUBLE_EQ(row.quality_ratio(), 1.5);
  EXPECT_DOUBLE_EQ(row.attempt_ratio(), 5.0);

  Table1Row empty = row;
  empty.object = "file.ply";
  empty.has_paper = false;
  empty.with_map = result_of(0, 0.0, 1.0, 100);  // no grasp: no ratio
  EXPECT_EQ(empty.speedup(), 0.0);
  EXPECT_EQ(empty.quality_ratio(), 0.0);

  const Table1Options options;
  const std::string table = table1_markdown({row, empty}, options);
  // Ours, then the paper's 119 ms / 21 ms = 5.67x and 0.164 / 0.127 = 1.291 for the mug.
  EXPECT_NE(table.find("| mug | 200.00 | 0.1000 | 50.00 | 0.1500 | 4.00x | 1.500 | 119, 0.127 | "
                       "21, 0.164 | 5.67x | 1.291 |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| mug | 0 | 0 | 0 | 0.000 | cached | 500.0 | 100.0 | 5.00x |"),
            std::string::npos)
      << table;
  // Every grasp of result_of at the identity palm pose without contacts: one cluster per run,
  // no face; no second original run, so no family recall.
  EXPECT_NE(table.find("| mug | 1 / 0 | 1 / 0 | 1.00x | - | 0 / 0 |"), std::string::npos) << table;
  const nlohmann::json json = table1_json({row, empty}, options);
  EXPECT_DOUBLE_EQ(json["rows"][0]["paper"]["speedup"].get<double>(), 119.0 / 21.0);
  EXPECT_TRUE(json["rows"][0]["diversity"]["family_recall"].is_null());
  EXPECT_EQ(json["rows"][0]["diversity"]["cluster_ratio"], 1.0);
  // With a second original run at the same pose, the map planner hits the one cluster as
  // often as it does: recall 1.
  row.second_original = result_of(3, 0.1, 1.0, 10);
  EXPECT_DOUBLE_EQ(row.diversity().recall.recall(), 1.0);
  EXPECT_EQ(table1_json({row}, options)["rows"][0]["diversity"]["family_recall"], 1.0);
  EXPECT_FALSE(json["rows"][1].contains("paper"));
  EXPECT_EQ(json["options"]["planner_seed"], options.seed + 1);
}

// One object (the coarse sphere, saved as a file), tiny counts: the library builds the map, the
// command line reuses it from the same cache and measures the same grasps (deterministic).
TEST(Table1, SmallRunThroughLibraryAndCliSharesTheCache) {
  const fs::path dir = test::temp_dir("table1");
  const fs::path object = dir / "sphere16.ply";
  save_mesh(make_builtin_object("sphere", 16), object);
  Table1Options options;
  options.objects = {object.string()};
  options.map_grasps = test::scaled_count(3, 3);
  options.grasps = 1;
  options.threads = 2;
  options.cache_dir = dir / "cache";
  std::vector<std::string> notes;
  options.on_note = [&](const std::string& line) { notes.push_back(line); };
  const std::vector<Table1Row> rows = run_table1_benchmark(options);
  ASSERT_EQ(rows.size(), 1u);
  const Table1Row& row = rows.front();
  EXPECT_TRUE(row.map_file.built);
  EXPECT_EQ(row.map_file.file.parent_path(), options.cache_dir);
  EXPECT_EQ(row.map_file.file.filename().string().substr(0, 9), "sphere16-");
  EXPECT_EQ(row.map_grasps, options.map_grasps);
  EXPECT_EQ(row.faces, 320u);
  ASSERT_EQ(row.original.grasps.size(), 1u);
  ASSERT_EQ(row.with_map.grasps.size(), 1u);
  EXPECT_FALSE(row.has_paper);
  EXPECT_DOUBLE_EQ(row.speedup(),
                   row.original.time_per_grasp_ms() / row.with_map.time_per_grasp_ms());
  EXPECT_EQ(notes.size(), 5u);  // the map file, its build, one line per planner run (three)

  const fs::path json_file = dir / "table1.json";
  const test::CommandResult cli =
      test::run_cli({"bench", "table1", "--objects", object.string(), "--map-grasps",
                     std::to_string(options.map_grasps), "--grasps", "1", "--threads", "1",
                     "--cache-dir", options.cache_dir.string(), "--out", json_file.string()});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_FALSE(cli.out.empty());  // the Markdown table (its layout: RatiosAndTableOnKnownFigures)
  EXPECT_NE(cli.err.find("reused the cached map"), std::string::npos) << cli.err;
  const nlohmann::json json = nlohmann::json::parse(read_file(json_file));
  ASSERT_EQ(json.at("rows").size(), 1u);
  const nlohmann::json& entry = json["rows"][0];
  EXPECT_EQ(entry.at("object"), object.string());
  EXPECT_EQ(entry["map"]["built"], false);
  EXPECT_EQ(entry["map"]["file"], row.map_file.file.string());
  // Same seeds, other thread count: the same attempts and qualities.
  EXPECT_EQ(entry["original"]["attempts"], row.original.attempts);
  EXPECT_EQ(entry["grasp_map"]["attempts"], row.with_map.attempts);
  EXPECT_EQ(entry["second_original"]["attempts"], row.second_original.attempts);
  EXPECT_EQ(entry["second_original"]["grasps"], 1);
  EXPECT_EQ(entry["diversity"]["cluster_ratio"], 1.0);  // one grasp each: one cluster each
  EXPECT_DOUBLE_EQ(entry["grasp_map"]["mean_quality"].get<double>(), row.with_map.mean_quality());

  const test::CommandResult bad =
      test::run_cli({"bench", "table1", "--objects", (dir / "missing.ply").string(), "--grasps",
                     "1", "--cache-dir", options.cache_dir.string()});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("graspmap: error:"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace graspmap
