# The debug viewer: plan_render unit tests, the PNG routes against the real fa-server, and the page in a real
# headless Chromium (see README.md).
file(GLOB viewer_unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plan_render_test.cpp)
add_executable(viewer_render_tests ${viewer_unit_sources})
target_link_libraries(viewer_render_tests PRIVATE followahead_io GTest::gtest_main)
target_compile_definitions(viewer_render_tests PRIVATE FA_SOURCE_DIR="${FA_SOURCE_DIR}"
                                                       FA_BINARY_DIR="${CMAKE_BINARY_DIR}")
gtest_discover_tests(viewer_render_tests DISCOVERY_TIMEOUT 60)
