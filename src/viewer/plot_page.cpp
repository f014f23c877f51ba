#include "plot_page.hpp"

#include <chrono>
#include <ctime>

#include "graspmap/core/atomic_file.hpp"
#include "html_text.hpp"
#include "svg_plot.hpp"

namespace graspmap {

namespace {

constexpr const char* kStyle =
    R"(body{font:14px/1.4 system-ui,sans-serif;margin:24px;color:#222;background:#fff}
h1{font-size:20px;margin:0 0 8px}p.description{max-width:60em}
dl.facts{display:grid;grid-template-columns:max-content auto;gap:2px 12px;margin:12px 0}
dl.facts dt{font-weight:600}dl.facts dd{margin:0}
#hover{position:sticky;top:0;background:#fffbe6;border:1px solid #e6d999;padding:4px 8px;
min-height:1.4em;margin:8px 0;max-width:60em}
svg.plot{display:block;margin:12px 0;overflow:visible}svg .title{font-weight:600;font-size:15px}
svg .tick,svg .bar-label,svg .legend,svg .legend-min,svg .legend-max{font-size:12px}
svg .cell-label{font-size:11px;pointer-events:none}svg .axis-label{font-size:13px}
svg .grid{stroke:#e4e4e4}svg .axis{stroke:#444}svg [data-hover]:hover{stroke:#000;stroke-width:2}
footer{margin-top:16px;color:#555;font-size:12px}code{background:#f3f3f3;padding:1px 4px}
)";

// Shows an element's data-hover under the cursor in #hover.
constexpr const char* kScript = R"(
(function () {
  var hover = document.getElementById('hover');
  document.addEventListener('mouseover', function (event) {
    var target = event.target.closest('[data-hover]');
    hover.textContent = target ? target.getAttribute('data-hover') : '\u00a0';
  });
  window.graspmapPlot = {ready: true, figures: document.querySelectorAll('svg.plot').length};
})();
)";

}  // namespace

PlotProvenance PlotProvenance::now(std::string command) {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&t, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &utc);
  return {std::move(command), text};
}

std::string plot_page_html(const PlotPage& page, const PlotProvenance& provenance) {
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
  html += html_escape(page.title);
  html += "</title>\n<style>\n";
  html += kStyle;
  html += "</style>\n</head>\n<body>\n<h1>" + html_escape(page.title) + "</h1>\n";
  html += "<p class=\"description\">" + html_escape(page.description) + "</p>\n";
  if (!page.facts.empty()) {
    html += "<dl class=\"facts\">\n";
    for (const auto& [name, value] : page.facts)
      html += "<dt>" + html_escape(name) + "</dt><dd>" + html_escape(value) + "</dd>\n";
    html += "</dl>\n";
  }
  html += "<div id=\"hover\">Point at a bar or a cell for its value.</div>\n";
  html += plot_page_defs();
  for (const std::string& figure : page.figures) html += figure;
  html += "<footer>Made by <code id=\"command\">" + html_escape(provenance.command) +
          "</code> on <span id=\"date\">" + html_escape(provenance.date) +
          "</span> (graspmap).</footer>\n";
  html += "<script>";
  html += kScript;
  html += "</script>\n</body>\n</html>\n";
  return html;
}

void write_plot_page(const std::filesystem::path& path, const PlotPage& page,
                     const PlotProvenance& provenance) {
  write_text_atomically(path, plot_page_html(page, provenance));
}

}  // namespace graspmap
