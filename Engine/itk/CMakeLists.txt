# disc_itk: the ITK adapters beside the core: image I/O, rigid registration, resampling, Canny edges. ITK
# types stay in the .cpp files and the private ItkBridge.h, so users of the public headers
# never compile ITK templates.
if(NOT DISC_WITH_ITK)
  return()
endif()

find_package(ITK REQUIRED COMPONENTS
  ITKCommon ITKIOImageBase ITKIOGDCM ITKIOMeta ITKIONRRD ITKIONIFTI
  ITKImageGrid ITKImageFunction ITKTransform ITKDisplacementField ITKSpatialObjects
  ITKRegistrationMethodsv4 ITKMetricsv4 ITKOptimizersv4 ITKImageFeature)
include(${ITK_USE_FILE})

add_library(disc_itk STATIC
  ItkBridge.cpp
  ItkImageIo.cpp
  RigidRegistration.cpp
  RigidFullResolution.cpp
  RigidPyramid.cpp
  Resampling.cpp
  CannyEdges.cpp
)
target_include_directories(disc_itk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(disc_itk PUBLIC disc_core PRIVATE ${ITK_LIBRARIES})
target_compile_options(disc_itk PRIVATE -Wall -Wextra)
