#include "svg_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "graspmap/core/error.hpp"
#include "html_text.hpp"

namespace graspmap {

namespace {

double count(std::size_t n) {
  return static_cast<double>(n);
}

// Coordinates in SVG user units (pixels at 100% zoom), one decimal.
std::string px(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", value);
  return text;
}

std::string attribute(const char* name, const std::string& value) {
  return std::string(" ") + name + "=\"" + html_escape(value) + '"';
}

// The data-* attributes and the native tooltip of one drawn value.
std::string data_attributes(const std::string& key, std::optional<double> value,
                            const std::string& hover) {
  return attribute("data-key", key) +
         attribute("data-value", value ? exact_number(*value) : "null") +
         attribute("data-hover", hover);
}

// About how wide a line of `characters` is at the plots' 13-15 px fonts (the page sizes each
// plot before any browser measures text).
double text_width(std::size_t characters) {
  return 9.0 * static_cast<double>(characters);
}

std::string text_element(double x, double y, const std::string& text, const std::string& extra) {
  return "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\"" + extra + ">" + html_escape(text) +
         "</text>\n";
}

using Rgb = std::array<double, 3>;

// viridis at 0, 1/4, 1/2, 3/4, 1.
constexpr std::array<Rgb, 5> kViridis = {{{0x44, 0x01, 0x54},
                                          {0x3b, 0x52, 0x8b},
                                          {0x21, 0x91, 0x8c},
                                          {0x5e, 0xc9, 0x62},
                                          {0xfd, 0xe7, 0x25}}};

std::string hex(const Rgb& rgb) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", static_cast<int>(std::lround(rgb[0])),
                static_cast<int>(std::lround(rgb[1])), static_cast<int>(std::lround(rgb[2])));
  return text;
}

Rgb viridis(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double at = t * (kViridis.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(at), kViridis.size() - 2);
  const double f = at - static_cast<double>(i);
  Rgb rgb{};
  for (int k = 0; k < 3; ++k) rgb[k] = kViridis[i][k] + f * (kViridis[i + 1][k] - kViridis[i][k]);
  return rgb;
}

// Dark text on the light end of the scale, white on the dark end.
std::string text_colour_on(double t) {
  const Rgb rgb = viridis(t);
  return 0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2] > 140.0 ? "#111" : "#fff";
}

// A round axis end at or above `value` (1, 2, 2.5 or 5 times a power of ten).
double round_up(double value) {
  if (!(value > 0.0)) return 1.0;
  const double power = std::pow(10.0, std::floor(std::log10(value)));
  for (double step : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (step * power >= value * (1.0 - 1e-12)) return step * power;
  return 10.0 * power;
}

ColourScale default_scale(const HeatMap& map) {
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (const auto& row : map.cells)
    for (const HeatMapCell& cell : row)
      if (cell.value && std::isfinite(*cell.value)) {
        low = std::min(low, *cell.value);
        high = std::max(high, *cell.value);
      }
  if (low > high) return {0.0, 1.0};
  return {low, high};
}

}  // namespace

std::string plot_page_defs() {
  std::string defs =
      "<svg width=\"0\" height=\"0\" style=\"position:absolute\" aria-hidden=\"true\"><defs>\n"
      "<pattern id=\"graspmap-hatch\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" "
      "patternTransform=\"rotate(45)\"><rect width=\"6\" height=\"6\" fill=\"#ddd\"/>"
      "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"6\" stroke=\"#999\" stroke-width=\"2\"/></pattern>\n"
      "<linearGradient id=\"graspmap-viridis\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
  for (std::size_t i = 0; i < kViridis.size(); ++i)
    defs += "<stop offset=\"" + px(100.0 * count(i) / count(kViridis.size() - 1)) +
            "%\" stop-color=\"" + hex(kViridis[i]) + "\"/>";
  return defs + "</linearGradient>\n</defs></svg>\n";
}

std::string ColourScale::colour(double value) const {
  const double span = high - low;
  return hex(viridis(span > 0.0 ? (value - low) / span : 0.5));
}

