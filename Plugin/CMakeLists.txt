# The Orthanc plugin: libOrthancDISC.so, plus disc_plugin_core, the sources that do not call
# Orthanc (configuration, rules, request checks, registry, trigger logic) so that the unit
# tests link them without a server.
if(NOT DISC_WITH_PLUGIN)
  return()
endif()
foreach(_needed disc_dicom disc_pipeline disc_json)
  if(NOT TARGET ${_needed})
    message(WARNING "Plugin: target ${_needed} is missing; the plugin is not built")
    return()
  endif()
endforeach()

find_package(jsoncpp CONFIG REQUIRED)
find_path(ORTHANC_SDK_INCLUDE_DIR orthanc/OrthancCPlugin.h)
if(NOT ORTHANC_SDK_INCLUDE_DIR)
  message(FATAL_ERROR "orthanc/OrthancCPlugin.h not found: install orthanc-dev or set DISC_WITH_PLUGIN=OFF")
endif()

add_library(disc_plugin_core STATIC
  Configuration.cpp
  SeriesClassifier.cpp
  RegistrationRequest.cpp
  RegistrationKey.cpp
  ResultRegistry.cpp
  ResultStore.cpp
  ClaimRules.cpp
  StartupRecovery.cpp
  OutputMark.cpp
  AutomationEvents.cpp
  AutoTrigger.cpp
  JobOutcome.cpp
  SynchronousWaits.cpp
  ForwardFollower.cpp
  InputLimits.cpp
)
target_include_directories(disc_plugin_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(disc_plugin_core PUBLIC DISC_PLUGIN_VERSION="${PROJECT_VERSION}")
target_link_libraries(disc_plugin_core PUBLIC disc_dicom disc_pipeline disc_json disc_core jsoncpp_lib Threads::Threads)
target_compile_options(disc_plugin_core PRIVATE -Wall -Wextra)

# The review station's pure part (volumes, views, pixel maths, decisions), tested without Orthanc.
add_library(disc_review STATIC SliceRendering.cpp ReviewVolumes.cpp ReviewViews.cpp ReviewCache.cpp ReviewDecision.cpp)
target_include_directories(disc_review PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(disc_review PUBLIC disc_dicom disc_pipeline disc_core jsoncpp_lib Threads::Threads)
target_compile_options(disc_review PRIVATE -Wall -Wextra)

# Resources/WebApp embedded into the plugin (re-configured when they change).
set(_webapp ${PROJECT_SOURCE_DIR}/Resources/WebApp)
file(READ ${_webapp}/index.html DISC_WEBAPP_PAGE)
file(READ ${_webapp}/app.js DISC_WEBAPP_SCRIPT)
file(READ ${_webapp}/app.css DISC_WEBAPP_STYLE)
file(READ ${_webapp}/explorer.js DISC_EXPLORER_JS)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${_webapp}/index.html ${_webapp}/app.js ${_webapp}/app.css ${_webapp}/explorer.js)
configure_file(WebAppResources.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/WebAppResources.h @ONLY)

add_library(OrthancDISC SHARED
  Plugin.cpp
  OrthancApi.cpp
  RestCallback.cpp
  OrthancJob.cpp
  OrthancStore.cpp
  ResultUploader.cpp
  BackgroundTasks.cpp
  ResultForwarder.cpp
  RegistrationJob.cpp
  DiscPlugin.cpp
  RestApi.cpp
  WebApp.cpp
  ReviewApi.cpp
)
target_include_directories(OrthancDISC PRIVATE ${ORTHANC_SDK_INCLUDE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(OrthancDISC PRIVATE disc_plugin_core disc_review)
target_compile_options(OrthancDISC PRIVATE -Wall -Wextra)
# Only the SDK entry points are exported; ITK and our own symbols stay private to the plugin.
set_target_properties(OrthancDISC PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LINK_FLAGS "-Wl,--exclude-libs,ALL -Wl,--no-undefined")

install(TARGETS OrthancDISC LIBRARY DESTINATION share/orthanc/plugins)
