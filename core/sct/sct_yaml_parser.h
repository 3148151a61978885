#pragma once
// The template reader: one Parser collects every error of a file instead of stopping at
// the first. Its methods are in sct_yaml_read.cpp (the template, frames, states, input
// mappings) and sct_yaml_read_rules.cpp (constraints, transitions, conditions, robot
// overrides). Only those files and sct_yaml.cpp include this.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <deque>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>

#include "core/common/yaml_reader.h"
#include "core/sct/sct_yaml.h"
#include "core/sct/sct_yaml_units.h"

namespace scs::sct::yaml_detail {

using Node = YAML::Node;

// --- names (reader)
// -------------------------------------------------------------------------------

constexpr const char* kBuiltinFrames[] = {kWorldFrame, kBaseFrame, kTcpFrame};
constexpr const char* kShapeKeys[] = {"max_tilt", "cone",     "plane",           "distance",
                                      "box",      "cylinder", "orientation_lock"};
constexpr const char* kMetricKeys[] = {"distance", "axis_distance", "angle",
                                       "force",    "gripper",       "time"};

inline bool is_builtin(const std::string& name) {
  return std::any_of(std::begin(kBuiltinFrames), std::end(kBuiltinFrames),
                     [&](const char* b) { return name == b; });
}

inline bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

inline std::string join(const std::string& path, const std::string& key) {
  return YamlReader::join(path, key);
}
inline std::string index(const std::string& path, std::size_t i) {
  return YamlReader::index(path, i);
}

// The keys of `map` that are among `wanted`, in file order (the key order does not matter).
template <std::size_t N>
std::vector<std::string> keys_among(const Node& map, const char* const (&wanted)[N]) {
  std::vector<std::string> found;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string k = it->first.Scalar();
    if (std::any_of(std::begin(wanted), std::end(wanted), [&](const char* w) { return k == w; }) &&
        !contains(found, k)) {
      found.push_back(k);
    }
  }
  return found;
}

// Reads one template, collecting every error instead of stopping at the first (the
// approach of core/input/bindings.cpp): each independent part runs in guarded().
class Parser {
 public:
  Parser(const YamlReader& r, std::vector<Diagnostic>& errors) : r_(r), errors_(errors) {}

  Template parse(const Node& root);

 private:
  // Runs `f`, turning its error into a collected one. True if `f` succeeded.
  bool guarded(const std::function<void()>& f);

  // Collects unknown/duplicate keys of `map`; `hints` replace the "unknown key" message
  // for keys that are a known mistake (an angle without _deg). Returns how many.
  std::size_t keys(const Node& map, const std::string& path,
                   std::initializer_list<const char*> allowed,
                   std::initializer_list<std::pair<const char*, const char*>> hints = {});

  // Fails at `key` of `map` (the key itself, not its value).
  [[noreturn]] void fail_key(const Node& map, const std::string& key, const std::string& message,
                             const std::string& path) const;

  void expect_list(const Node& node, const std::string& path) const;

  // A map, or nothing at all (`time: {}` and `time:` alike).
  void expect_map_or_null(const Node& node, const std::string& path) const;

  // A non-zero 3-vector, normalised.
  Eigen::Vector3d direction(const Node& node, const std::string& path) const;

  Eigen::Vector3d optional_direction(const Node& map, const char* key, const std::string& path,
                                     const Eigen::Vector3d& fallback) const;

  double number_at_least(const Node& node, const std::string& path, double min,
                         const std::string& what) const;

  // --- the automaton's parameters ----------------------------------------------------------

  void automaton(const Node& node, AutomatonParams& a);

  // --- objects and frames ------------------------------------------------------------------

  std::vector<std::string> objects(const Node& node);

  // The entries of a map of named things (frames:, states:), in file order: a name must be
  // a plain, non-empty scalar, given once; `check(key, name)` may fail it for more reasons.
  // Every readable name goes into `names`, also those whose entry fails later.
  std::vector<std::pair<Node, Node>> named_entries(
      const Node& node, const std::string& path, const std::string& noun,
      std::vector<std::string>& names,
      const std::function<void(const Node&, const std::string&)>& check = {});

  void frames(const Node& node, Template& t);

  bool is_frame(const std::string& name) const;

  std::string unknown_frame(const std::string& name) const;

  // A frame name that exists: builtin, an object or a `frames:` entry.
  std::string frame_ref(const Node& node, const std::string& path) const;

  std::string optional_frame(const Node& map, const char* key, const std::string& path,
                             const std::string& fallback) const;

  std::string object_ref(const Node& node, const std::string& path) const;

  // --- states ------------------------------------------------------------------------------

  void states(const Node& node, Template& t);

  std::string state_ref(const Node& node, const std::string& path, bool check) const;

  void state(const Node& node, const std::string& path, State& s);

  // --- input mapping -----------------------------------------------------------------------

  int input(const Node& node, const std::string& path) const;

  InputMapping mapping(const Node& node, const std::string& path);

  AxisMapping axis(const Node& node, const std::string& path);

  OrientTowards orient_towards(const Node& node, const std::string& path);

  PathMapping path_mapping(const Node& node, const std::string& path);

  // --- active constraints ------------------------------------------------------------------

  std::optional<ActiveConstraint> constraint(const Node& node, const std::string& path);

  // --- auto motion, gripper ----------------------------------------------------------------

  AutoMotion auto_motion(const Node& node, const std::string& path);

  GripperAction on_enter(const Node& node, const std::string& path);

  // --- transitions -------------------------------------------------------------------------

  void transitions(const Node& list, const std::string& path, State& s);

  void hysteresis(const Node& node, const std::string& path, bool angle, Transition& tr);

  void when(const Node& node, const std::string& path, Transition& tr);

  void check_reachable(const Template& t, const Node& goal) const;

  // --- robot overrides ---------------------------------------------------------------------

  void robots(const Node& node, Template& t);

  void override_frames(const Node& node, const std::string& path, const Template& t,
                       RobotOverride& o);

  const YamlReader& r_;
  std::vector<Diagnostic>& errors_;
  std::vector<std::string> objects_;
  std::vector<std::string> frame_names_;  // every `frames:` name, read or not
  std::vector<std::string> state_names_;
  std::map<std::string, std::vector<std::string>> edges_;  // state -> transition targets
  bool objects_known_ = true;
  bool frames_known_ = true;  // false: frame references cannot be checked
  bool graph_incomplete_ = false;
};

}  // namespace scs::sct::yaml_detail
