# disc_contours: contour rasterisation, label warping and re-contouring (ITK), used to propagate
# RTSTRUCTs and to write RTSTRUCTs from label maps.
if(NOT DISC_WITH_ITK)
  return()
endif()
find_package(ITK REQUIRED COMPONENTS ITKCommon ITKPath ITKDistanceMap)

add_library(disc_contours STATIC
  ContourRasterizer.cpp
  ContourExtraction.cpp
  LabelWarp.cpp
  StructurePropagation.cpp
  RegionClipping.cpp
)
target_include_directories(disc_contours PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(disc_contours SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
target_link_libraries(disc_contours PUBLIC disc_core PRIVATE ${ITK_LIBRARIES})
target_compile_options(disc_contours PRIVATE -Wall -Wextra)
