#pragma once

// three.js as embedded at configure time (src/viewer/CMakeLists.txt, three_js.cpp.in).

#include <string_view>

namespace graspmap::viewer_detail {

/// False when the build found no three.js (the viewer then refuses to write pages).
bool have_three_js();
/// "111".
std::string_view three_js_revision();
/// build/three.min.js (global THREE).
std::string_view three_js_core();
/// examples/js/controls/OrbitControls.js (THREE.OrbitControls).
std::string_view three_js_orbit_controls();

}  // namespace graspmap::viewer_detail
