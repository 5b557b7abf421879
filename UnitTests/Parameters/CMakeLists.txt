# disc-parameters-tests: the parameter table (validation, the README's table) and its JSON form.
if(NOT TARGET disc_json)
  return()
endif()
add_executable(disc-parameters-tests ParamTableTests.cpp ParamsJsonTests.cpp CaseMetricsJsonTests.cpp)
target_link_libraries(disc-parameters-tests PRIVATE disc_json disc_test_support GTest::gtest_main)
target_compile_definitions(disc-parameters-tests PRIVATE DISC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(disc-parameters-tests DISCOVERY_TIMEOUT 60)
