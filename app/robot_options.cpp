#include "app/robot_options.h"

#include <filesystem>
#include <iostream>

namespace scs::app {

std::optional<UrdfLoadOptions> urdf_options_from(const Args& args, const std::string& cmd) {
  UrdfLoadOptions options;
  options.packages = PackageMap::from_environment();
  for (const std::string& spec : args.values("--package-path")) {
    std::string error;
    if (!options.packages.add_spec(spec, &error)) {
      std::cerr << "scstudio " << cmd << ": " << error << "\n";
      return std::nullopt;
    }
  }
  return options;
}

Expected<Scene> resolve_scene(const std::string& name_or_path) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(name_or_path, ec)) return load_scene_file(name_or_path);
  return load_scene_by_name(name_or_path);
}

}  // namespace scs::app
