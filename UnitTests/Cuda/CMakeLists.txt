# CPU against CUDA on the same small cases; every GPU test skips itself without a device, so
# the suite builds and runs in CI (no GPU there).
if(NOT DISC_WITH_CUDA)
  return()
endif()
add_executable(disc-cuda-tests
  CpuVsCudaTests.cpp
  CudaTestPair.cpp
  FillBitsTests.cpp
)
target_link_libraries(disc-cuda-tests PRIVATE disc_backends disc_cuda disc_core GTest::gtest_main)
target_compile_options(disc-cuda-tests PRIVATE -Wall -Wextra)
gtest_discover_tests(disc-cuda-tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
