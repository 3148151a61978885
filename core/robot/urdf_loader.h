#pragma once
// URDF loading through urdfdom, with the validation urdfdom does not do.
#include <map>
#include <string>

#include "core/common/diagnostic.h"
#include "core/robot/robot_model.h"

namespace scs {

// Where `package://NAME/...` URIs point. Explicit entries win over ROS_PACKAGE_PATH.
class PackageMap {
 public:
  void add(const std::string& name, const std::string& dir);
  // Parses "NAME=DIR" as given to --package-path; the error's message names the option.
  [[nodiscard]] Expected<void> add_spec(const std::string& spec);
  // Adds the directories of a ROS_PACKAGE_PATH-style list (':'-separated).
  void add_search_path_list(const std::string& list);
  // Resolved directory of package `name`, or empty.
  [[nodiscard]] std::string find(const std::string& name) const;
  [[nodiscard]] static PackageMap from_environment();  // reads ROS_PACKAGE_PATH

 private:
  std::map<std::string, std::string> explicit_;
  std::vector<std::string> search_dirs_;
};

struct UrdfLoadOptions {
  PackageMap packages;
  // Strict: a missing mesh file and a moving link without mass are errors. Otherwise each
  // is a warning in RobotModel::warnings and loading continues: a missing visual mesh is
  // drawn from the link's collision shapes (else as a magenta placeholder box), a missing
  // collision mesh collides as the link's visual shapes (else as a 5 cm box), and a moving
  // link without <inertial> gets mass and inertia from its collision shapes (else its
  // visual shapes) at kLinkDensity_kg_m3 (link_inertia.h). An unknown package:// is an
  // error in both modes.
  bool strict = false;
};

[[nodiscard]] Expected<RobotModel> load_urdf_file(const std::string& path,
                                                  const UrdfLoadOptions& options = {});
// `source_name` is used in messages and as the base for relative mesh paths.
[[nodiscard]] Expected<RobotModel> load_urdf_string(const std::string& xml,
                                                    const std::string& source_name,
                                                    const UrdfLoadOptions& options = {});

}  // namespace scs
