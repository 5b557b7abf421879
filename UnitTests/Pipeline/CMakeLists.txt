# disc-pipeline-tests: the use case (RegisterCase) on an analytic phantom, the CT's resolution match, the CBCT's shading and the back end made in the background.
if(NOT DISC_WITH_ITK)
  return()
endif()
add_executable(disc-pipeline-tests RegisterCaseTests.cpp PlausibilityTests.cpp ResolutionMatchTests.cpp
  ShadingFlatteningTests.cpp CaseSimilarityTests.cpp SoftTissueMatchTests.cpp BackendInPreparationTests.cpp)
target_link_libraries(disc-pipeline-tests PRIVATE disc_pipeline disc_test_support GTest::gtest_main)
gtest_discover_tests(disc-pipeline-tests DISCOVERY_TIMEOUT 60)
