# What several suites share: an analytic phantom with known poses, and scratch folders.
add_library(disc_test_support STATIC Phantom.cpp ScratchFolder.cpp)
target_include_directories(disc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(disc_test_support PUBLIC disc_core)
target_compile_options(disc_test_support PRIVATE -Wall -Wextra)
