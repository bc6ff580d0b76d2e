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
