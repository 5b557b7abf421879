# Unit tests of the review station's pixel maths, volumes, views and decisions (no Orthanc), and
# disc-review-timing, which measures a slice change on a CBCT-sized case (run by hand).
if(NOT TARGET disc_review)
  return()
endif()

add_executable(disc-review-tests SliceRenderingTests.cpp ReviewVolumesTests.cpp ReviewDecisionTests.cpp
  ReviewCacheTests.cpp)
target_link_libraries(disc-review-tests PRIVATE disc_review disc_test_support GTest::gtest_main)
gtest_discover_tests(disc-review-tests DISCOVERY_TIMEOUT 60)

if(TARGET disc_testbed_png)
  add_executable(disc-review-timing ReviewTiming.cpp)
  target_link_libraries(disc-review-timing PRIVATE disc_review disc_testbed_png)
endif()
