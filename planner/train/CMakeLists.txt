# The Double DQN trainer: library followahead_train (dataset, MLP, Adam, training, evaluation, curve output)
# and the fa-train executable. CLI11 stays in main.cpp (it is slow to compile).
find_package(CLI11 REQUIRED)

add_library(followahead_train src/mlp.cpp src/simulation.cpp src/dataset.cpp src/trainer.cpp src/evaluate.cpp
                              src/progress.cpp src/curve_output.cpp src/run.cpp)
target_include_directories(followahead_train PUBLIC include)
target_link_libraries(followahead_train PUBLIC followahead_planner followahead_io Threads::Threads
                                        PRIVATE OpenCV::core OpenCV::imgproc OpenCV::imgcodecs)

add_executable(fa-train src/main.cpp)
target_link_libraries(fa-train PRIVATE followahead_train CLI11::CLI11)
