# Warnings, sanitizers and the source-tree location that tests and the app read.
add_library(scs_options INTERFACE)
target_compile_options(scs_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                             -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
                                             -Wnull-dereference -Wimplicit-fallthrough)
# GCC 12 at -O3 reports std::string appends as stringop-overflow (GCC bug 105329,
# a false positive inside libstdc++); keep it a warning so Release builds work.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(scs_options INTERFACE -Wno-error=stringop-overflow -Wno-error=restrict)
endif()
if(SCS_WERROR)
  target_compile_options(scs_options INTERFACE -Werror)
endif()

set(_scs_san "")
if(SCS_ASAN)
  list(APPEND _scs_san address)
endif()
if(SCS_UBSAN)
  list(APPEND _scs_san undefined)
endif()
if(_scs_san)
  list(JOIN _scs_san "," _scs_san_list)
  add_compile_options(-fsanitize=${_scs_san_list} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_scs_san_list})
  # GCC's instrumentation makes -Wmaybe-uninitialized report libstdc++'s own std::regex
  # and std::function internals (seen at -O1 in test_cli_every_subcommand.cpp); GCC's
  # manual warns that sanitizers cause false positives of it. A warning there, not an error.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(scs_options INTERFACE -Wno-error=maybe-uninitialized)
  endif()
endif()

# Where the shipped assets live when running from the build tree.
set(SCS_SOURCE_ASSETS_DIR "${CMAKE_SOURCE_DIR}/assets")
# The external robot descriptions the tests load as a user would (example-robot-data).
# Tests that need them skip with the reason when the folder is absent, and fail instead
# when the environment has SCS_REQUIRE_EXTERNAL_DATA=1 (.ci/run sets it).
get_filename_component(_scs_external_default "${CMAKE_SOURCE_DIR}/../shared/external" ABSOLUTE)
set(SCS_EXTERNAL_DATA_DIR "${_scs_external_default}" CACHE PATH
    "Folder holding example-robot-data (external robot descriptions for the tests)")
