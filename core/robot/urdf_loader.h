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
  // Parses "NAME=DIR" as given to --package-path.
  [[nodiscard]] bool add_spec(const std::string& spec, std::string* error);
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
  bool require_meshes = true;  // missing mesh files are an error
};

[[nodiscard]] Expected<RobotModel> load_urdf_file(const std::string& path,
                                                  const UrdfLoadOptions& options = {});
// `source_name` is used in messages and as the base for relative mesh paths.
[[nodiscard]] Expected<RobotModel> load_urdf_string(const std::string& xml,
                                                    const std::string& source_name,
                                                    const UrdfLoadOptions& options = {});

}  // namespace scs
