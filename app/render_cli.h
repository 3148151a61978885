#pragma once
// Argument helpers shared by `screenshot` and `bench render` (defined in cmd_screenshot.cpp).
#include <memory>
#include <string>
#include <vector>

#include "app/cli.h"
#include "core/session/session.h"

#ifdef SCS_WITH_GUI
namespace scs::render {
class Renderer;
}
#endif

namespace scs::app {

// "1280x720" -> (1280, 720); false on anything else or a side outside 16..8192.
[[nodiscard]] bool parse_size(const std::string& text, int* width, int* height);

// A display-only Session (nothing simulated) with --robot (default panda), --ee,
// --package-path and --scene (a shipped scene, a scene file, or "none": the robot alone;
// default table) loaded, the robot at its home posture. The robot's loader warnings go to
// stderr. On a problem prints "scstudio CMD: ..." and returns null (the caller exits 2).
[[nodiscard]] std::unique_ptr<Session> display_session_from(const Args& args,
                                                            const std::string& cmd);

#ifdef SCS_WITH_GUI
// The session's robot and scene (for --scene none the floor alone) into the renderer; the
// renderer's warnings (a mesh it cannot load) on stderr as "warning: ..." lines, and returned.
std::vector<std::string> show_session(render::Renderer& renderer, const Session& session);
#endif

}  // namespace scs::app
