find_package(GTest REQUIRED)
include(GoogleTest)

# Each test folder is one executable made of every *_test.cpp in it, so adding a test needs no CMake edit.
function(fa_test_folder name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE FA_DATA_DIR="${FA_DATA_DIR}"
                                             FA_SOURCE_DIR="${FA_SOURCE_DIR}" FA_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "FA_BINARY_DIR=${CMAKE_BINARY_DIR}")
endfunction()

fa_test_folder(planner_tests planner followahead_planner followahead_io)

foreach(dir train server viewer clients examples docker bench fuzz faults load soak)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
