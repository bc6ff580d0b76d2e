# docker_tests: the container files (docker/Dockerfile, compose.yaml, k8s/*.yaml) parsed and checked against the
# real fa-server: its --help (the FA_* variables it reads) and its routes (the probe paths, fetched over HTTP from
# the binary started with the Deployment's environment). The image itself is tested by docker/test-container.sh.
if(NOT TARGET fa-server OR NOT TARGET fa-bridge)
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(docker_tests manifests_test.cpp)
target_link_libraries(docker_tests PRIVATE yaml-cpp PkgConfig::HTTPLIB GTest::gtest_main)
target_compile_definitions(docker_tests PRIVATE FA_SOURCE_DIR="${FA_SOURCE_DIR}"
                                                FA_SERVER_BIN="$<TARGET_FILE:fa-server>"
                                                FA_BRIDGE_BIN="$<TARGET_FILE:fa-bridge>")
add_dependencies(docker_tests fa-server fa-bridge)
gtest_discover_tests(docker_tests DISCOVERY_TIMEOUT 60)
