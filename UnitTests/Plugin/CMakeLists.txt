# Unit tests of the plugin's pure sources (no Orthanc server; the HTTP side is covered by
# UnitTests/Integration against a real Orthanc).
if(NOT TARGET disc_plugin_core)
  return()
endif()

add_executable(disc-plugin-tests
  FakeStore.cpp
  FakeResultStore.cpp
  RegistrationKeyTests.cpp
  StartupRecoveryTests.cpp
  ConfigurationTests.cpp
  SeriesClassifierTests.cpp
  RegistrationRequestTests.cpp
  ResultRegistryTests.cpp
  ClaimTests.cpp
  AutoTriggerTests.cpp
  JobOutcomeTests.cpp
  SynchronousWaitsTests.cpp
  ForwardFollowerTests.cpp
  RequestFuzzTests.cpp
)
target_include_directories(disc-plugin-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(disc-plugin-tests PRIVATE disc_plugin_core disc_synthetic_study disc_test_support GTest::gtest_main)
gtest_discover_tests(disc-plugin-tests DISCOVERY_TIMEOUT 60)
target_compile_definitions(disc-plugin-tests PRIVATE DISC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
