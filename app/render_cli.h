#pragma once
// Argument helpers shared by `screenshot` and `bench render` (defined in cmd_screenshot.cpp).
#include <optional>
#include <string>

#include "core/sim/scene.h"

namespace scs::app {

// "1280x720" -> (1280, 720); false on anything else or a side outside 16..8192.
[[nodiscard]] bool parse_size(const std::string& text, int* width, int* height);
// A shipped scene name, a scene file, or "none" (an empty scene, *none = true). On an
// error prints "scstudio CMD: file:line: ..." and returns nullopt.
[[nodiscard]] std::optional<Scene> resolve_scene_arg(const std::string& name_or_path,
                                                     const std::string& cmd, bool* none);

}  // namespace scs::app
