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
# The study log (core/study): one SQLite database per study.
find_package(SQLite3 REQUIRED)
# SHA-256 of protocol texts (a study refuses a protocol changed since it began).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# Gamepads, joysticks and key names (core/input).
find_package(SDL2 REQUIRED CONFIG)
# Double precision Bullet: joint positions are compared with Eigen's doubles.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
# Image operations of the perception stand-in (core/perception): connected components,
# rotated minimal bounding box, dilation. Debian's libopencv-imgproc-dev ships neither a
# CMake config nor a .pc file, so the headers and the two libraries are found by hand.
find_path(SCS_OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4)
find_library(SCS_OPENCV_CORE_LIBRARY opencv_core)
find_library(SCS_OPENCV_IMGPROC_LIBRARY opencv_imgproc)
if(NOT SCS_OPENCV_INCLUDE_DIR OR NOT SCS_OPENCV_CORE_LIBRARY OR NOT SCS_OPENCV_IMGPROC_LIBRARY)
  message(FATAL_ERROR "OpenCV imgproc not found (opencv2/imgproc.hpp: ${SCS_OPENCV_INCLUDE_DIR}, "
                      "opencv_core: ${SCS_OPENCV_CORE_LIBRARY}, opencv_imgproc: "
                      "${SCS_OPENCV_IMGPROC_LIBRARY}). Install the Debian package "
                      "libopencv-imgproc-dev (bash tools/setup-debian.sh).")
endif()
# The reproduction report's PNG figures (core/batch/report_figure.cpp): Debian's OpenCV
# imgproc draws them, but its image codecs are another package; libpng encodes them.
find_package(PNG REQUIRED)
if(NOT TARGET scs::opencv)
  add_library(scs::opencv INTERFACE IMPORTED)
  set_target_properties(scs::opencv PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SCS_OPENCV_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SCS_OPENCV_IMGPROC_LIBRARY};${SCS_OPENCV_CORE_LIBRARY}")
endif()

if(SCS_BUILD_GUI)
  # LinguistTools: lupdate/lrelease for the participant's languages (translations/*.ts).
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Charts Svg Test
                                           LinguistTools)
endif()
if(SCS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SCS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
find_package(nlohmann_json 3 REQUIRED)
