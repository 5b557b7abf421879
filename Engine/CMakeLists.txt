# disc_core: the numeric engine, C++17 standard library only (builds on the GPU machine).
add_library(disc_core STATIC
  Geometry.cpp
  RigidTransform.cpp
  IndexBox.cpp
  InPlaneBlocks.cpp
  ImageStatistics.cpp
  MaskErosion.cpp
  Excerpt.cpp
  Params.cpp
  ParamTable.cpp
  RunContext.cpp
  Pyramid.cpp
  GaussianKernel.cpp
  FieldOfView.cpp
  JacobianDeterminant.cpp
  ImageSimilarity.cpp
  StoppingRule.cpp
  Registration.cpp
  CpuFallback.cpp
  backends/IBackend.cpp
  backends/cpu/CpuBackend.cpp
  backends/cpu/CpuIntensityCorrection.cpp
  backends/cpu/CpuDemons.cpp
  backends/cpu/CpuPyramid.cpp
  backends/cpu/CpuSeparable.cpp
  backends/cpu/BitVolume.cpp
)
target_include_directories(disc_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(OpenMP)
target_link_libraries(disc_core PUBLIC Threads::Threads)
if(OpenMP_CXX_FOUND)
  target_link_libraries(disc_core PUBLIC OpenMP::OpenMP_CXX)
endif()
target_compile_options(disc_core PRIVATE -Wall -Wextra)

# disc_backends: the choice between the CPU back end and the CUDA twin, so that disc_core
# never depends on CUDA and disc_cuda depends on disc_core only.
add_library(disc_backends STATIC backends/BackendFactory.cpp)
target_link_libraries(disc_backends PUBLIC disc_core)
target_compile_options(disc_backends PRIVATE -Wall -Wextra)
if(DISC_WITH_CUDA)
  add_subdirectory(backends/cuda)
  target_compile_definitions(disc_backends PRIVATE DISC_HAS_CUDA=1)
  target_link_libraries(disc_backends PRIVATE disc_cuda)
endif()

if(DISC_WITH_ITK)
  add_subdirectory(itk)
  add_subdirectory(contours)
  add_subdirectory(json)
  add_subdirectory(pipeline)
endif()
