# The command-line parser alone, so the integration tests can test it without a process.
add_library(scs_app_cli STATIC cli.cpp)
target_include_directories(scs_app_cli PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(scs_app_cli PRIVATE scs_options)

file(GLOB SCS_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SCS_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli.cpp)
add_executable(scstudio ${SCS_APP_SOURCES})
target_include_directories(scstudio PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(scstudio PRIVATE scs_app_cli scstudio_core scs_options
                                       nlohmann_json::nlohmann_json)
if(SCS_BUILD_GUI)
  target_link_libraries(scstudio PRIVATE scstudio_ui)
  target_compile_definitions(scstudio PRIVATE SCS_WITH_GUI=1)
endif()
install(TARGETS scstudio RUNTIME DESTINATION bin)
# A study session records the app's version and commit (core/study/study_log.h).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE SCS_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cmd_study.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/cmd_batch.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/cmd_reproduce.cpp PROPERTIES
  COMPILE_DEFINITIONS "SCS_VERSION=\"${PROJECT_VERSION}\";SCS_GIT_COMMIT=\"${SCS_GIT_COMMIT}\"")
