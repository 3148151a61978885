include(GoogleTest)

# Test sources live next to their layer: tests/<layer>/*.cpp (tests/core/<folder>/*.cpp,
# mirroring core/), one executable per layer; shared helpers are in tests/support/.
# Tests find assets/ and the external robot data through support/test_paths.h; only its
# source carries the paths, so pointing SCS_EXTERNAL_DATA_DIR elsewhere rebuilds one file.
# CMake 3.25's gtest_discover_tests splits a multi-entry ENVIRONMENT into separate
# properties, so each test gets at most one variable.
set_source_files_properties(support/test_paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "SCS_SOURCE_ASSETS_DIR=\"${SCS_SOURCE_ASSETS_DIR}\";SCS_EXTERNAL_DATA_DIR=\"${SCS_EXTERNAL_DATA_DIR}\"")

file(GLOB SCS_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*/*.cpp)
add_executable(scstudio_core_tests ${SCS_CORE_TEST_SOURCES} support/test_paths.cpp)
target_include_directories(scstudio_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scstudio_core_tests PRIVATE scstudio_core scs_options GTest::gtest_main
                                                  GTest::gmock SDL2::SDL2 SQLite::SQLite3
                                                  nlohmann_json::nlohmann_json)
gtest_discover_tests(scstudio_core_tests PROPERTIES LABELS core
                     DISCOVERY_TIMEOUT 60)

# Whole-pipeline tests that run the scstudio binary as a user would.
file(GLOB SCS_INTEGRATION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/*.cpp)
# The SLURM tests start a private cluster: their own binary, label `slurm`.
set(SCS_SLURM_TEST_SOURCES ${SCS_INTEGRATION_TEST_SOURCES})
list(FILTER SCS_SLURM_TEST_SOURCES INCLUDE REGEX "/test_slurm_[^/]*\\.cpp$")
list(FILTER SCS_INTEGRATION_TEST_SOURCES EXCLUDE REGEX "/test_slurm_[^/]*\\.cpp$")
if(SCS_INTEGRATION_TEST_SOURCES)
  add_executable(scstudio_integration_tests ${SCS_INTEGRATION_TEST_SOURCES} support/test_paths.cpp
                                            support/cli_process.cpp)
  target_include_directories(scstudio_integration_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(scstudio_integration_tests PRIVATE
    SCS_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SCSTUDIO_BINARY="$<TARGET_FILE:scstudio>")
  target_link_libraries(scstudio_integration_tests PRIVATE scs_app_cli scstudio_core scs_options
                                                           GTest::gtest_main
                                                           GTest::gmock nlohmann_json::nlohmann_json
                                                           SQLite::SQLite3 PNG::PNG
                                                           tinyxml2::tinyxml2)
  add_dependencies(scstudio_integration_tests scstudio)
  gtest_discover_tests(scstudio_integration_tests PROPERTIES LABELS integration
                       DISCOVERY_TIMEOUT 60)
endif()
if(SCS_SLURM_TEST_SOURCES)
  add_executable(scstudio_slurm_tests ${SCS_SLURM_TEST_SOURCES} support/cli_process.cpp
                                      support/test_paths.cpp)
  target_include_directories(scstudio_slurm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(scstudio_slurm_tests PRIVATE
    SCS_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SCSTUDIO_BINARY="$<TARGET_FILE:scstudio>")
  target_link_libraries(scstudio_slurm_tests PRIVATE scstudio_core scs_options GTest::gtest_main
                                                     GTest::gmock nlohmann_json::nlohmann_json)
  add_dependencies(scstudio_slurm_tests scstudio)
  gtest_discover_tests(scstudio_slurm_tests PROPERTIES LABELS slurm DISCOVERY_TIMEOUT 60)
endif()

if(SCS_BUILD_GUI)
  file(GLOB SCS_UI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ui/*.cpp)
  if(SCS_UI_TEST_SOURCES)
    add_executable(scstudio_ui_tests ${SCS_UI_TEST_SOURCES} support/test_paths.cpp)
    target_include_directories(scstudio_ui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(scstudio_ui_tests PRIVATE scstudio_ui scs_options GTest::gtest_main
                                                    GTest::gmock Qt6::Test SQLite::SQLite3)
    # The resume test kills a real `scstudio study run` child process.
    target_compile_definitions(scstudio_ui_tests PRIVATE SCSTUDIO_BINARY="$<TARGET_FILE:scstudio>")
    add_dependencies(scstudio_ui_tests scstudio)
    gtest_discover_tests(scstudio_ui_tests PROPERTIES LABELS ui
                         ENVIRONMENT "QT_QPA_PLATFORM=offscreen" DISCOVERY_TIMEOUT 60
                         DISCOVERY_MODE PRE_TEST)
  endif()
endif()

if(SCS_BUILD_GUI)
  # render/ without a GL context: camera math, still frames.
  file(GLOB SCS_RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp)
  add_executable(scstudio_render_tests ${SCS_RENDER_TEST_SOURCES} support/test_paths.cpp)
  target_include_directories(scstudio_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(scstudio_render_tests PRIVATE scstudio_render scs_options GTest::gtest_main)
  gtest_discover_tests(scstudio_render_tests PROPERTIES LABELS render DISCOVERY_TIMEOUT 60)

  # OpenGL: rendered frames, reference images, the real viewport widget and main window,
  # the screenshot/bench subcommands. GL needs an X server here (Mesa llvmpipe through
  # xcb), so ctest runs the whole binary as one test under xvfb-run; without xvfb-run it
  # uses the caller's DISPLAY.
  file(GLOB SCS_GL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gl/*.cpp)
  add_executable(scstudio_gl_tests ${SCS_GL_TEST_SOURCES} support/test_paths.cpp
                                   support/cli_process.cpp support/offscreen_frames.cpp)
  target_include_directories(scstudio_gl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(scstudio_gl_tests PRIVATE
    SCS_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SCSTUDIO_BINARY="$<TARGET_FILE:scstudio>")
  target_link_libraries(scstudio_gl_tests PRIVATE scstudio_render scstudio_ui scs_options
                                                  GTest::gtest GTest::gmock
                                                  nlohmann_json::nlohmann_json)
  add_dependencies(scstudio_gl_tests scstudio)
  find_program(SCS_XVFB_RUN xvfb-run)
  if(SCS_XVFB_RUN)
    add_test(NAME gl.render
             COMMAND ${SCS_XVFB_RUN} -a "--server-args=-screen 0 1280x1024x24"
                     $<TARGET_FILE:scstudio_gl_tests>)
  else()
    add_test(NAME gl.render COMMAND $<TARGET_FILE:scstudio_gl_tests>)
  endif()
  set_tests_properties(gl.render PROPERTIES LABELS gl TIMEOUT 900
                       ENVIRONMENT "QT_QPA_PLATFORM=xcb")
endif()

if(SCS_BUILD_BENCHMARKS)
  file(GLOB SCS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(SCS_BENCH_SOURCES)
    add_executable(scstudio_bench ${SCS_BENCH_SOURCES} support/test_paths.cpp)
    target_include_directories(scstudio_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(scstudio_bench PRIVATE scstudio_core scs_options benchmark::benchmark
                                                 SDL2::SDL2)
  endif()
endif()

# The desktop entry, AppStream metadata and icon are what launchers and software
# centres show; a broken one is invisible to the developer and obvious to users.
add_test(NAME packaging.validate COMMAND bash ${CMAKE_SOURCE_DIR}/packaging/validate.sh)
set_tests_properties(packaging.validate PROPERTIES LABELS packaging)

# The layers of core/ (study -> methods -> control kernel -> sim, robot, input): an include
# that runs back up is a failure, named with its file and line.
add_test(NAME packaging.core_layers COMMAND bash ${CMAKE_SOURCE_DIR}/tools/check-core-layers.sh
                                            ${CMAKE_SOURCE_DIR})
set_tests_properties(packaging.core_layers PROPERTIES LABELS packaging)
