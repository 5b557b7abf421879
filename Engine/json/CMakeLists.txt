# disc_json: the engine's data as JSON: RegistrationParams with the parameter table's keys
# (orthanc.json, REST, job content, summary.json) and a case's metrics (job content).
find_package(jsoncpp CONFIG REQUIRED)
add_library(disc_json STATIC ParamsJson.cpp CaseMetricsJson.cpp)
target_include_directories(disc_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(disc_json PUBLIC disc_pipeline disc_core jsoncpp_lib)
target_compile_options(disc_json PRIVATE -Wall -Wextra)
