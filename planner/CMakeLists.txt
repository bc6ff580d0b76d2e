# The pure planning library: search and world code, Eigen + OpenCV (core, imgproc) + OctoMap only.
file(GLOB planner_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(followahead_planner ${planner_sources})
target_include_directories(followahead_planner PUBLIC include)
target_link_libraries(followahead_planner PUBLIC Eigen3::Eigen OpenCV::core OpenCV::imgproc followahead_octomap)

# File formats: map_server YAML + images, OctoMap files, the weights JSON. Nothing in src/ includes these.
file(GLOB io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/src/*.cpp)
add_library(followahead_io ${io_sources})
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # sha256Hex: libcrypto's EVP
target_include_directories(followahead_io PUBLIC io/include)
target_link_libraries(followahead_io PUBLIC followahead_planner OpenCV::imgcodecs PRIVATE yaml-cpp
                                            nlohmann_json::nlohmann_json OpenSSL::Crypto)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/train/CMakeLists.txt)
  add_subdirectory(train)
endif()
