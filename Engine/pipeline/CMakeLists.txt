# disc_pipeline: the use case (RegisterCase) that the plugin, disc-register and disc-report run.
add_library(disc_pipeline STATIC RegisterCase.cpp ResolutionMatch.cpp RigidPlausibility.cpp ShadingFlattening.cpp CaseSimilarity.cpp
  SoftTissueMatch.cpp)
target_include_directories(disc_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(disc_pipeline PUBLIC disc_itk disc_contours disc_backends disc_core)
target_compile_options(disc_pipeline PRIVATE -Wall -Wextra)
