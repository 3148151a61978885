// GL tests need an application connected to an X server: ctest runs this binary under
// `xvfb-run -a` (see tests/CMakeLists.txt). A QApplication, so the tests can also create
// the real main window and its OpenGL viewport widget (a QGuiApplication for the renderer).
#include <gtest/gtest.h>

#include <QApplication>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include "render/gui_application.h"
#include "ui/gui_main.h"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    std::cerr << "scstudio_gl_tests: no X display (DISPLAY is not set); "
              << scs::render::kNeedsDisplayHint << "\n";
    return 1;
  }
  // As the app does before its QApplication: the viewport's core profile as the default.
  scs::ui::set_default_surface_format();
  const QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
