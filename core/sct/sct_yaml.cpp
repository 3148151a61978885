#include "core/sct/sct_yaml.h"

#include <filesystem>
#include <set>

#include "core/common/shipped_files.h"
#include "core/robot/robot_registry.h"

namespace scs::sct {

namespace fs = std::filesystem;

const std::vector<std::string>& template_keys() {
  // The union of the Parser's keys() lists (sct_yaml_read*.cpp) (the test of completion checks that
  // every key of the shipped templates is here).
  static const std::vector<std::string> keys = [] {
    std::set<std::string> k = {"name",
                               "description",
                               "objects",
                               "initial",
                               "goal",
                               "frames",
                               "states",
                               "robots",
                               "automaton",
                               "samples",
                               "gamma",
                               "elite",
                               "parent",
                               "xyz",
                               "rpy_deg",
                               "mapping",
                               "constraints",
                               "auto_motion",
                               "on_enter",
                               "transitions",
                               "controlled",
                               "axes",
                               "orient_towards",
                               "path",
                               "input",
                               "translate",
                               "rotate",
                               "frame",
                               "pivot",
                               "gain",
                               "gain_deg",
                               "target",
                               "axis",
                               "up",
                               "points",
                               "max_tilt",
                               "cone",
                               "plane",
                               "distance",
                               "box",
                               "cylinder",
                               "orientation_lock",
                               "reference",
                               "max_deg",
                               "half_angle_deg",
                               "normal",
                               "offset",
                               "min",
                               "max",
                               "radius",
                               "z_min",
                               "z_max",
                               "position",
                               "orientation",
                               "speed",
                               "rate_deg",
                               "gripper",
                               "to",
                               "when",
                               "hysteresis",
                               "hysteresis_deg",
                               "hold_s",
                               "expected_motion",
                               "axis_distance",
                               "angle",
                               "force",
                               "time",
                               "below",
                               "above",
                               "below_deg",
                               "above_deg",
                               "a",
                               "b",
                               "axis_a",
                               "axis_b",
                               "grasped",
                               "released",
                               "gain_scale"};
    return std::vector<std::string>(k.begin(), k.end());
  }();
  return keys;
}

std::string templates_dir() {
  // Beside assets/: <repo>/templates, or <prefix>/share/scstudio/templates when installed.
  return (fs::path(assets_dir()) / ".." / "templates").lexically_normal().string();
}

std::vector<std::string> shipped_template_names() { return yaml_stems(templates_dir()); }

Expected<Template> resolve_template(const std::string& name_or_path) {
  Expected<std::string> path = resolve_shipped_yaml(name_or_path, templates_dir(), "template");
  if (!path.ok()) return path.error();
  return load_template_file(path.value());
}

}  // namespace scs::sct
