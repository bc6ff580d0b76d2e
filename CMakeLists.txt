cmake_minimum_required(VERSION 3.25)
project(followahead VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FA_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(FA_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FA_BUILD_TESTS "Build the tests" ON)
option(FA_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(FA_ROS "AUTO" CACHE STRING "Build the ROS 1 bridge node: AUTO (when roscpp is found), ON, OFF")

add_compile_options(-Wall -Wextra)
if(FA_WERROR)
  add_compile_options(-Werror)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
endif()
if(FA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)

# OpenCV from the three component packages (no CMake config ships with them); IMPORTED => -isystem.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(m core imgproc imgcodecs)
  find_library(OPENCV_${m}_LIB opencv_${m} REQUIRED)
  add_library(OpenCV::${m} UNKNOWN IMPORTED)
  set_target_properties(OpenCV::${m} PROPERTIES IMPORTED_LOCATION "${OPENCV_${m}_LIB}"
                                                INTERFACE_INCLUDE_DIRECTORIES "${OPENCV_INCLUDE_DIR}")
endforeach()

# octomap exports variables, not usage requirements: wrap them as one target.
add_library(followahead_octomap INTERFACE)
target_include_directories(followahead_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(followahead_octomap INTERFACE ${OCTOMAP_LIBRARIES})

set(FA_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(FA_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/examples/data" CACHE PATH "the data scenarios name as @data/ (pedestrian tracks)")

add_subdirectory(planner)
foreach(dir server clients examples)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(FA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
