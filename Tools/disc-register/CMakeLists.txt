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
target_compile_options(disc-register PRIVATE -Wall -Wextra)
install(TARGETS disc-register RUNTIME DESTINATION bin)
