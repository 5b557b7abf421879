# disc-itk-tests: the ITK layer (I/O, rigid registration, resampling, pipeline), the
# disc-register command line, run as a child process, and the tools' shared option parsing.
if(NOT DISC_WITH_ITK)
  return()
endif()
find_package(jsoncpp REQUIRED)

add_executable(disc-itk-tests
  Phantom.cpp
  ScratchFolder.cpp
  ItkImageIoTests.cpp
  RigidRegistrationTests.cpp
  ResamplingTests.cpp
  PipelineTests.cpp
  CommandLineTests.cpp
  NumberOptionTests.cpp
)
# ItkImageIoTests reads a written field back with ITK itself, independently of ItkImageIo.
find_package(ITK REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIOMeta)
target_include_directories(disc-itk-tests PRIVATE ${ITK_INCLUDE_DIRS})
target_link_libraries(disc-itk-tests PRIVATE disc_itk disc_cli ${ITK_LIBRARIES} jsoncpp_lib GTest::gtest_main)
target_compile_definitions(disc-itk-tests PRIVATE DISC_REGISTER_PATH="$<TARGET_FILE:disc-register>")
add_dependencies(disc-itk-tests disc-register)
# DICOM series folders are written with the DICOM layer (DCMTK), when it is built.
if(TARGET disc_dicom)
  target_sources(disc-itk-tests PRIVATE DicomSeriesTests.cpp)
  target_link_libraries(disc-itk-tests PRIVATE disc_dicom)
endif()
gtest_discover_tests(disc-itk-tests DISCOVERY_TIMEOUT 60)
