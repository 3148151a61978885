#include "core/adaptive_dof/adaptive_dof_settings.h"

#include <cmath>

#include "core/common/yaml_reader.h"
#include "core/robot/robot_registry.h"

namespace scs::adof {
namespace {

using Node = YAML::Node;

class Parser {
 public:
  explicit Parser(const std::string& file) : r_(file) {}

  AdaptiveDofSettings parse(const Node& root) {
    AdaptiveDofSettings s;
    if (root.IsNull()) return s;  // an empty file: all defaults
    r_.expect_map(root, "");
    r_.check_keys(root, "",
                  {"dofs", "metric", "continuity", "look_around", "forward", "grasp",
                   "rotate_upright", "liftoff", "approach_object", "approach_home"});
    if (const Node n = root["dofs"]) {
      const double v = r_.number(n, "dofs");
      if (v != std::floor(v) || v < 1 || v > kMaxSuggestedDofs) {
        r_.fail(n, "dofs must be a whole number from 1 to " + std::to_string(kMaxSuggestedDofs),
                "dofs");
      }
      s.dof_count = static_cast<int>(v);
    }
    if (const Node n =
            r_.optional_section(root, "metric", {"rotation_length_m", "gripper_length_m"})) {
      r_.read_positive(n, "metric", "rotation_length_m", s.metric.rotation_length_m);
      r_.read_positive(n, "metric", "gripper_length_m", s.metric.gripper_length_m);
    }
    if (const Node n = r_.optional_section(root, "continuity", {"min_overlap"})) {
      r_.read_fraction(n, "continuity", "min_overlap", s.continuity.min_overlap);
    }
    if (const Node n = r_.optional_section(root, "look_around", {"weight"})) {
      r_.read_non_negative(n, "look_around", "weight", s.look_around.weight);
    }
    if (const Node n = r_.optional_section(root, "forward", {"weight"})) {
      r_.read_non_negative(n, "forward", "weight", s.forward.weight);
    }
    if (const Node n =
            r_.optional_section(root, "grasp", {"close_weight_per_pixel", "open_weight_per_s_m"})) {
      r_.read_non_negative(n, "grasp", "close_weight_per_pixel", s.grasp.close_weight_per_pixel);
      r_.read_non_negative(n, "grasp", "open_weight_per_s_m", s.grasp.open_weight_per_s_m);
    }
    if (const Node n =
            r_.optional_section(root, "rotate_upright", {"weight_per_rad", "x_E_along_vertical"})) {
      r_.read_non_negative(n, "rotate_upright", "weight_per_rad", s.rotate_upright.weight_per_rad);
      if (const Node v = n["x_E_along_vertical"]) {
        const std::string path = "rotate_upright.x_E_along_vertical";
        const double x = r_.number(v, path);
        if (x != 1.0 && x != -1.0) r_.fail(v, "x_E_along_vertical must be 1 or -1", path);
        s.rotate_upright.x_E_along_vertical = static_cast<int>(x);
      }
    }
    if (const Node n = r_.optional_section(
            root, "liftoff", {"weight", "decay_time_s", "decay_distance_m", "base_gain"})) {
      r_.read_non_negative(n, "liftoff", "weight", s.liftoff.weight);
      r_.read_positive(n, "liftoff", "decay_time_s", s.liftoff.decay_time_s);
      r_.read_positive(n, "liftoff", "decay_distance_m", s.liftoff.decay_distance_m);
      r_.read_non_negative(n, "liftoff", "base_gain", s.liftoff.base_gain);
    }
    if (const Node n =
            r_.optional_section(root, "approach_object",
                                {"reach_m", "rho_deg", "f_rho", "forget_time_s", "weight_scale"})) {
      ApproachObjectSettings& a = s.approach_object;
      r_.read_positive(n, "approach_object", "reach_m", a.reach_m);
      if (const Node v = n["rho_deg"]) {
        const std::string path = "approach_object.rho_deg";
        const double deg = r_.number(v, path);
        if (deg < 0.0 || deg > 180.0) r_.fail(v, "rho_deg must lie in [0, 180]", path);
        a.rho_rad = deg * kRadPerDeg;  // the same expression as the default: equal bits
      }
      r_.read_fraction(n, "approach_object", "f_rho", a.f_rho);
      r_.read_positive(n, "approach_object", "forget_time_s", a.forget_time_s);
      r_.read_non_negative(n, "approach_object", "weight_scale", a.weight_scale);
    }
    if (const Node n = r_.optional_section(root, "approach_home", {"weight_scale"})) {
      r_.read_non_negative(n, "approach_home", "weight_scale", s.approach_home.weight_scale);
    }
    return s;
  }

 private:
  YamlReader r_;
};

}  // namespace

Expected<AdaptiveDofSettings> load_adaptive_dof_settings_string(const std::string& yaml,
                                                                const std::string& source_name) {
  Expected<YAML::Node> root = load_yaml_string(yaml, source_name);
  if (!root) return root.error();
  return parse_yaml(source_name, [&] { return Parser(source_name).parse(root.value()); });
}

Expected<AdaptiveDofSettings> load_adaptive_dof_settings_file(const std::string& path) {
  Expected<YAML::Node> root = load_yaml_file(path);
  if (!root) return root.error();
  return parse_yaml(path, [&] { return Parser(path).parse(root.value()); });
}

std::string shipped_adaptive_dof_settings_path() {
  return assets_dir() + "/settings/adaptive_dof.yaml";
}

Expected<AdaptiveDofSettings> load_shipped_adaptive_dof_settings() {
  return load_adaptive_dof_settings_file(shipped_adaptive_dof_settings_path());
}

}  // namespace scs::adof
