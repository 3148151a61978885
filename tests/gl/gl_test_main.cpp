// GL tests need a QGuiApplication connected to an X server: ctest runs this binary
// under `xvfb-run -a` (see tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "render/gui_application.h"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
  std::string error;
  const auto app = scs::render::make_gui_application(&error);
  if (!error.empty()) {
    std::cerr << "scstudio_gl_tests: " << error << "\n";
    return 1;
  }
  return RUN_ALL_TESTS();
}
