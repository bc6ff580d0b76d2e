# Client library, fa-bridge core and adapters: unit tests (clients_tests), and integration tests against the real
# fa-server, fa-bridge and (when built with ROS) a real rosmaster (clients_e2e_tests, clients_ros_tests).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

fa_test_folder(clients_tests . followahead_bridge PkgConfig::HTTPLIB yaml-cpp)

fa_test_folder(clients_e2e_tests e2e followahead_bridge followahead_io PkgConfig::HTTPLIB)
if(TARGET clients_e2e_tests)
  target_sources(clients_e2e_tests PRIVATE test_weights.cpp)
  add_dependencies(clients_e2e_tests fa-bridge fa-server)
endif()

if(TARGET followahead_bridge_ros)
  fa_test_folder(clients_ros_tests ros followahead_bridge followahead_io PkgConfig::ROS)
  if(TARGET clients_ros_tests)
    target_sources(clients_ros_tests PRIVATE test_weights.cpp ros/map_spot.cpp ros/ros_rig.cpp)
    # ROS 1's message headers do not compile as C++20 (std::allocator<void>::rebind); the driver is C++17.
    file(GLOB ros_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ros/*_test.cpp)
    set_source_files_properties(${ros_sources} ros/ros_rig.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
    add_dependencies(clients_ros_tests fa-bridge fa-server)
  endif()
endif()

# The ROS 2 mode against a ROS 2 robot played by a DDS peer: one executable per peer vendor, the same tests
# (ros2/bridge_ros2_test.cpp). Fast DDS (ROS 2's default middleware) with types fastddsgen generates from the
# same IDL as the bridge's; Cyclone with the bridge's own idlc types. Each test process makes its own
# loopback-only network namespace (root), so ctest can run them in parallel.
if(TARGET followahead_bridge_ros2)
  set(ros2_sources ros2/bridge_ros2_test.cpp ros2/ros2_rig.cpp test_weights.cpp)
  function(fa_ros2_peer_tests name prefix)
    add_executable(${name} ${ros2_sources} ${ARGN})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/ros2)
    # Not gtest_main: ros2_rig.cpp's main() makes the network namespace before any test runs.
    target_link_libraries(${name} PRIVATE followahead_client followahead_io PkgConfig::HTTPLIB GTest::gtest)
    target_compile_definitions(${name} PRIVATE FA_DATA_DIR="${FA_DATA_DIR}" FA_SOURCE_DIR="${FA_SOURCE_DIR}"
                                               FA_BINARY_DIR="${CMAKE_BINARY_DIR}")
    add_dependencies(${name} fa-bridge fa-server)
    gtest_discover_tests(${name} TEST_PREFIX "${prefix}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
  endfunction()

  fa_ros2_peer_tests(clients_ros2_cyclone_tests Ros2Cyclone ros2/peer_cyclone.cpp)
  target_link_libraries(clients_ros2_cyclone_tests PRIVATE followahead_ros2_msgs)

  find_package(fastcdr QUIET)
  find_package(fastrtps QUIET)
  find_program(FA_FASTDDSGEN fastddsgen)
  if(fastrtps_FOUND AND fastcdr_FOUND AND FA_FASTDDSGEN)
    set(gen ${CMAKE_CURRENT_BINARY_DIR}/ros2_fastdds_msgs)
    file(MAKE_DIRECTORY ${gen})
    set(idl_files "")
    set(gen_sources "")
    foreach(m ${FA_ROS2_MSGS})
      list(APPEND idl_files ${FA_ROS2_IDL_DIR}/${m}.idl)
      list(APPEND gen_sources ${gen}/${m}.cxx ${gen}/${m}PubSubTypes.cxx)
    endforeach()
    # No -typeobject: Cyclone 0.10 rejects Fast DDS's type objects, and ROS 2 nodes send none.
    add_custom_command(OUTPUT ${gen_sources}
                       COMMAND ${FA_FASTDDSGEN} -replace -cs -d ${gen} -I ${FA_ROS2_IDL_DIR} ${idl_files}
                       DEPENDS ${idl_files}
                       COMMENT "fastddsgen: the ROS 2 message IDL for the Fast DDS peer"
                       VERBATIM)
    # Generated code: not ours to warn about.
    set_source_files_properties(${gen_sources} PROPERTIES COMPILE_OPTIONS "-w")
    fa_ros2_peer_tests(clients_ros2_fastdds_tests Ros2FastDds ros2/peer_fastdds.cpp ros2/wire_format_test.cpp
                       ${gen_sources})
    target_include_directories(clients_ros2_fastdds_tests SYSTEM PRIVATE ${gen})
    target_link_libraries(clients_ros2_fastdds_tests PRIVATE fastrtps fastcdr)
  elseif(FA_ROS2 STREQUAL "ON")
    message(WARNING "FA_ROS2=ON but no Fast DDS (libfastrtps-dev, fastddsgen): the ROS 2 tests run with the Cyclone "
                    "peer only (scripts/install-deps.sh all installs both)")
  else()
    message(STATUS "tests: Fast DDS or fastddsgen not found, no Fast DDS peer for the ROS 2 tests")
  endif()
endif()
