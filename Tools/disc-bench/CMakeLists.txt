# disc-bench: a benchmark tool (not a test) for the CUDA back end against the CPU path and,
# when ITK is there, ITK's symmetric-forces demons. Needs CUDA and the test bed's generator.
if(NOT DISC_WITH_CUDA OR NOT TARGET disc_testbed)
  return()
endif()
find_package(CUDAToolkit REQUIRED)
add_executable(disc-bench
  main.cpp
  BenchCase.cpp
  BenchRuns.cpp
  KernelBandwidth.cpp
  OutsideLevels.cpp
)
target_link_libraries(disc-bench PRIVATE disc_backends disc_core disc_testbed disc_cli CUDA::cudart)
target_compile_options(disc-bench PRIVATE -Wall -Wextra)

if(DISC_WITH_ITK)
  find_package(ITK REQUIRED)
  include(${ITK_USE_FILE})
  target_sources(disc-bench PRIVATE ItkDemons.cpp)
  target_compile_definitions(disc-bench PRIVATE DISC_BENCH_WITH_ITK=1)
  target_link_libraries(disc-bench PRIVATE ${ITK_LIBRARIES})
endif()
