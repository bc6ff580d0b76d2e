# The debug viewer (see README.md): plan_render unit tests, its routes against the real fa-server, and the page
# in a real headless Chromium driven by playwright-core.
add_executable(viewer_render_tests plan_render_test.cpp)
target_link_libraries(viewer_render_tests PRIVATE followahead_io GTest::gtest_main)
target_compile_definitions(viewer_render_tests PRIVATE FA_SOURCE_DIR="${FA_SOURCE_DIR}"
                                                       FA_BINARY_DIR="${CMAKE_BINARY_DIR}")
gtest_discover_tests(viewer_render_tests TEST_PREFIX "viewer." DISCOVERY_TIMEOUT 60)

if(NOT TARGET fa-server)
  return()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(VIEWER_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_executable(viewer_route_tests render_route_test.cpp)
target_link_libraries(viewer_route_tests PRIVATE followahead_io PkgConfig::VIEWER_HTTPLIB nlohmann_json::nlohmann_json
                                                 GTest::gtest_main)
target_compile_definitions(viewer_route_tests PRIVATE FA_SOURCE_DIR="${FA_SOURCE_DIR}"
                                                      FA_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(viewer_route_tests fa-server)
gtest_discover_tests(viewer_route_tests TEST_PREFIX "viewer." DISCOVERY_TIMEOUT 60)

# The browser test: needs node, npm (for `npm ci` on first run) and Chromium; skipped when any is missing.
find_program(FA_NODE node)
find_program(FA_NPM npm)
find_program(FA_CHROMIUM NAMES chromium chromium-browser)
add_executable(viewer_test_weights make_test_weights.cpp)
target_link_libraries(viewer_test_weights PRIVATE followahead_io)
if(FA_NODE AND FA_NPM AND FA_CHROMIUM)
  set(viewer_weights ${CMAKE_CURRENT_BINARY_DIR}/browser-qnet.json)
  add_test(NAME viewer_weights COMMAND viewer_test_weights ${viewer_weights})
  set_tests_properties(viewer_weights PROPERTIES FIXTURES_SETUP viewer_weights)
  add_test(NAME viewer_browser
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_test.sh --server $<TARGET_FILE:fa-server>
                   --weights ${viewer_weights} --maps ${FA_SOURCE_DIR}/examples/maps
                   --out ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  set_tests_properties(viewer_browser PROPERTIES FIXTURES_REQUIRED viewer_weights TIMEOUT 240
                                                 ENVIRONMENT "FA_CHROMIUM=${FA_CHROMIUM}")
else()
  message(STATUS "viewer_browser test skipped: node, npm or chromium not found")
endif()
