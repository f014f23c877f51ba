#pragma once

// A plot page: one self-contained HTML file of inline SVG plots (svg_plot.hpp) with its title,
// an explanation, the facts behind the numbers and the command and date that made them; the
// value under the cursor is shown by a few lines of inline script. Nothing is loaded from
// anywhere: the page opens from disk, offline, and reads as text without a browser.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace graspmap {

/// Where the plotted numbers come from: the command line that made them and when (UTC).
struct PlotProvenance {
  std::string command;
  std::string date;
  /// `command` with the current time as "YYYY-MM-DD HH:MM:SS UTC".
  static PlotProvenance now(std::string command);
};

struct PlotPage {
  std::string title;
  std::string description;  ///< what is plotted and how to read it (plain text)
  /// Facts a reader needs beside the plots (e.g. "capability map" -> "arm.h5, 5 cm voxels").
  std::vector<std::pair<std::string, std::string>> facts;
  std::vector<std::string> figures;  ///< <svg> elements (heat_map_svg, bar_chart_svg)
};

/// The whole page (plot_page_defs once, then the figures).
std::string plot_page_html(const PlotPage& page, const PlotProvenance& provenance);

/// plot_page_html written atomically to `path` (FileError when it cannot be written).
void write_plot_page(const std::filesystem::path& path, const PlotPage& page,
                     const PlotProvenance& provenance);

}  // namespace graspmap
