# One GoogleTest executable per area, each in its own folder named after what it tests;
# Support/ is what several share, Integration/ the live-Orthanc test and its synthetic study.
find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(Support)
# Each suite returns early when its dependencies are off.
foreach(_suite Engine Cuda Itk Contours Pipeline Tools Parameters TestBed Integration Dicom Plugin)
  add_subdirectory(${_suite})
endforeach()
