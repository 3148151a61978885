#pragma once
// Options every robot-loading subcommand shares.
#include <optional>
#include <string>

#include "app/cli.h"
#include "core/common/diagnostic.h"
#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/robot/urdf_loader.h"
#include "core/sim/scene.h"

namespace scs::app {

// ROS_PACKAGE_PATH plus each --package-path NAME=DIR. On a malformed entry prints
// "scstudio CMD: ..." to stderr and returns nullopt (the caller exits with 2).
[[nodiscard]] std::optional<UrdfLoadOptions> urdf_options_from(const Args& args,
                                                               const std::string& cmd);

// The loader's warnings (a missing mesh, a computed mass) as "warning: ..." lines on stderr:
// its fallbacks are not silent.
void print_robot_warnings(const Robot& robot);

// A scene file path, else a shipped scene's name.
[[nodiscard]] Expected<Scene> resolve_scene(const std::string& name_or_path);

struct RobotAndScene {
  Robot robot;
  Scene scene;
};
// --robot (else `default_robot`), --ee, --package-path and --scene (else `default_scene`).
// On a problem prints it to stderr and returns nullopt (the caller exits with 2).
[[nodiscard]] std::optional<RobotAndScene> robot_and_scene_from(const Args& args,
                                                                const std::string& cmd,
                                                                const std::string& default_robot,
                                                                const std::string& default_scene);

// `--arm-only`: a robot with a mobile base or a torso moves its arm alone (whole-body
// control off, ControlLoopOptions::whole_body).
inline constexpr const char* kArmOnlyFlag = "--arm-only";
void apply_arm_only(const Args& args, ControlLoopOptions* options);

// `usage` with each "ROBOTS" replaced by the shipped robots' ids ("panda|jaco|..."), so a
// subcommand's help lists the registry as it is.
[[nodiscard]] std::string with_robot_ids(std::string usage);

}  // namespace scs::app
