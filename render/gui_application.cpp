#include "render/gui_application.h"

#include <cstdlib>

namespace scs::render {

Expected<std::unique_ptr<QGuiApplication>> make_gui_application() {
  if (QCoreApplication::instance() != nullptr) return std::unique_ptr<QGuiApplication>();
  const char* qpa = std::getenv("QT_QPA_PLATFORM");
  const std::string platform = qpa != nullptr ? qpa : "";
  const char* display = std::getenv("DISPLAY");
  // Qt aborts the process when xcb cannot connect; say what to do instead.
  if ((platform.empty() || platform.rfind("xcb", 0) == 0) &&
      (display == nullptr || *display == '\0')) {
    return render_error(std::string("no X display (DISPLAY is not set); ") + kNeedsDisplayHint);
  }
  // QGuiApplication keeps references to argc/argv for its lifetime.
  static int argc = 1;
  static char name[] = "scstudio";
  static char* argv[] = {name, nullptr};
  return std::make_unique<QGuiApplication>(argc, argv);
}

}  // namespace scs::render
