# The interactive viewer page (graspmap view): one self-contained HTML file with three.js inlined;
# and the plot pages (bench --plot, capmap export --plot): inline SVG, no script library.
# Internal like io (it builds on io's grasp records and nlohmann/json), linked by the CLI and the
# tests. three.js is Debian's libjs-three (r111: three.min.js and the non-module OrbitControls.js),
# embedded into the library at configure time so the built and the installed command write pages
# without finding any file at run time. Without it the command says so instead of writing a
# page that cannot render.
set(GRASPMAP_THREE_JS_DIR "/usr/share/javascript/three" CACHE PATH
    "three.js r111 folder (Debian libjs-three): build/three.min.js, examples/js/controls/OrbitControls.js")
set(GRASPMAP_THREE_JS_REVISION 111)
set(three_js_core "${GRASPMAP_THREE_JS_DIR}/build/three.min.js")
set(three_js_orbit "${GRASPMAP_THREE_JS_DIR}/examples/js/controls/OrbitControls.js")
set(GRASPMAP_HAVE_THREE_JS 0)
set(GRASPMAP_THREE_JS_CORE "")
set(GRASPMAP_THREE_JS_ORBIT "")
if(EXISTS "${three_js_core}" AND EXISTS "${three_js_orbit}")
  file(READ "${three_js_core}" GRASPMAP_THREE_JS_CORE)
  file(READ "${three_js_orbit}" GRASPMAP_THREE_JS_ORBIT)
  string(FIND "${GRASPMAP_THREE_JS_CORE}" "REVISION=\"${GRASPMAP_THREE_JS_REVISION}\"" revision_at)
  if(revision_at EQUAL -1)
    message(FATAL_ERROR "${three_js_core} is not three.js r${GRASPMAP_THREE_JS_REVISION} "
                        "(the viewer is written against that revision: Debian 12's libjs-three)")
  endif()
  # The sources go in as C++ raw strings: the delimiter must not occur in them.
  # ... and go into <script> blocks: nothing in them may close one.
  string(FIND "${GRASPMAP_THREE_JS_CORE}${GRASPMAP_THREE_JS_ORBIT}" ")GRASPMAPJS\"" clash)
  string(FIND "${GRASPMAP_THREE_JS_CORE}${GRASPMAP_THREE_JS_ORBIT}" "</script" closes)
  if(NOT clash EQUAL -1 OR NOT closes EQUAL -1)
    message(FATAL_ERROR "three.js holds the raw-string delimiter )GRASPMAPJS\" or </script")
  endif()
  set(GRASPMAP_HAVE_THREE_JS 1)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${three_js_core}" "${three_js_orbit}")
else()
  message(WARNING "three.js r${GRASPMAP_THREE_JS_REVISION} not found in ${GRASPMAP_THREE_JS_DIR} "
                  "(Debian: apt-get install libjs-three, or ./graspmap.sh deps; elsewhere "
                  "-DGRASPMAP_THREE_JS_DIR=...): `graspmap view` will refuse to write pages.")
endif()
configure_file(three_js.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/three_js.cpp @ONLY)

# The page's own files, embedded the same way (a change to them reconfigures).
foreach(part BODY:viewer_body.html CSS:viewer.css JS:viewer.js)
  string(REPLACE ":" ";" part "${part}")
  list(GET part 0 name)
  list(GET part 1 file)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${file} GRASPMAP_VIEWER_${name})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  string(FIND "${GRASPMAP_VIEWER_${name}}" ")GRASPMAPJS\"" clash)
  string(FIND "${GRASPMAP_VIEWER_${name}}" "</script" closes)
  if(NOT clash EQUAL -1 OR NOT closes EQUAL -1)
    message(FATAL_ERROR "${file} holds )GRASPMAPJS\" or </script")
  endif()
endforeach()
configure_file(viewer_app.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_app.cpp @ONLY)

add_library(graspmap_viewer STATIC viewer_page.cpp viewer_content.cpp base64.cpp html_text.cpp
                                   svg_plot.cpp plot_page.cpp bench_plots.cpp reachability_slice.cpp
                                   ${CMAKE_CURRENT_BINARY_DIR}/three_js.cpp
                                   ${CMAKE_CURRENT_BINARY_DIR}/viewer_app.cpp)
target_include_directories(graspmap_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspmap_viewer PUBLIC graspmap_io graspmap::grasp_map graspmap::hand
                                             graspmap::capability nlohmann_json::nlohmann_json)
target_compile_options(graspmap_viewer PRIVATE ${GRASPMAP_WARNINGS})
set_target_properties(graspmap_viewer PROPERTIES POSITION_INDEPENDENT_CODE ON)
