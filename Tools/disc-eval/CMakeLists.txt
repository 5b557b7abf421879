# disc-eval: scores registration results against a synthetic case's truth.
if(NOT DISC_WITH_ITK)
  return()
endif()
add_executable(disc-eval main.cpp)
target_link_libraries(disc-eval PRIVATE disc_testbed_io disc_cli)
target_compile_options(disc-eval PRIVATE -Wall -Wextra)
install(TARGETS disc-eval RUNTIME DESTINATION bin)
