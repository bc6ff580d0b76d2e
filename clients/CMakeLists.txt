# The C++ client library of fa-server (followahead_client) and the robot bridge fa-bridge with its adapters.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(CLI11 REQUIRED)

# The API's types and their one JSON codec (cpp/include/followahead/api/): fa-server links it too.
add_library(followahead_api cpp/src/api/codec.cpp)
target_include_directories(followahead_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp/include)
target_link_libraries(followahead_api PUBLIC nlohmann_json::nlohmann_json)

add_library(followahead_client cpp/src/client.cpp cpp/src/json.cpp)
target_link_libraries(followahead_client PUBLIC followahead_api PRIVATE PkgConfig::HTTPLIB Threads::Threads)

# The bridge's logic and its NDJSON/UDP adapters, free of ROS so the unit tests need none.
add_library(followahead_bridge bridge/src/bridge_core.cpp bridge/src/map_sync.cpp bridge/src/markers.cpp
                              bridge/src/messages.cpp bridge/src/ros2_names.cpp bridge/src/ros2_params.cpp
                              bridge/src/settings.cpp bridge/src/stream_adapters.cpp bridge/src/tf_buffer.cpp
                              bridge/src/tf_inputs.cpp)
target_include_directories(followahead_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bridge/include)
target_link_libraries(followahead_bridge PUBLIC followahead_client Eigen3::Eigen PRIVATE yaml-cpp)

add_executable(fa-bridge bridge/src/main.cpp)
target_link_libraries(fa-bridge PRIVATE followahead_bridge CLI11::CLI11)
install(TARGETS fa-bridge RUNTIME DESTINATION bin)

