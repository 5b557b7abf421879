# disc_testbed: synthetic cases with known truth, the CBCT simulators and the std-only metrics.
# C++17 standard library + disc_core only, so it builds on the GPU machine.
add_library(disc_testbed STATIC
  Phantom.cpp
  TruthMapping.cpp
  AnalyticCbct.cpp
  ConeBeamGeometry.cpp
  Fft.cpp
  ForwardProjector.cpp
  Fdk.cpp
  PhysicsCbct.cpp
  SyntheticCase.cpp
  Resample.cpp
  FieldMetrics.cpp
  OverlapMetrics.cpp
  ImageMetrics.cpp
  Fsim.cpp
  Evaluation.cpp
  ScoresTable.cpp
  Pictures.cpp
  TissueRegions.cpp
  DiscMaskCensus.cpp
)
target_include_directories(disc_testbed PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(disc_testbed PUBLIC disc_core Threads::Threads)
target_compile_options(disc_testbed PRIVATE -Wall -Wextra)

# The report's PNG writer needs zlib (Debian's zlib1g-dev), which the GPU machine lacks.
find_package(ZLIB QUIET)
if(ZLIB_FOUND)
  add_library(disc_testbed_png STATIC PngWriter.cpp)
  target_include_directories(disc_testbed_png PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(disc_testbed_png PUBLIC disc_core ZLIB::ZLIB)
  target_compile_options(disc_testbed_png PRIVATE -Wall -Wextra)
endif()

# disc_testbed_io: the ITK and JSON side (Canny edges, case folders, score reports).
if(DISC_WITH_ITK)
  add_subdirectory(io)
endif()

# disc_testbed_dicom: needs the DICOM layer, which is built with the plugin.
if(DISC_WITH_PLUGIN)
  add_subdirectory(dicom)
endif()
