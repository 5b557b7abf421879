# The synthetic study shared by the plugin's unit tests and its integration test, and the
# tool that writes it as DICOM and scores propagated structures (run-integration.sh uses it).
if(NOT TARGET disc_dicom)
  return()
endif()
add_library(disc_synthetic_study STATIC SyntheticStudy.cpp)
target_include_directories(disc_synthetic_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(disc_synthetic_study PUBLIC disc_dicom disc_contours disc_core)
target_compile_options(disc_synthetic_study PRIVATE -Wall -Wextra)

add_executable(disc-integration-case IntegrationCase.cpp)
target_link_libraries(disc-integration-case PRIVATE disc_synthetic_study)