std::string heat_map_svg(const HeatMap& map) {
  const std::size_t rows = map.row_labels.size();
  const std::size_t columns = map.column_labels.size();
  if (map.cells.size() != rows || rows == 0 || columns == 0)
    throw Error("heat map: " + std::to_string(map.cells.size()) + " rows of cells for " +
                std::to_string(rows) + " row labels");
  for (const auto& row : map.cells)
    if (row.size() != columns) throw Error("heat map: a row has not one cell per column");

  const ColourScale scale = map.scale ? *map.scale : default_scale(map);
  const double cell = std::clamp(std::min(560.0 / count(columns), 420.0 / count(rows)), 3.0, 80.0);
  // The axis and colour labels run horizontally (long labels beside a small grid would clip):
  // the y label above the row ticks, the colour's quantity under the x label.
  const double left = 80, top = 60, grid_width = cell * count(columns),
               grid_height = cell * count(rows);
  const double bar_x = left + grid_width + 24, bar_width = 16;
  const double longest_line = text_width(std::max(
      {map.title.size(), map.y_label.size(), map.x_label.size() + 10, map.value_label.size() + 8}));
  const double width = std::max(bar_x + bar_width + 70, longest_line + 20);
  const double height = top + grid_height + 80;

  std::string svg = "<svg class=\"plot heat-map\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                    px(width) + "\" height=\"" + px(height) + "\" viewBox=\"0 0 " + px(width) +
                    ' ' + px(height) + "\">\n";
  svg += text_element(8, 22, map.title, " class=\"title\"");
  svg += text_element(8, top - 12, "\u2191 " + map.y_label, " class=\"axis-label\"");
  const bool annotate = map.annotate && cell >= 36;
  for (std::size_t r = 0; r < rows; ++r) {
    const double y = top + cell * count(r);
    for (std::size_t c = 0; c < columns; ++c) {
      const HeatMapCell& entry = map.cells[r][c];
      const double x = left + cell * count(c);
      const bool has_value = entry.value && std::isfinite(*entry.value);
      svg += "<rect class=\"cell\" x=\"" + px(x) + "\" y=\"" + px(y) + "\" width=\"" + px(cell) +
             "\" height=\"" + px(cell) + "\" fill=\"" +
             (has_value ? scale.colour(*entry.value) : std::string("url(#graspmap-hatch)")) + '"' +
             data_attributes(entry.key, has_value ? entry.value : std::nullopt, entry.hover) +
             "><title>" + html_escape(entry.hover) + "</title></rect>\n";
      if (annotate) {
        const double span = scale.high - scale.low;
        const double t = has_value && span > 0.0 ? (*entry.value - scale.low) / span : 0.5;
        svg += text_element(x + cell / 2, y + cell / 2 + 4,
                            has_value ? display_number(*entry.value) : "none",
                            " class=\"cell-label\" text-anchor=\"middle\" fill=\"" +
                                (has_value ? text_colour_on(t) : std::string("#333")) + '"');
      }
    }
    if (!map.row_labels[r].empty())
      svg += text_element(left - 6, y + cell / 2 + 4, map.row_labels[r],
                          " class=\"tick\" text-anchor=\"end\"");
  }
  for (std::size_t c = 0; c < columns; ++c)
    if (!map.column_labels[c].empty())
      svg += text_element(left + cell * count(c) + cell / 2, top + grid_height + 16,
                          map.column_labels[c], " class=\"tick\" text-anchor=\"middle\"");
  svg +=
      text_element(left, top + grid_height + 42, map.x_label + " \u2192", " class=\"axis-label\"");
  svg += text_element(8, top + grid_height + 66, "colour: " + map.value_label,
                      " class=\"axis-label\"");

  // The colour bar: the page's gradient of the scale (plot_page_defs), high at the top.
  svg += "<rect class=\"colour-bar\" x=\"" + px(bar_x) + "\" y=\"" + px(top) + "\" width=\"" +
         px(bar_width) + "\" height=\"" + px(grid_height) +
         "\" fill=\"url(#graspmap-viridis)\" stroke=\"#888\"/>\n";
  svg += text_element(bar_x + bar_width + 6, top + 10, display_number(scale.high),
                      " class=\"legend-max\"" + attribute("data-value", exact_number(scale.high)));
  svg += text_element(bar_x + bar_width + 6, top + grid_height, display_number(scale.low),
                      " class=\"legend-min\"" + attribute("data-value", exact_number(scale.low)));
  svg += "</svg>\n";
  return svg;
}

