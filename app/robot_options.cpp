#include "app/robot_options.h"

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

}  // namespace scs::app
