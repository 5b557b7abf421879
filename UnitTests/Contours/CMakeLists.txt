# disc-contours-tests: rasterising, warping and re-extracting structures (ITK).
if(NOT TARGET disc_contours)
  return()
endif()
add_executable(disc-contours-tests ContourTests.cpp PropagationTests.cpp)
target_link_libraries(disc-contours-tests PRIVATE disc_contours GTest::gtest_main)
gtest_discover_tests(disc-contours-tests DISCOVERY_TIMEOUT 60)