std::string bar_chart_svg(const BarChart& chart) {
  const std::size_t series = chart.series.size();
  double largest = 0.0;
  for (const BarGroup& group : chart.groups) {
    if (group.values.size() != series || group.keys.size() != series)
      throw Error("bar chart: the group " + group.label + " has not one value per series");
    for (const auto& value : group.values)
      if (value && std::isfinite(*value)) largest = std::max(largest, *value);
  }
  const double axis_top = round_up(largest);
  const double bar = 24, gap = 36, group_width = bar * count(series) + gap;
  const double left = 80, top = 44, plot_height = 260;
  const double plot_width = std::max(1.0, group_width * count(chart.groups.size()));
  const double legend_y = top + plot_height + 58;
  const double width = std::max(left + plot_width + 40, text_width(chart.title.size()) + left);
  const double height = legend_y + 22.0 * count(series) + 8;
  const auto y_of = [&](double value) { return top + plot_height * (1.0 - value / axis_top); };

  std::string svg = "<svg class=\"plot bar-chart\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                    px(width) + "\" height=\"" + px(height) + "\" viewBox=\"0 0 " + px(width) +
                    ' ' + px(height) + "\">\n";
  svg += text_element(left, 24, chart.title, " class=\"title\"");
  for (int tick = 0; tick <= 5; ++tick) {
    const double value = axis_top * tick / 5.0;
    const double y = y_of(value);
    svg += "<line class=\"grid\" x1=\"" + px(left) + "\" x2=\"" + px(left + plot_width) +
           "\" y1=\"" + px(y) + "\" y2=\"" + px(y) + "\"/>\n";
    svg +=
        text_element(left - 6, y + 4, display_number(value), " class=\"tick\" text-anchor=\"end\"");
  }
  svg += "<text class=\"axis-label\" text-anchor=\"middle\" transform=\"translate(" + px(20) + ' ' +
         px(top + plot_height / 2) + ") rotate(-90)\">" + html_escape(chart.y_label) + "</text>\n";
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    const BarGroup& group = chart.groups[g];
    const double x0 = left + group_width * count(g) + gap / 2;
    for (std::size_t s = 0; s < series; ++s) {
      const BarSeries& kind = chart.series[s];
      const double x = x0 + bar * count(s);
      const auto& value = group.values[s];
      const bool has_value = value && std::isfinite(*value);
      const std::string hover =
          group.label + ", " + kind.name + ": " +
          (has_value ? display_number(*value) + (chart.unit.empty() ? "" : " " + chart.unit)
                     : std::string("none"));
      const double y = has_value ? y_of(*value) : y_of(0.0);
      svg += "<rect class=\"bar\" x=\"" + px(x + 2) + "\" y=\"" + px(y) + "\" width=\"" +
             px(bar - 4) + "\" height=\"" + px(top + plot_height - y) + "\" fill=\"" + kind.colour +
             '"' + (kind.light ? " stroke=\"" + kind.colour + "\" fill-opacity=\"0.45\"" : "") +
             data_attributes(group.keys[s], has_value ? value : std::nullopt, hover) + "><title>" +
             html_escape(hover) + "</title></rect>\n";
      const std::string label = has_value ? display_number(*value) : "none";
      svg += "<text class=\"bar-label\" transform=\"translate(" + px(x + bar / 2 + 4) + ' ' +
             px(y - 4) + ") rotate(-90)\">" + html_escape(label) + "</text>\n";
    }
    svg += text_element(x0 + bar * count(series) / 2, top + plot_height + 18, group.label,
                        " class=\"tick\" text-anchor=\"middle\"");
  }
  svg += "<line class=\"axis\" x1=\"" + px(left) + "\" x2=\"" + px(left + plot_width) + "\" y1=\"" +
         px(top + plot_height) + "\" y2=\"" + px(top + plot_height) + "\"/>\n";
  for (std::size_t s = 0; s < series; ++s) {
    const BarSeries& kind = chart.series[s];
    const double y = legend_y + 22.0 * count(s);
    svg += "<rect class=\"legend-swatch\" x=\"" + px(left) + "\" y=\"" + px(y - 11) +
           "\" width=\"14\" height=\"14\" fill=\"" + kind.colour + '"' +
           (kind.light ? " fill-opacity=\"0.45\"" : "") + "/>\n";
    svg += text_element(left + 20, y, kind.name, " class=\"legend\"");
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace graspmap
