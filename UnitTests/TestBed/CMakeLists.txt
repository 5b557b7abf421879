add_executable(TestBedTests
  SyntheticCaseTests.cpp
  ConeBeamTests.cpp
  MetricsTests.cpp
  EvaluationTests.cpp
  DiagnosticsTests.cpp
)
target_link_libraries(TestBedTests PRIVATE disc_testbed GTest::gtest_main)
gtest_discover_tests(TestBedTests DISCOVERY_TIMEOUT 60)

if(TARGET disc_testbed_png)
  add_executable(TestBedPngTests PngTests.cpp)
  target_link_libraries(TestBedPngTests PRIVATE disc_testbed disc_testbed_png GTest::gtest_main)
  gtest_discover_tests(TestBedPngTests)
endif()

if(TARGET disc_testbed_dicom)
  add_executable(TestBedDicomTests CaseDicomTests.cpp)
  target_link_libraries(TestBedDicomTests PRIVATE disc_testbed_dicom GTest::gtest_main)
  gtest_discover_tests(TestBedDicomTests DISCOVERY_TIMEOUT 60)
endif()

# The accuracy floor of the whole pipeline on a small physics case (needs the ITK rigid stage).
if(TARGET disc_pipeline)
  add_executable(TestBedAccuracyTests AccuracyTests.cpp)
  target_link_libraries(TestBedAccuracyTests PRIVATE disc_testbed disc_pipeline GTest::gtest_main)
  gtest_discover_tests(TestBedAccuracyTests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()
