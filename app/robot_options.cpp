#include "app/robot_options.h"

#include <filesystem>
#include <iostream>

namespace scs::app {

std::optional<UrdfLoadOptions> urdf_options_from(const Args& args, const std::string& cmd) {
  UrdfLoadOptions options;
  options.packages = PackageMap::from_environment();
  for (const std::string& spec : args.values("--package-path")) {
    if (const auto added = options.packages.add_spec(spec); !added) {
      error_of(cmd) << added.error().message << "\n";
      return std::nullopt;
    }
  }
  return options;
}

void print_robot_warnings(const Robot& robot) {
  for (const std::string& w : robot.model.warnings) std::cerr << "warning: " << w << "\n";
}

Expected<Scene> resolve_scene(const std::string& name_or_path) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(name_or_path, ec)) return load_scene_file(name_or_path);
  return load_scene_by_name(name_or_path);
}

std::optional<RobotAndScene> robot_and_scene_from(const Args& args, const std::string& cmd,
                                                  const std::string& default_robot,
                                                  const std::string& default_scene) {
  const auto urdf_options = urdf_options_from(args, cmd);
  if (!urdf_options) return std::nullopt;
  Expected<Robot> robot = resolve_robot(args.value("--robot").value_or(default_robot),
                                        *urdf_options, args.value("--ee").value_or(""));
  if (!robot) {
    std::cerr << "error: " << robot.error().str() << "\n";
    return std::nullopt;
  }
  print_robot_warnings(*robot);
  Expected<Scene> scene = resolve_scene(args.value("--scene").value_or(default_scene));
  if (!scene) {
    std::cerr << "error: " << scene.error().str() << "\n";
    return std::nullopt;
  }
  return RobotAndScene{std::move(robot.value()), std::move(scene.value())};
}

void apply_arm_only(const Args& args, ControlLoopOptions* options) {
  options->whole_body = !args.has(kArmOnlyFlag);
}

std::string with_robot_ids(std::string usage) {
  std::string ids;
  for (const RobotSpec& spec : RobotRegistry::builtin().robots()) {
    ids += (ids.empty() ? "" : "|") + spec.id;
  }
  const std::string token = "ROBOTS";
  for (std::size_t at = usage.find(token); at != std::string::npos;
       at = usage.find(token, at + ids.size())) {
    usage.replace(at, token.size(), ids);
  }
  return usage;
}

}  // namespace scs::app
