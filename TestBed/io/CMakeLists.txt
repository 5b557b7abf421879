# disc_testbed_io: the test bed's ITK and JSON side (the Canny edge RMSE is Engine/itk's): case
# folders on disk (MetaImage volumes through Engine/itk, case.json) and scores as JSON and text.
find_package(ITK REQUIRED COMPONENTS ITKCommon)
find_package(jsoncpp REQUIRED)

add_library(disc_testbed_io STATIC
  CaseFiles.cpp
  ScoresJson.cpp
)
target_include_directories(disc_testbed_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(disc_testbed_io SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
target_link_libraries(disc_testbed_io PUBLIC disc_testbed disc_itk jsoncpp_lib PRIVATE ${ITK_LIBRARIES})
target_compile_options(disc_testbed_io PRIVATE -Wall -Wextra)
