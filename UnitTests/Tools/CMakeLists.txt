# disc-tools-tests: the command-line tools: disc-register run as a child process, and the
# tools' shared option parsing.
if(NOT DISC_WITH_ITK)
  return()
endif()
find_package(jsoncpp REQUIRED)
add_executable(disc-tools-tests CommandLineTests.cpp NumberOptionTests.cpp ParameterOptionsTests.cpp)
target_link_libraries(disc-tools-tests PRIVATE disc_itk disc_cli disc_test_support jsoncpp_lib GTest::gtest_main)
target_compile_definitions(disc-tools-tests PRIVATE DISC_REGISTER_PATH="$<TARGET_FILE:disc-register>")
add_dependencies(disc-tools-tests disc-register)
gtest_discover_tests(disc-tools-tests DISCOVERY_TIMEOUT 60)
