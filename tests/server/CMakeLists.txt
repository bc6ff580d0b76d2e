# Integration tests of fa-server: the real binary on a loopback port, real HTTP, answers checked against schemas/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
fa_test_folder(server_tests . followahead_server followahead_io PkgConfig::HTTPLIB)
if(TARGET server_tests)
  add_dependencies(server_tests fa-server)
  target_compile_options(server_tests PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endif()
