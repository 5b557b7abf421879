# disc_dicom: every DICOM object the product reads or writes, with DCMTK (no Orthanc).

if(NOT DISC_WITH_PLUGIN)
  return()
endif()
find_package(DCMTK REQUIRED CONFIG)

add_library(disc_dicom STATIC
  DicomFiles.cpp
  DicomDataset.cpp
  SeriesReader.cpp
  ImageSeriesWriter.cpp
  RegWriter.cpp
  RegReader.cpp
  RtStructReader.cpp
  RtStructWriter.cpp
  CaseReading.cpp
  CaseWriting.cpp
)
target_include_directories(disc_dicom PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(disc_dicom PUBLIC disc_pipeline disc_core PRIVATE DCMTK::dcmdata DCMTK::dcmjpeg DCMTK::dcmjpls DCMTK::ofstd)
target_compile_options(disc_dicom PRIVATE -Wall -Wextra)
