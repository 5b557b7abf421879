# disc-register: the command-line front end of the CT -> CBCT pipeline.
if(NOT DISC_WITH_ITK)
  return()
endif()
find_package(jsoncpp REQUIRED)

add_executable(disc-register
  main.cpp
  CommandLine.cpp
  Summary.cpp
)
target_link_libraries(disc-register PRIVATE disc_pipeline disc_cli disc_json jsoncpp_lib)
# With the DICOM layer it reads and writes DICOM as the plugin does (--rtstruct, --dicom-out).
if(TARGET disc_dicom)
  target_sources(disc-register PRIVATE DicomMode.cpp)
  target_link_libraries(disc-register PRIVATE disc_dicom)
  target_compile_definitions(disc-register PRIVATE DISC_REGISTER_DICOM=1 DISC_REGISTER_VERSION="${PROJECT_VERSION}")
endif()
target_compile_options(disc-register PRIVATE -Wall -Wextra)
install(TARGETS disc-register RUNTIME DESTINATION bin)
