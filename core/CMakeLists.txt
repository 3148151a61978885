# Qt-free core: no Qt is linked here, so a Qt include fails to build.
file(GLOB SCS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_library(scstudio_core STATIC ${SCS_CORE_SOURCES})
target_include_directories(scstudio_core PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(scstudio_core PRIVATE SCS_SOURCE_ASSETS_DIR="${SCS_SOURCE_ASSETS_DIR}")
target_link_libraries(scstudio_core
  PUBLIC Eigen3::Eigen PkgConfig::BULLET
  PRIVATE scs_options urdfdom::urdfdom_model console_bridge::console_bridge tinyxml2::tinyxml2
          yaml-cpp SDL2::SDL2 nlohmann_json::nlohmann_json assimp::assimp meshoptimizer::meshoptimizer Threads::Threads
          scs::opencv PNG::PNG SQLite::SQLite3 OpenSSL::Crypto)
target_precompile_headers(scstudio_core PRIVATE <Eigen/Dense> <Eigen/Geometry> <string> <vector>
                                                <map> <memory>)
