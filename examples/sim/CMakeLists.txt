# followahead_sim: scenarios, person paths, the unicycle robot, the closed loop, metrics, figures and the report.
# fa-sim: the command line around it (one run, a suite, the report, the synthetic maps).
find_package(CLI11 REQUIRED)

file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(followahead_sim ${sim_sources})
target_include_directories(followahead_sim PUBLIC include)
target_link_libraries(followahead_sim PUBLIC followahead_planner followahead_io OpenCV::core OpenCV::imgproc
                                             OpenCV::imgcodecs PRIVATE yaml-cpp nlohmann_json::nlohmann_json
                                             followahead_client Threads::Threads)
target_compile_definitions(followahead_sim PRIVATE FA_SOURCE_DIR="${FA_SOURCE_DIR}"
                                                   FA_DATA_DIR="${FA_DATA_DIR}")

add_executable(fa-sim main.cpp)
target_link_libraries(fa-sim PRIVATE followahead_sim CLI11::CLI11)
target_compile_definitions(fa-sim PRIVATE FA_SOURCE_DIR="${FA_SOURCE_DIR}")
