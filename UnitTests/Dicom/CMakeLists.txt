# disc-dicom-tests: the DICOM readers/writers (DCMTK), and a case from DICOM files to DICOM
# files (ReadDicomCase -> RegisterCase -> WriteDicomCase) on the synthetic study.
if(NOT TARGET disc_dicom)
  return()
endif()
find_package(DCMTK REQUIRED CONFIG)

add_executable(disc-dicom-tests
  DicomTestSupport.cpp
  SeriesReaderTests.cpp
  ImageSeriesWriterTests.cpp
  RegistrationObjectTests.cpp
  RtStructTests.cpp
  DicomCaseTests.cpp
)
target_include_directories(disc-dicom-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(disc-dicom-tests PRIVATE disc_dicom disc_json disc_synthetic_study DCMTK::dcmdata DCMTK::dcmjpls GTest::gtest_main)
gtest_discover_tests(disc-dicom-tests DISCOVERY_TIMEOUT 60)
