#pragma once

// The page's own markup, style and script (viewer_body.html, viewer.css, viewer.js in this
// folder), embedded at configure time (viewer_app.cpp.in) so they are edited as files.

#include <string_view>

namespace graspmap::viewer_detail {

std::string_view viewer_body();
std::string_view viewer_css();
std::string_view viewer_js();

}  // namespace graspmap::viewer_detail
