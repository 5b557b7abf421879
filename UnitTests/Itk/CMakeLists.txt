# disc-itk-tests: the ITK adapters (image I/O, DICOM folders, rigid registration, resampling).
if(NOT DISC_WITH_ITK)
  return()
endif()

add_executable(disc-itk-tests
  ItkImageIoTests.cpp
  RigidRegistrationTests.cpp
  ResamplingTests.cpp
)
# ItkImageIoTests reads a written field back with ITK itself, independently of ItkImageIo.
find_package(ITK REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIOMeta)
target_include_directories(disc-itk-tests PRIVATE ${ITK_INCLUDE_DIRS})
target_link_libraries(disc-itk-tests PRIVATE disc_itk disc_test_support ${ITK_LIBRARIES} GTest::gtest_main)
# DICOM series folders are written with the DICOM layer (DCMTK), when it is built.
if(TARGET disc_dicom)
  target_sources(disc-itk-tests PRIVATE DicomSeriesTests.cpp)
  target_link_libraries(disc-itk-tests PRIVATE disc_dicom)
endif()
gtest_discover_tests(disc-itk-tests DISCOVERY_TIMEOUT 60)
