add_executable(disc-engine-tests
  PointwiseMathTests.cpp
  SeparableTests.cpp
  IntensityCorrectionTests.cpp
  PyramidAndGeometryTests.cpp
  StoppingRuleTests.cpp
  FieldOfViewTests.cpp
  RegistrationTests.cpp
  CpuFallbackTests.cpp
  RunContextTests.cpp
  ImageSimilarityTests.cpp
  InPlaneBlocksTests.cpp
  IndexBoxTests.cpp
  ImageStatisticsTests.cpp
  BitVolumeTests.cpp
  SyntheticPair.cpp
)
target_include_directories(disc-engine-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(disc-engine-tests PRIVATE disc_core GTest::gtest_main)
gtest_discover_tests(disc-engine-tests DISCOVERY_TIMEOUT 60)
