#include "core/arbitration/arbitration_settings.h"

#include <cmath>

#include "core/common/yaml_reader.h"
#include "core/robot/robot_registry.h"

namespace scs::arb {

const char* annealing_variant_name(AnnealingVariant v) {
  return v == AnnealingVariant::kPrinted ? "printed" : "symmetric";
}

std::optional<AnnealingVariant> annealing_variant_from_name(std::string_view n) {
  if (n == "symmetric") return AnnealingVariant::kSymmetric;
  if (n == "printed") return AnnealingVariant::kPrinted;
  return std::nullopt;
}

const char* discretized_rule_name(DiscretizedRule r) {
  return r == DiscretizedRule::kReducesDistance ? "reduces_distance" : "optimal_action";
}

std::optional<DiscretizedRule> discretized_rule_from_name(std::string_view n) {
  if (n == "optimal_action") return DiscretizedRule::kOptimalAction;
  if (n == "reduces_distance") return DiscretizedRule::kReducesDistance;
  return std::nullopt;
}

namespace {

using Node = YAML::Node;

// One of a few names, mapped by from_name; anything else is an error naming the choices.
template <typename FromName>
auto choice(const YamlReader& r, const Node& v, const std::string& path, const char* key,
            const char* choices, FromName from_name) {
  const std::string name = r.string(v, path);
  const auto value = from_name(name);
  if (!value) r.fail(v, std::string(key) + " must be " + choices + ", got '" + name + "'", path);
  return *value;
}

class Parser {
 public:
  explicit Parser(const std::string& file) : r_(file) {}

  ArbitrationSettings parse(const Node& root) {
    ArbitrationSettings s;
    if (root.IsNull()) return s;  // an empty file: all defaults
    r_.expect_map(root, "");
    r_.check_keys(root, "", {"seed", "expertise", "annealing", "discretized", "task"});
    if (const Node n = root["seed"]) {
      const double v = r_.number(n, "seed");
      if (v < 0 || v != std::floor(v) || v > 9.0e15) {
        r_.fail(n, "seed must be a whole number >= 0", "seed");
      }
      s.seed = static_cast<std::uint64_t>(v);
    }
    if (const Node n = r_.optional_section(
            root, "expertise", {"response_threshold_s", "high", "medium", "low", "very_low"})) {
      ExpertiseSettings& e = s.expertise;
      r_.read_positive(n, "expertise", "response_threshold_s", e.response_threshold_s);
      r_.read_fraction(n, "expertise", "high", e.high);
      r_.read_fraction(n, "expertise", "medium", e.medium);
      r_.read_fraction(n, "expertise", "low", e.low);
      r_.read_fraction(n, "expertise", "very_low", e.very_low);
    }
    if (const Node n = r_.optional_section(
            root, "annealing",
            {"variant", "iterations", "initial_temperature_m", "cooling", "step_size"})) {
      AnnealingSettings& a = s.annealing;
      if (const Node v = n["variant"]) {
        a.variant = choice(r_, v, "annealing.variant", "variant", "symmetric or printed",
                           annealing_variant_from_name);
      }
      if (const Node v = n["iterations"]) {
        const double it = r_.number(v, "annealing.iterations");
        if (it < 1 || it > 100000 || it != std::floor(it)) {
          r_.fail(v, "iterations must be a whole number from 1 to 100000", "annealing.iterations");
        }
        a.iterations = static_cast<int>(it);
      }
      r_.read_positive(n, "annealing", "initial_temperature_m", a.initial_temperature_m);
      if (const Node v = n["cooling"]) {
        a.cooling = r_.number(v, "annealing.cooling");
        if (!(a.cooling > 0.0 && a.cooling <= 1.0)) {
          r_.fail(v, "cooling must lie in (0, 1], got " + v.Scalar(), "annealing.cooling");
        }
      }
      r_.read_positive(n, "annealing", "step_size", a.step_size);
    }
    if (const Node n = r_.optional_section(root, "discretized", {"rule"})) {
      if (const Node v = n["rule"]) {
        s.discretized.rule =
            choice(r_, v, "discretized.rule", "rule", "optimal_action or reduces_distance",
                   discretized_rule_from_name);
      }
    }
    if (const Node n = r_.optional_section(root, "task",
                                           {"step_m", "goal_tolerance_m", "workspace_min",
                                            "workspace_max", "step_speed_m_s", "step_timeout_s"})) {
      ReachTaskSettings& t = s.task;
      r_.read_positive(n, "task", "step_m", t.step_m);
      r_.read_positive(n, "task", "goal_tolerance_m", t.goal_tolerance_m);
      if (const Node v = n["workspace_min"])
        t.workspace_min_W = r_.vector3(v, "task.workspace_min");
      if (const Node v = n["workspace_max"])
        t.workspace_max_W = r_.vector3(v, "task.workspace_max");
      r_.read_positive(n, "task", "step_speed_m_s", t.step_speed_m_s);
      r_.read_positive(n, "task", "step_timeout_s", t.step_timeout_s);
      if (!(t.workspace_min_W.array() < t.workspace_max_W.array()).all()) {
        r_.fail(n, "workspace_min must be below workspace_max in x, y and z", "task");
      }
      if (t.goal_tolerance_m < 0.5 * std::sqrt(3.0) * t.step_m) {
        r_.fail(n["goal_tolerance_m"] ? n["goal_tolerance_m"] : n,
                "goal_tolerance_m must be at least sqrt(3)/2 step_m (" +
                    std::to_string(0.5 * std::sqrt(3.0) * t.step_m) +
                    " m), or axis steps may never reach the goal",
                "task.goal_tolerance_m");
      }
    }
    return s;
  }

 private:
  YamlReader r_;
};

}  // namespace

Expected<ArbitrationSettings> load_arbitration_settings_string(const std::string& yaml,
                                                               const std::string& source_name) {
  Expected<YAML::Node> root = load_yaml_string(yaml, source_name);
  if (!root) return root.error();
  return parse_yaml(source_name, [&] { return Parser(source_name).parse(root.value()); });
}

Expected<ArbitrationSettings> load_arbitration_settings_file(const std::string& path) {
  Expected<YAML::Node> root = load_yaml_file(path);
  if (!root) return root.error();
  return parse_yaml(path, [&] { return Parser(path).parse(root.value()); });
}

std::string shipped_arbitration_settings_path() {
  return assets_dir() + "/settings/arbitration.yaml";
}

Expected<ArbitrationSettings> load_shipped_arbitration_settings() {
  return load_arbitration_settings_file(shipped_arbitration_settings_path());
}

}  // namespace scs::arb
