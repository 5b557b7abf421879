# disc_cli: what the command-line tools share (numeric option values, the registration parameters' options).
add_library(disc_cli STATIC NumberOption.cpp ParameterOptions.cpp)
target_include_directories(disc_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(disc_cli PUBLIC disc_core)
target_compile_options(disc_cli PRIVATE -Wall -Wextra)
