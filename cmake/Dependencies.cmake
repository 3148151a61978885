# Every dependency comes from Debian 12 packages installed by scripts/setup.sh.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(assimp REQUIRED)
# Level of detail for large visual meshes (core/geometry).
find_package(meshoptimizer REQUIRED)
find_package(Threads REQUIRED)
# Gamepads, joysticks and key names (core/input).
find_package(SDL2 REQUIRED CONFIG)
# Double precision Bullet: joint positions are compared with Eigen's doubles.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

if(SCS_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Test)
endif()
if(SCS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SCS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
find_package(nlohmann_json 3 REQUIRED)
