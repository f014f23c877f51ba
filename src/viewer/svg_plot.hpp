#pragma once

// Plots as inline SVG markup: a heat map with a colour bar and grouped bars with a legend. Each
// drawn value carries data-key (what it is), data-value (the exact number, html_text.hpp's
// exact_number) and data-hover (the sentence the page shows under the cursor), so a page is
// checked against its data by reading its text, without a browser.

#include <optional>
#include <string>
#include <vector>

namespace graspmap {

/// A sequential colour scale (viridis' five anchor colours, interpolated in sRGB) over [low, high].
struct ColourScale {
  double low = 0.0;
  double high = 1.0;
  /// "#rrggbb"; values outside the range take the end colours.
  std::string colour(double value) const;
};

struct HeatMapCell {
  std::optional<double> value;  ///< none: drawn hatched grey ("no value", e.g. no grasp found)
  std::string key;
  std::string hover;
};

struct HeatMap {
  std::string title;
  std::string x_label;                          ///< with its unit
  std::string y_label;                          ///< with its unit
  std::string value_label;                      ///< the colour bar's quantity with its unit
  std::vector<std::string> column_labels;       ///< one per column, "" for no tick
  std::vector<std::string> row_labels;          ///< one per row, top row first, "" for no tick
  std::vector<std::vector<HeatMapCell>> cells;  ///< [row][column]
  /// The colour range; by default the finite values' minimum and maximum.
  std::optional<ColourScale> scale;
  bool annotate = true;  ///< write each value in its cell (for small grids)
};

/// The heat map as one <svg> element. Error when `cells` is not rows x columns.
std::string heat_map_svg(const HeatMap& map);

struct BarSeries {
  std::string name;
  std::string colour;  ///< "#rrggbb"
  bool light = false;  ///< drawn lighter (the paper's figures beside ours)
};

struct BarGroup {
  std::string label;
  std::vector<std::optional<double>> values;  ///< one per series; none: "none" at the baseline
  std::vector<std::string> keys;              ///< one per series
};

struct BarChart {
  std::string title;
  std::string y_label;  ///< with its unit
  std::string unit;     ///< appended to values under the cursor ("ms"); may be empty
  std::vector<BarSeries> series;
  std::vector<BarGroup> groups;
};

/// The shared definitions the plots refer to (the hatch of cells without a value, the colour
/// bar's gradient): once per page, before the plots.
std::string plot_page_defs();

/// The chart as one <svg> element, the y axis from 0 to a round number above the largest value.
/// Error when a group has not one value and one key per series.
std::string bar_chart_svg(const BarChart& chart);

}  // namespace graspmap
