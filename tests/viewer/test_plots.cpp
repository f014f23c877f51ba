// The plot pages (src/viewer: svg_plot, plot_page, bench_plots, reachability_slice): numbers for
// a person and exactly, the colour scale's anchors, and each page's drawn values read back and
// compared with hand-made data.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bench_plots.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "html_text.hpp"
#include "plot_page_reader.hpp"
#include "reachability_slice.hpp"
#include "svg_plot.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::drawn;
using test::drawn_values;

const PlotProvenance kMadeBy{"graspmap bench example --seed 1", "2026-01-02 03:04:05 UTC"};

TEST(PlotText, NumbersReadAsTheViewerWritesThem) {
  // JavaScript: Number(x.toPrecision(4)).toString() and x.toExponential(3).
  EXPECT_EQ(display_number(4.81), "4.81");
  EXPECT_EQ(display_number(1466.72), "1467");
  EXPECT_EQ(display_number(0.06482406166801057), "0.06482");
  EXPECT_EQ(display_number(100.0), "100");
  EXPECT_EQ(display_number(0.0), "0");
  EXPECT_EQ(display_number(-0.0), "0");
  EXPECT_EQ(display_number(12346.0), "1.235e+4");
  EXPECT_EQ(display_number(0.0001234), "1.234e-4");
  EXPECT_EQ(display_number(-2.5e-7), "-2.500e-7");
  EXPECT_EQ(display_number(std::numeric_limits<double>::quiet_NaN()), "-");
  // Exact numbers read back to the same double.
  for (double x : {0.1, 1.0 / 3.0, 6.084818043278453, 1e-300, -7.25})
    EXPECT_EQ(std::stod(exact_number(x)), x) << exact_number(x);
  EXPECT_EQ(exact_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(html_escape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
}

TEST(PlotColours, TheScaleRunsThroughViridisAnchors) {
  const ColourScale scale{10.0, 30.0};
  EXPECT_EQ(scale.colour(10.0), "#440154");
  EXPECT_EQ(scale.colour(20.0), "#21918c");
  EXPECT_EQ(scale.colour(30.0), "#fde725");
  EXPECT_EQ(scale.colour(-5.0), "#440154");  // clamped
  EXPECT_EQ(scale.colour(99.0), "#fde725");
  // Halfway between the first two anchors (0x44,0x01,0x54) and (0x3b,0x52,0x8b).
  EXPECT_EQ(scale.colour(12.5), "#402a70");
}

json stats(std::optional<double> ms, double quality, int grasps) {
  return {{"time_per_grasp_ms", ms ? json(*ms) : json(nullptr)},
          {"mean_quality", quality},
          {"grasps", grasps}};
}

json table1_example() {
  json sphere = {{"object", "sphere"},
                 {"original", stats(35.03, 0.0648, 3)},
                 {"grasp_map", stats(50.9, 0.0562, 3)},
                 {"speedup", 35.03 / 50.9},
                 {"paper",
                  {{"original_ms", 22},
                   {"original_quality", 0.59},
                   {"grasp_map_ms", 26},
                   {"grasp_map_quality", 0.575},
                   {"speedup", 22.0 / 26.0}}}};
  // An object the paper has no figures for, whose grasp-map run found nothing (speed-up 0).
  json scan = {{"object", "scan.obj"},
               {"original", stats(119.5, 0.127, 3)},
               {"grasp_map", stats(std::nullopt, 0.0, 0)},
               {"speedup", 0.0}};
  return {{"options", {{"hand", "default"}, {"map_grasps", 5}, {"threads", 1}}},
          {"rows", {sphere, scan}}};
}

TEST(BenchPlots, Table1BarsCarryTheRowsNumbers) {
  const json table = table1_example();
  const std::string page = plot_page_html(table1_plot(table), kMadeBy);
  const auto values = drawn_values(page);
  ASSERT_EQ(values.size(), 2u * (4 + 4 + 2));  // per object: 4 time, 4 quality, 2 speed-up bars
  EXPECT_EQ(drawn(values, "sphere/original/ms"), 35.03);
  EXPECT_EQ(drawn(values, "sphere/grasp_map/ms"), 50.9);
  EXPECT_EQ(drawn(values, "sphere/paper_original/ms"), 22.0);
  EXPECT_EQ(drawn(values, "sphere/paper_improved/ms"), 26.0);
  EXPECT_EQ(drawn(values, "sphere/original/quality"), 0.0648);
  EXPECT_EQ(drawn(values, "sphere/grasp_map/quality"), 0.0562);
  EXPECT_EQ(drawn(values, "sphere/paper_original/quality"), 0.59);
  EXPECT_EQ(drawn(values, "sphere/paper_improved/quality"), 0.575);
  EXPECT_EQ(drawn(values, "sphere/speedup"), 35.03 / 50.9);
  EXPECT_EQ(drawn(values, "sphere/paper_speedup"), 22.0 / 26.0);
  bool found = false;
  EXPECT_EQ(drawn(values, "scan.obj/grasp_map/ms", &found), std::nullopt);
  EXPECT_TRUE(found);
  EXPECT_EQ(drawn(values, "scan.obj/speedup", &found), std::nullopt);  // 0 means undefined
  EXPECT_TRUE(found);
  EXPECT_EQ(drawn(values, "scan.obj/paper_original/ms", &found), std::nullopt);
  EXPECT_TRUE(found);
  // Self-explaining: title, axes with units, legend, the command and date, hover sentences.
  for (const char* text :
       {"<title>graspmap bench table1", "time per grasp (ms)", "mean quality (epsilon, unitless)",
        "original, paper", "grasp-map planner, measured", "graspmap bench example --seed 1",
        "2026-01-02 03:04:05 UTC", "data-hover=\"sphere, original, measured: 35.03 ms\"",
        "data-hover=\"scan.obj, grasp-map planner, measured: none\""})
    EXPECT_NE(page.find(text), std::string::npos) << text;
  EXPECT_EQ(page.find("http://", page.find("<body>")), page.find("http://www.w3.org/2000/svg"))
      << "nothing but the SVG namespace may name a network address";
}

TEST(BenchPlots, Table2ReadsThePlacementsAndTheImprovedPlanner) {
  json placement = {{"object", "mug"},
                    {"original", stats(395.5, 0.13, 4)},
                    {"improved", stats(68.25, 0.157, 4)},
                    {"speedup", 395.5 / 68.25},
                    {"paper",
                     {{"original_ms", 395},
                      {"original_quality", 0.130},
                      {"improved_ms", 68},
                      {"improved_quality", 0.157},
                      {"speedup", 395.0 / 68.0}}}};
  const json table = {{"capability_map", "arm.h5"}, {"placements", {placement}}};
  const std::string page = plot_page_html(table2_plot(table), kMadeBy);
  const auto values = drawn_values(page);
  EXPECT_EQ(values.size(), 10u);
  EXPECT_EQ(drawn(values, "mug/improved/ms"), 68.25);
  EXPECT_EQ(drawn(values, "mug/paper_improved/ms"), 68.0);
  EXPECT_EQ(drawn(values, "mug/paper_improved/quality"), 0.157);
  EXPECT_EQ(drawn(values, "mug/speedup"), 395.5 / 68.25);
  EXPECT_NE(page.find("time per reachable grasp (ms)"), std::string::npos);
  EXPECT_NE(page.find("arm.h5"), std::string::npos);
}

json placement(int position, double yaw, double distance, std::optional<double> speedup,
               double reachability) {
  return {{"object", "sphere"},
          {"position_index", position},
          {"yaw", yaw},
          {"distance_from_centre", distance},
          {"mean_reachability", reachability},
          {"original", stats(100.0, 0.5, 2)},
          {"improved", stats(speedup ? std::optional<double>(100.0 / *speedup) : std::nullopt, 0.5,
                             speedup ? 2 : 0)},
          {"speedup", speedup ? json(*speedup) : json(nullptr)}};
}

TEST(BenchPlots, TheSweepIsAHeatMapOfPositionsByRotations) {
  const double quarter = std::acos(0.0);
  // Positions 0..2 by yaws 0 and pi/2, position 2 at yaw pi/2 not measured, position 1 at yaw
  // pi/2 without a reachable grasp of the improved planner.
  const json sweep = {{"capability_map", "arm.h5"},
                      {"voxel_size", 0.05},
                      {"placements",
                       {placement(0, 0.0, 0.0, 6.5, 80.0), placement(0, quarter, 0.0, 5.5, 79.0),
                        placement(1, 0.0, 0.2, 9.25, 40.0), placement(1, quarter, 0.2, {}, 41.0),
                        placement(2, 0.0, 0.4, 14.0, 9.0)}}};
  const std::string page = plot_page_html(sweep_plot(sweep), kMadeBy);
  const auto values = drawn_values(page);
  ASSERT_EQ(values.size(), 12u);  // 3 x 2 cells in each of the two maps
  const std::string yaw = ':' + exact_number(quarter);
  const std::string zero = ':' + exact_number(0.0);
  // The first map, top row first: the distance from the centre grows upwards.
  const std::vector<std::string> order = {"2" + zero + "/speedup", "2" + yaw + "/speedup",
                                          "1" + zero + "/speedup", "1" + yaw + "/speedup",
                                          "0" + zero + "/speedup", "0" + yaw + "/speedup"};
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(values[i].key, order[i]);
  EXPECT_EQ(drawn(values, "0" + zero + "/speedup"), 6.5);
  EXPECT_EQ(drawn(values, "0" + yaw + "/speedup"), 5.5);
  EXPECT_EQ(drawn(values, "1" + zero + "/speedup"), 9.25);
  EXPECT_EQ(drawn(values, "1" + yaw + "/speedup"), std::nullopt);
  EXPECT_EQ(drawn(values, "2" + yaw + "/speedup"), std::nullopt);
  EXPECT_EQ(drawn(values, "2" + zero + "/speedup"), 14.0);
  EXPECT_EQ(drawn(values, "1" + yaw + "/reachability"), 41.0);
  EXPECT_EQ(drawn(values, "2" + zero + "/reachability"), 9.0);
  // The colour bar spans the finite speed-ups; the hover sentences name the placement.
  EXPECT_NE(page.find("class=\"legend-max\" data-value=\"14.0\""), std::string::npos);
  EXPECT_NE(page.find("class=\"legend-min\" data-value=\"5.5\""), std::string::npos);
  for (const char* text :
       {"0.2 m from the centre, yaw 90 deg: speed-up none (original 100 ms, improved none per "
        "reachable grasp)",
        "0.4 m from the centre, yaw 90 deg: not measured",
        "0 m from the centre, yaw 0 deg: speed-up 6.5 (original 100 ms, improved 15.38 ms",
        "distance from the workspace centre (m)",
        "rotation of the object about the vertical axis (deg)",
        "colour: speed-up (original / improved time per reachable grasp)"})
    EXPECT_NE(page.find(text), std::string::npos) << text;
}

TEST(BenchPlots, RefuseJsonThatIsNotTheirBenchmarks) {
  const auto says = [](const auto& plot, const json& input, const std::string& message) {
    try {
      plot(input);
      ADD_FAILURE() << "accepted " << input.dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  says(table1_plot, json::object(), "has no \"rows\"");
  says(table1_plot, json{{"rows", json::array()}}, "not a non-empty array");
  says(table1_plot, json{{"rows", {{{"object", "mug"}}}}}, "the row of mug has no \"original\"");
  json text_time = table1_example();
  text_time["rows"][0]["original"]["time_per_grasp_ms"] = "fast";
  says(table1_plot, text_time, "\"time_per_grasp_ms\" of the row of sphere is not a number");
  says(table2_plot, table1_example(), "has no \"placements\"");  // a table1 file
  says(sweep_plot, json::array(), "has no \"placements\"");
  const json twice = {
      {"placements", {placement(0, 0.0, 0.0, 2.0, 1.0), placement(0, 0.0, 0.0, 3.0, 1.0)}}};
  says(sweep_plot, twice, "two placements at position 0, yaw 0 deg");
}

// A 3 x 4 x 2 grid of 10 cm voxels at the origin whose reachability index is the voxel number.
CapabilityMap numbered_map(bool empty = false) {
  MapHeader header;
  header.arm = {"synthetic", "base", "tip", "hash", "direction-cone"};
  header.reach = {{0.15, 0.2, 0.1}, 1.0};
  header.grid = VoxelGrid({0, 0, 0}, 0.1, {3, 4, 2});
  header.points = 30;
  header.rolls = 2;
  const std::size_t n = header.grid.size();
  std::vector<Shape> shapes(n);
  std::vector<float> index(n), sfe(n, 0.0f);
  for (std::size_t v = 0; v < n; ++v) {
    shapes[v].kind = empty ? ShapeKind::empty : ShapeKind::sphere;
    index[v] = empty ? 0.0f : static_cast<float>(v);
  }
  return CapabilityMap(header, shapes, index, sfe);
}

TEST(ReachabilitySlicePlot, DrawsOneLayerOfTheGridAsItLies) {
  const CapabilityMap map = numbered_map();
  // By default through the most reachable voxel: the last, cell (2, 3, 1): the layer z = 0.15.
  const PlotPage page = reachability_slice_plot(map, {}, "numbered.h5");
  const auto values = drawn_values(plot_page_html(page, kMadeBy));
  ASSERT_EQ(values.size(), 12u);
  std::size_t i = 0;
  for (int y = 3; y >= 0; --y)  // rows top first: y upwards
    for (int x = 0; x < 3; ++x, ++i) {
      const std::size_t voxel = static_cast<std::size_t>((x * 4 + y) * 2 + 1);
      EXPECT_EQ(values[i].key, "voxel " + std::to_string(voxel));
      EXPECT_EQ(values[i].value, static_cast<double>(voxel));
    }
  EXPECT_NE(page.title.find("z = 0.15 m"), std::string::npos) << page.title;

  // The plane x = 0.15 (layer 1): y across, z upwards.
  const auto across =
      drawn_values(plot_page_html(reachability_slice_plot(map, {0, 0.15}, "numbered.h5"), kMadeBy));
  ASSERT_EQ(across.size(), 8u);
  i = 0;
  for (int z = 1; z >= 0; --z)
    for (int y = 0; y < 4; ++y, ++i)
      EXPECT_EQ(across[i].value, static_cast<double>((1 * 4 + y) * 2 + z));
  // The scale is the index's whole range, whatever the map holds.
  const std::string html = plot_page_html(page, kMadeBy);
  EXPECT_NE(html.find("class=\"legend-max\" data-value=\"100.0\""), std::string::npos);
  EXPECT_NE(html.find("reachability index (% of sphere points reachable)"), std::string::npos);
  EXPECT_NE(html.find("x 0.25 m, y 0.35 m (voxel 23): reachability index 23 %"), std::string::npos);
}

TEST(ReachabilitySlicePlot, RefusesPlanesOutsideTheMapAndEmptyMaps) {
  const CapabilityMap map = numbered_map();
  EXPECT_THROW(reachability_slice_plot(map, {2, 0.2}, "m.h5"), InputError);  // z in [0, 0.2)
  EXPECT_THROW(reachability_slice_plot(map, {2, -0.01}, "m.h5"), InputError);
  EXPECT_THROW(reachability_slice_plot(map, {3, 0.1}, "m.h5"), InputError);
  EXPECT_NO_THROW(reachability_slice_plot(map, {2, 0.0}, "m.h5"));
  EXPECT_THROW(reachability_slice_plot(numbered_map(true), {}, "m.h5"), InputError);
  EXPECT_NO_THROW(reachability_slice_plot(numbered_map(true), {2, 0.1}, "m.h5"));
}

TEST(PlotPageFile, IsWrittenAtomicallyOrNotAtAll) {
  const fs::path dir = test::temp_dir("plot-page");
  const PlotPage page = table1_plot(table1_example());
  write_plot_page(dir / "t1.html", page, kMadeBy);
  EXPECT_EQ(read_file(dir / "t1.html"), plot_page_html(page, kMadeBy));
  EXPECT_THROW(write_plot_page(dir / "missing" / "t1.html", page, kMadeBy), FileError);
  fs::create_directory(dir / "folder.html");
  EXPECT_THROW(write_plot_page(dir / "folder.html", page, kMadeBy), FileError);
  // Nothing but the page: no temporary file left behind.
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace graspmap
