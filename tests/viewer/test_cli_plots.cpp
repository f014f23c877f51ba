// bench table1 | table2 | sweep --plot and capmap export --plot on the real binary: small runs
// (2 grasps per planner of the fast objects, 5-grasp maps, a 10 cm capability map, maps cached
// between the commands), each page's drawn
// numbers compared with the JSON the same run wrote (--out) or the map file.
#include <gtest/gtest.h>

#include <regex>

#include <nlohmann/json.hpp>

#include "graspmap/capability/map_file.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/grasp_map/grasp_map_sampler_options.hpp"
#include "plot_page_reader.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::drawn;
using test::drawn_values;
using test::json_number;

// The shared folder: the capability map and the grasp maps are built once for all tests here.
const fs::path& work_dir() {
  static const fs::path dir = test::temp_dir("plot-cli");
  return dir;
}

std::string capability_map() {
  const fs::path file = work_dir() / "arm.h5";
  if (!fs::exists(file)) {
    const test::CommandResult r = test::run_cli({"capmap", "build", "--voxel", "0.1", "--points",
                                                 "30", "--rolls", "2", "--out", file.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  return file.string();
}

std::vector<std::string> small_run(std::vector<std::string> args) {
  for (const char* option : {"--map-grasps", "5", "--grasps", "2", "--cache-dir"})
    args.emplace_back(option);
  args.push_back((work_dir() / "cache").string());
  return args;
}

// The page was made by this command (its footer) today-ish (a UTC date and time).
void expect_provenance(const std::string& page, const std::string& command_part) {
  EXPECT_NE(page.find(command_part), std::string::npos) << command_part;
  EXPECT_TRUE(std::regex_search(
      page, std::regex("<span id=\"date\">20\\d\\d-\\d\\d-\\d\\d \\d\\d:\\d\\d:\\d\\d UTC")));
}

TEST(PlotCli, Table1PageHoldsTheRunsNumbers) {
  const fs::path json_file = work_dir() / "t1.json", page_file = work_dir() / "t1.html";
  const test::CommandResult r =
      test::run_cli(small_run({"bench", "table1", "--objects", "sphere", "banana", "--out",
                               json_file.string(), "--plot", page_file.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json table = json::parse(read_file(json_file));
  const std::string page = read_file(page_file);
  const auto values = drawn_values(page);
  ASSERT_EQ(values.size(), 20u);
  for (const json& row : table["rows"]) {
    const std::string object = row["object"];
    for (const char* planner : {"original", "grasp_map"}) {
      EXPECT_EQ(drawn(values, object + '/' + planner + "/ms"),
                json_number(row[planner]["time_per_grasp_ms"]));
      EXPECT_EQ(drawn(values, object + '/' + planner + "/quality"),
                json_number(row[planner]["mean_quality"]));
    }
    EXPECT_EQ(drawn(values, object + "/paper_original/ms"), row["paper"]["original_ms"]);
    EXPECT_EQ(drawn(values, object + "/paper_improved/quality"), row["paper"]["grasp_map_quality"]);
    EXPECT_EQ(drawn(values, object + "/speedup"), row["speedup"].get<double>());
    EXPECT_EQ(drawn(values, object + "/paper_speedup"), row["paper"]["speedup"].get<double>());
  }
  expect_provenance(page, "graspmap bench table1 --objects sphere banana --out");
}

TEST(PlotCli, Table2AndSweepPagesHoldTheRunsNumbers) {
  const std::string arm = capability_map();
  const fs::path t2_json = work_dir() / "t2.json", t2_page = work_dir() / "t2.html";
  const test::CommandResult t2 =
      test::run_cli(small_run({"bench", "table2", "--objects", "sphere", "--capmap", arm, "--out",
                               t2_json.string(), "--plot", t2_page.string()}));
  ASSERT_EQ(t2.exit_code, 0) << t2.err;
  const json table = json::parse(read_file(t2_json));
  const auto t2_values = drawn_values(read_file(t2_page));
  const json& centre = table["placements"][0];
  EXPECT_EQ(drawn(t2_values, "sphere/improved/ms"),
            json_number(centre["improved"]["time_per_grasp_ms"]));
  EXPECT_EQ(drawn(t2_values, "sphere/original/quality"),
            json_number(centre["original"]["mean_quality"]));
  EXPECT_EQ(drawn(t2_values, "sphere/paper_improved/ms"), centre["paper"]["improved_ms"]);
  EXPECT_EQ(drawn(t2_values, "sphere/speedup"), json_number(centre["speedup"]));
  // The improved planner's sampler is recorded: the defaults here, the options given below.
  EXPECT_EQ(table["sampler"]["theta_mean_quality"], GraspMapSamplerOptions{}.theta_mean_quality);
  EXPECT_EQ(table["sampler"]["min_perplexity"], GraspMapSamplerOptions{}.min_perplexity);

  const fs::path sw_json = work_dir() / "sweep.json", sw_page = work_dir() / "sweep.html";
  const test::CommandResult sweep = test::run_cli(
      small_run({"bench", "sweep", "--object", "sphere", "--positions", "2", "--orientations", "1",
                 "--theta-mean", "3", "--min-perplexity", "0.25", "--capmap", arm, "--out",
                 sw_json.string(), "--plot", sw_page.string()}));
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  const json sweep_json = json::parse(read_file(sw_json));
  EXPECT_EQ(sweep_json["sampler"]["theta_mean_quality"], 3.0);
  EXPECT_EQ(sweep_json["sampler"]["min_perplexity"], 0.25);
  const json placements = sweep_json["placements"];
  const std::string page = read_file(sw_page);
  const auto values = drawn_values(page);
  ASSERT_EQ(placements.size(), 2u);
  ASSERT_EQ(values.size(), 2 * placements.size());
  for (const json& p : placements) {
    const std::string cell =
        std::to_string(p["position_index"].get<int>()) + ':' + json(p["yaw"].get<double>()).dump();
    bool found = false;
    EXPECT_EQ(drawn(values, cell + "/speedup", &found), json_number(p["speedup"])) << cell;
    EXPECT_TRUE(found) << cell;
    EXPECT_EQ(drawn(values, cell + "/reachability"), p["mean_reachability"].get<double>());
  }
  expect_provenance(page, "bench sweep --object sphere --positions 2");
}

// --repeats 2: the runs of seeds 1 and 3 side by side, and each placement pooled over them; the
// pooled ratio recomputed here from the runs' own numbers.
TEST(PlotCli, Table2RepeatsPoolTheRunsGrasps) {
  const std::string arm = capability_map();
  const fs::path out = work_dir() / "t2-repeats.json";
  const test::CommandResult r =
      test::run_cli(small_run({"bench", "table2", "--objects", "sphere", "--capmap", arm,
                               "--repeats", "2", "--out", out.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Pooled over 2 runs"), std::string::npos) << r.out;
  const json result = json::parse(read_file(out));
  ASSERT_EQ(result["runs"].size(), 2u);
  EXPECT_EQ(result["runs"][0]["seed"], 1);
  EXPECT_EQ(result["runs"][1]["seed"], 3);
  double original = 0.0, improved = 0.0, original_n = 0.0, improved_n = 0.0;
  for (const json& run : result["runs"]) {
    const json& p = run["placements"][0];
    original += p["original"]["mean_quality"].get<double>() * p["original"]["grasps"].get<double>();
    improved += p["improved"]["mean_quality"].get<double>() * p["improved"]["grasps"].get<double>();
    original_n += p["original"]["grasps"].get<double>();
    improved_n += p["improved"]["grasps"].get<double>();
  }
  const json& pooled = result["pooled"][0];
  EXPECT_EQ(pooled["runs"], 2);
  EXPECT_EQ(pooled["object"], "sphere");
  EXPECT_EQ(pooled["original_grasps"].get<double>(), original_n);
  EXPECT_NEAR(pooled["quality_ratio"].get<double>(),
              (improved / improved_n) / (original / original_n), 1e-9);
  EXPECT_LE(pooled["quality_ratio_interval"][0].get<double>(),
            pooled["quality_ratio"].get<double>());
  EXPECT_GE(pooled["quality_ratio_interval"][1].get<double>(),
            pooled["quality_ratio"].get<double>());
}

TEST(PlotCli, CapmapExportPlotsAPlaneOfTheMapsIndex) {
  const std::string arm = capability_map();
  const fs::path page_file = work_dir() / "index.html";
  const test::CommandResult r =
      test::run_cli({"capmap", "export", arm, "--what", "index", "--plot", page_file.string(),
                     "--slice-axis", "y", "--slice-at", "0.05"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["plot"], page_file.string());
  const CapabilityMap map = load_capability_map(arm);
  const auto values = drawn_values(read_file(page_file));
  const auto& dims = map.grid().dims();
  ASSERT_EQ(values.size(), static_cast<std::size_t>(dims[0] * dims[2]));
  int reachable = 0;
  for (const test::DrawnValue& v : values) {
    const std::size_t voxel = std::stoul(v.key.substr(std::string("voxel ").size()));
    EXPECT_NEAR(map.grid().center(voxel).y(), 0.05, map.grid().edge() / 2 + 1e-12);
    EXPECT_EQ(v.value, static_cast<double>(map.reachability_index(voxel))) << v.key;
    reachable += *v.value > 0.0;
  }
  EXPECT_GT(reachable, 10) << "a plane through the arm's workspace";
  expect_provenance(read_file(page_file), "graspmap capmap export");
}

TEST(PlotCli, BadOutputsAndOptionsFailBeforeAnyWork) {
  const fs::path dir = test::temp_dir("plot-cli-errors");
  const auto fails = [](const std::vector<std::string>& args, const std::string& says) {
    const test::CommandResult r = test::run_cli(args);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  };
  const std::string missing = (dir / "no-such-folder" / "plot.html").string();
  // The cache folder is never made: the page's folder is checked before the run.
  const std::string cache = (dir / "cache").string();
  fails({"bench", "table1", "--objects", "sphere", "--cache-dir", cache, "--plot", missing},
        "no-such-folder' does not exist");
  fails({"bench", "table2", "--objects", "sphere", "--cache-dir", cache, "--plot", missing},
        "does not exist");
  fails({"bench", "sweep", "--cache-dir", cache, "--plot", dir.string()}, "is a directory");
  fails({"bench", "sweep", "--cache-dir", cache, "--repeats", "3", "--heatmap",
         (dir / "h.csv").string()},
        "leave them out with --repeats 3");
  fails({"bench", "table2", "--cache-dir", cache, "--repeats", "2", "--plot",
         (dir / "p.html").string()},
        "--heatmap and --plot draw one run");
  fails({"bench", "table2", "--cache-dir", cache, "--repeats", "0"}, "--repeats");
  EXPECT_FALSE(fs::exists(cache));
  const std::string arm = capability_map();
  const std::string page = (dir / "index.html").string();
  fails({"capmap", "export", arm, "--plot", page}, "add --what index");
  fails({"capmap", "export", arm, "--what", "index"}, "give --out");
  fails({"capmap", "export", arm, "--what", "index", "--plot", page, "--slice-at", "50"},
        "outside the map's z range");
  fails({"capmap", "export", (dir / "none.h5").string(), "--what", "index", "--plot", page},
        "none.h5");
  EXPECT_FALSE(fs::exists(page));
}

}  // namespace
}  // namespace graspmap
