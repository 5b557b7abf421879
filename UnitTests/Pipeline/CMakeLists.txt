# disc-pipeline-tests: the use case (RegisterCase) on an analytic phantom, the CT's resolution match and the CBCT's shading.
if(NOT DISC_WITH_ITK)
  return()
endif()
add_executable(disc-pipeline-tests RegisterCaseTests.cpp PlausibilityTests.cpp ResolutionMatchTests.cpp
  ShadingFlatteningTests.cpp   CaseSimilarityTests.cpp SoftTissueMatchTests.cpp)
target_link_libraries(disc-pipeline-tests PRIVATE disc_pipeline disc_test_support GTest::gtest_main)
gtest_discover_tests(disc-pipeline-tests DISCOVERY_TIMEOUT 60)
