#include "bench_plots.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include "graspmap/core/error.hpp"
#include "html_text.hpp"
#include "svg_plot.hpp"

namespace graspmap {

namespace {

using nlohmann::json;

const json& field(const json& object, const char* key, const std::string& where) {
  if (!object.is_object() || !object.contains(key))
    throw InputError("bench JSON: " + where + " has no \"" + key + "\"");
  return object[key];
}

// A plotted number: null (no grasp found) is none; anything else but a number is an error.
std::optional<double> number(const json& object, const char* key, const std::string& where) {
  const json& value = field(object, key, where);
  if (value.is_null()) return std::nullopt;
  if (!value.is_number())
    throw InputError("bench JSON: \"" + std::string(key) + "\" of " + where + " is not a number");
  return value.get<double>();
}

// Ratios the benchmarks write as 0 (table1) or null (table2, sweep) when undefined.
std::optional<double> ratio(const json& object, const char* key, const std::string& where) {
  const auto value = number(object, key, where);
  return value && *value > 0.0 ? value : std::nullopt;
}

std::string text(const json& object, const char* key, const std::string& where) {
  const json& value = field(object, key, where);
  if (!value.is_string())
    throw InputError("bench JSON: \"" + std::string(key) + "\" of " + where + " is not a string");
  return value.get<std::string>();
}

const json& array(const json& object, const char* key, const std::string& where) {
  const json& value = field(object, key, where);
  if (!value.is_array() || value.empty())
    throw InputError("bench JSON: \"" + std::string(key) + "\" of " + where +
                     " is not a non-empty array");
  return value;
}

std::string or_none(std::optional<double> value, const std::string& unit = "") {
  return value ? display_number(*value) + unit : "none";
}

double degrees(double radians) {
  return radians * 180.0 / std::numbers::pi;
}

// How table1 and table2 name their rows, planners and the paper's figures.
struct TableLayout {
  const char* command;         ///< "table1"
  const char* rows;            ///< the array of objects
  const char* improved;        ///< the improved planner's stats
  const char* paper_improved;  ///< prefix of its paper figures ("grasp_map" -> grasp_map_ms)
  std::string improved_name;
  std::string paper_table;
  std::string time_label;  ///< with its unit
};

PlotPage table_plot(const json& table, const TableLayout& layout) {
  const json& rows = array(table, layout.rows, std::string("bench ") + layout.command + " JSON");
  const std::string improved = layout.improved_name;
  const std::vector<BarSeries> planners = {{"original, measured", "#1f77b4", false},
                                           {"original, paper", "#1f77b4", true},
                                           {improved + ", measured", "#e6550d", false},
                                           {improved + ", paper", "#e6550d", true}};
  BarChart time{"Time per grasp", layout.time_label, "ms", planners, {}};
  BarChart quality{"Mean grasp quality", "mean quality (epsilon, unitless)", "", planners, {}};
  BarChart speedup{"Speed-up of the " + improved + " over the original",
                   "speed-up (original time / " + improved + " time)",
                   "x",
                   {{"measured", "#31a354", false}, {"paper", "#31a354", true}},
                   {}};
  const std::string paper_ms = std::string(layout.paper_improved) + "_ms";
  const std::string paper_quality = std::string(layout.paper_improved) + "_quality";
  std::size_t grasps = 0;
  for (const json& row : rows) {
    const std::string object = text(row, "object", "a row");
    const std::string where = "the row of " + object;
    const json& original = field(row, "original", where);
    const json& better = field(row, layout.improved, where);
    std::optional<double> paper[4];  // original ms, original quality, improved ms, quality
    std::optional<double> paper_speedup;
    if (row.contains("paper")) {
      const json& p = row["paper"];
      const std::string of = "the paper figures of " + object;
      paper[0] = number(p, "original_ms", of);
      paper[1] = number(p, "original_quality", of);
      paper[2] = number(p, paper_ms.c_str(), of);
      paper[3] = number(p, paper_quality.c_str(), of);
      paper_speedup = ratio(p, "speedup", of);
    }
    const auto key = [&](const char* planner, const char* what) {
      return object + '/' + planner + '/' + what;
    };
    time.groups.push_back({object,
                           {number(original, "time_per_grasp_ms", where), paper[0],
                            number(better, "time_per_grasp_ms", where), paper[2]},
                           {key("original", "ms"), key("paper_original", "ms"),
                            key(layout.improved, "ms"), key("paper_improved", "ms")}});
    quality.groups.push_back({object,
                              {number(original, "mean_quality", where), paper[1],
                               number(better, "mean_quality", where), paper[3]},
                              {key("original", "quality"), key("paper_original", "quality"),
                               key(layout.improved, "quality"), key("paper_improved", "quality")}});
    speedup.groups.push_back({object,
                              {ratio(row, "speedup", where), paper_speedup},
                              {object + "/speedup", object + "/paper_speedup"}});
    const auto count = number(original, "grasps", where);
    grasps = std::max(grasps, count ? static_cast<std::size_t>(*count) : 0);
  }
  PlotPage page;
  page.title = std::string("graspmap bench ") + layout.command + ": the original planner and the " +
               improved + " beside the paper's " + layout.paper_table;
  page.description =
      "Each object has four bars: the original planner (blue) and the " + improved +
      " (orange) as measured by this run (solid) and as the paper reports them (light; "
      "Zacharias, Borst, Hirzinger, on a Pentium D 3 GHz, so compare ratios rather than "
      "milliseconds). \"none\" marks a planner that found no grasp or a figure the paper has "
      "not. Point at a bar for its value.";
  page.facts.push_back({"grasps per object and planner", std::to_string(grasps)});
  if (table.contains("options")) {
    const json& options = table["options"];
    for (const auto& [name, fact] : {std::pair{"hand", "hand"},
                                     {"map_grasps", "grasps per grasp map"},
                                     {"threads", "threads"},
                                     {"metric", "quality metric"}})
      if (options.contains(name))
        page.facts.push_back({fact, options[name].is_string() ? options[name].get<std::string>()
                                                              : options[name].dump()});
  }
  if (table.contains("capability_map") && table["capability_map"].is_string())
    page.facts.push_back({"capability map", table["capability_map"].get<std::string>()});
  page.figures = {bar_chart_svg(time), bar_chart_svg(quality), bar_chart_svg(speedup)};
  return page;
}

// One heat-map cell per (position, yaw) of the sweep's placements.
struct SweepGrid {
  std::vector<int> positions;  // ascending
  std::vector<double> yaws;    // ascending
  std::map<std::pair<int, double>, const json*> placements;
  std::map<int, double> distance;  // of each position
};

SweepGrid sweep_grid(const json& placements) {
  SweepGrid grid;
  std::set<int> positions;
  std::set<double> yaws;
  for (const json& placement : placements) {
    const auto position = number(placement, "position_index", "a placement");
    const auto yaw = number(placement, "yaw", "a placement");
    const auto distance = number(placement, "distance_from_centre", "a placement");
    if (!position || !yaw || !distance)
      throw InputError("bench JSON: a placement without position_index, yaw or distance");
    const int p = static_cast<int>(*position);
    if (!grid.placements.emplace(std::make_pair(p, *yaw), &placement).second)
      throw InputError("bench JSON: two placements at position " + std::to_string(p) + ", yaw " +
                       display_number(degrees(*yaw)) + " deg");
    positions.insert(p);
    yaws.insert(*yaw);
    grid.distance[p] = *distance;
  }
  grid.positions.assign(positions.begin(), positions.end());
  grid.yaws.assign(yaws.begin(), yaws.end());
  return grid;
}

// A heat map over the sweep's grid, the distance from the centre growing upwards; `value` of a
// placement is the cell's value, `hover` its sentence after the placement's description.
template <class Value, class Hover>
HeatMap sweep_heat_map(const SweepGrid& grid, std::string title, std::string value_label,
                       const char* key_suffix, Value value, Hover hover) {
  HeatMap map;
  map.title = std::move(title);
  map.x_label = "rotation of the object about the vertical axis (deg)";
  map.y_label = "distance from the workspace centre (m)";
  map.value_label = std::move(value_label);
  for (double yaw : grid.yaws) map.column_labels.push_back(display_number(degrees(yaw)));
  for (auto p = grid.positions.rbegin(); p != grid.positions.rend(); ++p) {
    const double distance = grid.distance.at(*p);
    map.row_labels.push_back(display_number(distance));
    std::vector<HeatMapCell> row;
    for (double yaw : grid.yaws) {
      const std::string place = display_number(distance) + " m from the centre, yaw " +
                                display_number(degrees(yaw)) + " deg: ";
      const std::string key = std::to_string(*p) + ':' + exact_number(yaw) + '/' + key_suffix;
      const auto it = grid.placements.find({*p, yaw});
      if (it == grid.placements.end()) {
        row.push_back({std::nullopt, key, place + "not measured"});
        continue;
      }
      row.push_back({value(*it->second), key, place + hover(*it->second)});
    }
    map.cells.push_back(std::move(row));
  }
  return map;
}

}  // namespace

PlotPage table1_plot(const json& table1) {
  return table_plot(table1, {"table1", "rows", "grasp_map", "grasp_map", "grasp-map planner",
                             "Table 1", "time per grasp (ms)"});
}

PlotPage table2_plot(const json& table2) {
  return table_plot(table2,
                    {"table2", "placements", "improved", "improved", "grasp map + capability map",
                     "Table 2", "time per reachable grasp (ms)"});
}

PlotPage sweep_plot(const json& sweep) {
  const json& placements = array(sweep, "placements", "bench sweep JSON");
  const SweepGrid grid = sweep_grid(placements);
  const std::string object = text(placements.front(), "object", "a placement");
  const auto speedup_of = [](const json& p) { return ratio(p, "speedup", "a placement"); };
  const auto ms = [](const json& p, const char* planner) {
    return number(field(p, planner, "a placement"), "time_per_grasp_ms", "a placement");
  };
  const HeatMap speedups =
      sweep_heat_map(grid, "Speed-up of the improved planner (grasp map + capability map)",
                     "speed-up (original / improved time per reachable grasp)", "speedup",
                     speedup_of, [&](const json& p) {
                       return "speed-up " + or_none(speedup_of(p)) + " (original " +
                              or_none(ms(p, "original"), " ms") + ", improved " +
                              or_none(ms(p, "improved"), " ms") + " per reachable grasp)";
                     });
  const auto reachability = [](const json& p) {
    return number(p, "mean_reachability", "a placement");
  };
  const HeatMap reach = sweep_heat_map(
      grid, "Mean reachability index around the object", "mean reachability index (%)",
      "reachability", reachability,
      [&](const json& p) { return "mean reachability index " + or_none(reachability(p), " %"); });

  PlotPage page;
  page.title =
      "graspmap bench sweep: speed-up of the improved planner over placements of the " + object;
  page.description =
      "Each cell is one placement of the object in front of the arm: its distance from the "
      "centre of the arm's workspace (upwards, from the centre to the border) and its rotation "
      "about the vertical axis (across). The first map's colour is the speed-up in time per "
      "reachable grasp of the improved planner (grasp map + capability map) over the original "
      "(uniform sampling, inverse kinematics after the fact); hatched grey: a planner found no "
      "reachable grasp. The second map shows how reachable the object's surroundings are, which "
      "is what the speed-up follows. Point at a cell for its values.";
  page.facts.push_back({"object", object});
  if (sweep.contains("capability_map") && sweep["capability_map"].is_string())
    page.facts.push_back({"capability map", sweep["capability_map"].get<std::string>()});
  for (const auto& [name, fact] :
       {std::pair{"voxel_size", "voxel edge"}, {"hand_reach", "hand reach"}})
    if (sweep.contains(name) && sweep[name].is_number())
      page.facts.push_back({fact, display_number(sweep[name].get<double>()) + " m"});
  if (placements.front().contains("paper")) {
    const auto paper = ratio(placements.front()["paper"], "speedup", "the paper figures");
    page.facts.push_back({"the paper's speed-up at the centre (Table 2)", or_none(paper)});
  }
  page.figures = {heat_map_svg(speedups), heat_map_svg(reach)};
  return page;
}

}  // namespace graspmap
