# train_tests: every tests/train/*_test.cpp, run against the real trainer library and the real fa-train binary.
fa_test_folder(train_tests . followahead_train)
if(TARGET train_tests)
  add_dependencies(train_tests fa-train)
endif()
