cmake_minimum_required(VERSION 3.25)
project(scstudio VERSION 0.1.0 LANGUAGES CXX C
        DESCRIPTION "Shared Control Studio: user studies on shared control of robot arms")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SCS_WERROR "Treat warnings as errors on project code" ON)
option(SCS_ASAN "Build with AddressSanitizer" OFF)
option(SCS_UBSAN "Build with UndefinedBehaviorSanitizer" OFF)
option(SCS_BUILD_TESTS "Build the test suite" ON)
option(SCS_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(SCS_BUILD_GUI "Build the Qt GUI" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(ProjectOptions)
include(Dependencies)

add_subdirectory(core)
if(SCS_BUILD_GUI)
  add_subdirectory(render)
  add_subdirectory(ui)
endif()
add_subdirectory(app)

if(SCS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
