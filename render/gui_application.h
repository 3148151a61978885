#pragma once
// Headless OpenGL needs a QGuiApplication (Qt's platform plugin owns the display
// connection). Subcommands and the GL tests create one through this when none exists.
//
// Where GL works: the xcb platform on an X server (a desktop, or `xvfb-run -a` on a
// headless machine: Mesa llvmpipe). QT_QPA_PLATFORM=offscreen does not reliably give
// an OpenGL 3.3 core context, so without DISPLAY this reports "needs a display".
#include <QGuiApplication>
#include <memory>
#include <string>

#include "render/render_error.h"

namespace scs::render {

// nullptr if an application already exists; an error (naming xvfb-run) if there is no
// display to connect to; else the new application, which the caller keeps alive while
// rendering.
[[nodiscard]] Expected<std::unique_ptr<QGuiApplication>> make_gui_application();

inline constexpr const char* kNeedsDisplayHint = "needs a display: run under xvfb-run -a";

}  // namespace scs::render
