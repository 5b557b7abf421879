# disc-tools-tests: the command-line tools: disc-register run as a child process, and the
# tools' shared option parsing; with the DICOM layer, disc-register on DICOM folders too; with
# the test bed's pictures, disc-report with its elastix peer.
if(NOT DISC_WITH_ITK)
  return()
endif()
find_package(jsoncpp REQUIRED)
add_executable(disc-tools-tests CommandLineTests.cpp NumberOptionTests.cpp ParameterOptionsTests.cpp RunTool.cpp)
target_link_libraries(disc-tools-tests PRIVATE disc_itk disc_cli disc_test_support jsoncpp_lib GTest::gtest_main)
if(TARGET disc_dicom)
  target_sources(disc-tools-tests PRIVATE DicomModeTests.cpp)
  target_link_libraries(disc-tools-tests PRIVATE disc_synthetic_study)
endif()
target_compile_definitions(disc-tools-tests PRIVATE DISC_REGISTER_PATH="$<TARGET_FILE:disc-register>")
add_dependencies(disc-tools-tests disc-register)
if(TARGET disc-report)
  target_sources(disc-tools-tests PRIVATE ReportToolTests.cpp)
  target_compile_definitions(disc-tools-tests PRIVATE DISC_REPORT_PATH="$<TARGET_FILE:disc-report>"
                                                      DISC_SIMULATE_PATH="$<TARGET_FILE:disc-simulate>")
  add_dependencies(disc-tools-tests disc-report disc-simulate)
endif()
gtest_discover_tests(disc-tools-tests DISCOVERY_TIMEOUT 60)
