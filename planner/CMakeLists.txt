# The pure planning library: search and world code, Eigen + OpenCV (core, imgproc) + OctoMap only.
add_library(followahead_planner
  src/pose.cpp
  src/reward.cpp
  src/human_predictor.cpp
  src/world.cpp
  src/occupancy_grid.cpp
  src/octomap_world.cpp
  src/qnet.cpp
  src/config.cpp
  src/search_tree.cpp
  src/mcts.cpp)
target_include_directories(followahead_planner PUBLIC include)
target_link_libraries(followahead_planner PUBLIC Eigen3::Eigen OpenCV::core OpenCV::imgproc followahead_octomap)

# File formats: map_server YAML + images, OctoMap files, the weights JSON. Nothing in src/ includes these.
add_library(followahead_io
  io/src/map_io.cpp
  io/src/octomap_io.cpp
  io/src/weights_io.cpp
  io/src/sha256.cpp)
target_include_directories(followahead_io PUBLIC io/include)
target_link_libraries(followahead_io PUBLIC followahead_planner OpenCV::imgcodecs PRIVATE yaml-cpp
                                            nlohmann_json::nlohmann_json)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/train/CMakeLists.txt)
  add_subdirectory(train)
endif()
