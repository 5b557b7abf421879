# disc_cuda: the CUDA back end (kernels for sm_90 and its PTX), on top of disc_core; the
# back-end choice (disc_backends) links it when DISC_WITH_CUDA.
find_package(CUDAToolkit REQUIRED)

add_library(disc_cuda STATIC
  CudaBackend.cpp
  CudaDevice.cpp
  DemonsForce.cu
  IntensityCorrection.cu
  IterationRecord.cu
  Pyramid.cu
  Reductions.cu
  Smoothing.cu
  StagedCopy.cpp
  Warp.cu
)
target_include_directories(disc_cuda PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(disc_cuda PUBLIC CUDA::cudart disc_core)
set_target_properties(disc_cuda PROPERTIES
  CUDA_ARCHITECTURES 90
  CUDA_SEPARABLE_COMPILATION OFF
  POSITION_INDEPENDENT_CODE ON)
target_compile_options(disc_cuda PRIVATE
  # No fused multiply-add contraction, as on the host: the shared formulas of PointwiseMath.h
  # then round the same way in both back ends.
  $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false -Xcompiler=-Wall>
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>)
