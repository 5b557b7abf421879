# disc-report: DISC and plain demons on simulated cases (and the shared real case when the DICOM
# layer is built), scored and pictured in a Markdown report.
if(NOT DISC_WITH_ITK OR NOT TARGET disc_testbed_png)
  return()
endif()
add_executable(disc-report main.cpp ReportOptions.cpp CaseRun.cpp ReportWriter.cpp PeerRuns.cpp CasePeers.cpp
                           CaseDiagnostics.cpp IdentityRun.cpp ArtefactFreeRun.cpp FieldOnlyRun.cpp)
# The peers' parameter files (elastix, plastimatch) are read from the source tree.
target_compile_definitions(disc-report PRIVATE DISC_PEER_PARAMETER_FOLDER="${PROJECT_SOURCE_DIR}/TestBed/peers")
target_link_libraries(disc-report PRIVATE disc_pipeline disc_testbed_io disc_testbed_png disc_cli)
if(DISC_WITH_PLUGIN)
  target_sources(disc-report PRIVATE RealCaseRun.cpp)
  target_link_libraries(disc-report PRIVATE disc_dicom disc_contours)
  target_compile_definitions(disc-report PRIVATE DISC_REPORT_REAL_CASE=1)
endif()
target_compile_options(disc-report PRIVATE -Wall -Wextra)
install(TARGETS disc-report RUNTIME DESTINATION bin)
