# viewer_test.mjs: Debian's chromium driven by puppeteer-core (pinned in package-lock.json,
# installed by `./graspmap.sh deps` with npm ci). Skipped (exit 77) only where Chromium,
# node or puppeteer-core is missing and CI is not set; in CI that is a failure.
find_program(GRASPMAP_NODE node)
if(GRASPMAP_NODE)
  add_test(NAME viewer_browser
           COMMAND ${GRASPMAP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.mjs
                   $<TARGET_FILE:graspmap_cli> ${CMAKE_CURRENT_BINARY_DIR}/work)
else()
  add_test(NAME viewer_browser
           COMMAND sh -c "echo 'browser test: node not found'; [ -z \"$CI\" ] || exit 1; exit 77")
endif()
set_tests_properties(viewer_browser PROPERTIES LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 300)