set(FA_BRIDGE_ROS OFF PARENT_SCOPE)
if(NOT FA_ROS STREQUAL "OFF")
  # tf2_ros / tf2_geometry_msgs: the robot pose is the transform map -> base_link, person poses are
  # transformed from their sensor's frame (Debian: libtf2-ros-dev, libtf2-geometry-msgs-dev).
  set(FA_ROS_MODULES roscpp std_msgs geometry_msgs nav_msgs visualization_msgs actionlib_msgs tf2_ros
                     tf2_geometry_msgs)
  if(FA_ROS STREQUAL "ON")
    pkg_check_modules(ROS REQUIRED IMPORTED_TARGET GLOBAL ${FA_ROS_MODULES})
  else()
    pkg_check_modules(ROS IMPORTED_TARGET GLOBAL ${FA_ROS_MODULES})
  endif()
  if(ROS_FOUND)
    add_library(followahead_bridge_ros bridge/src/ros_adapter.cpp)
    target_link_libraries(followahead_bridge_ros PUBLIC followahead_bridge PkgConfig::ROS)
    # ROS 1's message headers do not compile as C++20 (std::allocator<void>::rebind is gone), so this one
    # translation unit is C++17; the bridge and client headers it includes are kept C++17-clean for it.
    set_target_properties(followahead_bridge_ros PROPERTIES CXX_STANDARD 17)
    target_link_libraries(fa-bridge PRIVATE followahead_bridge_ros)
    target_compile_definitions(fa-bridge PRIVATE FA_BRIDGE_HAVE_ROS=1)
    set(FA_BRIDGE_ROS ON PARENT_SCOPE)

    # A ROS package folder in the build tree (what catkin's devel space would be): with
    # ROS_PACKAGE_PATH=<build>/ros, roslaunch and rosrun find fa_bridge, its launch, parameter and rviz files,
    # the node and the bag tool.
    set(pkg ${CMAKE_BINARY_DIR}/ros/fa_bridge)
    file(MAKE_DIRECTORY ${pkg}/bin)
    foreach(item package.xml launch config rviz)
      file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/bridge/ros/${item} ${pkg}/${item} SYMBOLIC)
    endforeach()
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/bridge/tools/fa-bag-to-ndjson ${pkg}/bin/fa-bag-to-ndjson SYMBOLIC)
    add_custom_command(TARGET fa-bridge POST_BUILD
                       COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:fa-bridge> ${pkg}/bin/fa-bridge)
    # Installed like a Debian ROS package: <prefix>/share/fa_bridge (found by rospack under /usr, or with
    # ROS_PACKAGE_PATH=<prefix>/share), the node linked into it.
    install(PROGRAMS bridge/tools/fa-bag-to-ndjson DESTINATION bin)
    install(FILES bridge/ros/package.xml DESTINATION share/fa_bridge)
    install(DIRECTORY bridge/ros/launch bridge/ros/config bridge/ros/rviz DESTINATION share/fa_bridge)
    install(CODE "file(MAKE_DIRECTORY \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/share/fa_bridge/bin)
                  file(CREATE_LINK ../../../bin/fa-bridge \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/share/fa_bridge/bin/fa-bridge SYMBOLIC)
                  file(CREATE_LINK ../../../bin/fa-bag-to-ndjson \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/share/fa_bridge/bin/fa-bag-to-ndjson SYMBOLIC)")
    message(STATUS "fa-bridge: ROS 1 adapter enabled (roscpp ${ROS_roscpp_VERSION})")
  else()
    message(STATUS "fa-bridge: roscpp or tf2 not found, building without the ROS 1 adapter")
  endif()
endif()

# The ROS 2 mode (--adapter ros2): Cyclone DDS's C API and the types idlc generates from bridge/idl/*.idl, the
# ROS 2 messages as DDS sees them. Generated at build time into <build>/clients/ros2_msgs (never committed).
set(FA_BRIDGE_ROS2 OFF PARENT_SCOPE)
if(NOT FA_ROS2 STREQUAL "OFF")
  if(FA_ROS2 STREQUAL "ON")
    find_package(CycloneDDS 0.10 REQUIRED)
    find_program(FA_IDLC idlc REQUIRED)
  else()
    find_package(CycloneDDS 0.10 QUIET)
    find_program(FA_IDLC idlc)
  endif()
  if(CycloneDDS_FOUND AND FA_IDLC)
    enable_language(C)
    set(FA_ROS2_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/bridge/idl)
    set(FA_ROS2_IDL_DIR ${FA_ROS2_IDL_DIR} PARENT_SCOPE)
    set(FA_ROS2_MSGS builtin_interfaces std_msgs geometry_msgs sensor_msgs nav_msgs tf2_msgs visualization_msgs
                     rosgraph_msgs)
    set(FA_ROS2_MSGS ${FA_ROS2_MSGS} PARENT_SCOPE)
    set(gen ${CMAKE_CURRENT_BINARY_DIR}/ros2_msgs)
    file(MAKE_DIRECTORY ${gen})
    set(idl_files "")
    foreach(m ${FA_ROS2_MSGS})
      list(APPEND idl_files ${FA_ROS2_IDL_DIR}/${m}.idl)
    endforeach()
    set(gen_sources "")
    foreach(m ${FA_ROS2_MSGS})
      # -t: no XTypes type information, as rmw_cyclonedds sends none (ROS 2 peers compare type names only).
      add_custom_command(OUTPUT ${gen}/${m}.c ${gen}/${m}.h
                         COMMAND ${FA_IDLC} -t -I ${FA_ROS2_IDL_DIR} -o ${gen} ${FA_ROS2_IDL_DIR}/${m}.idl
                         DEPENDS ${idl_files}
                         COMMENT "idlc ${m}.idl"
                         VERBATIM)
      list(APPEND gen_sources ${gen}/${m}.c)
    endforeach()
    add_library(followahead_ros2_msgs STATIC ${gen_sources})
    target_include_directories(followahead_ros2_msgs SYSTEM PUBLIC ${gen})
    target_link_libraries(followahead_ros2_msgs PUBLIC CycloneDDS::ddsc)

    add_library(followahead_bridge_ros2 bridge/src/ros2_adapter.cpp)
    target_link_libraries(followahead_bridge_ros2 PUBLIC followahead_bridge followahead_ros2_msgs)
    target_link_libraries(fa-bridge PRIVATE followahead_bridge_ros2)
    target_compile_definitions(fa-bridge PRIVATE FA_BRIDGE_HAVE_ROS2=1)
    set(FA_BRIDGE_ROS2 ON PARENT_SCOPE)
    install(FILES bridge/ros2/fa_bridge.yaml DESTINATION share/fa_bridge/ros2)
    message(STATUS "fa-bridge: ROS 2 mode enabled (Cyclone DDS ${CycloneDDS_VERSION})")
  else()
    message(STATUS "fa-bridge: Cyclone DDS or idlc not found, building without the ROS 2 mode")
  endif()
endif()
