#pragma once
// A Shared Control Template (sct-integrated-autonomy §III): a finite state machine whose
// states each map the user command x in R^3 to task-relevant end-effector motions (input
// mapping, IM), limit them (active constraints, AC), and leave through transitions that
// fire on a metric between frames of interest. Plain data: loaded from YAML
// (core/sct/sct_yaml.h, docs/sct-yaml.md), run by the engine (core/sct/sct_engine.h).
//
// Units inside are SI and radians; the YAML states degrees where it takes angles.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace scs::sct {

// Names every template may use without defining them.
inline constexpr const char* kWorldFrame = "world";
inline constexpr const char* kBaseFrame = "base";  // robot base
inline constexpr const char* kTcpFrame = "tcp";    // the end-effector's tool centre point
// Any scene object is a frame too, by its scene name ("bottle", "mug", "drawer").

// A frame of interest fixed to a parent frame: "bottle_tip" = bottle + [0, 0, 0.24].
struct FrameDef {
  std::string name;
  std::string parent;
  Eigen::Isometry3d X_PF = Eigen::Isometry3d::Identity();
  int line = 0;  // where it was defined (0 = not from a file), for messages
  bool operator==(const FrameDef& o) const;
};

// --- input mappings ------------------------------------------------------------------------

enum class MotionKind { kTranslate, kRotate };

// One command component x_i drives one motion of the controlled frame.
struct AxisMapping {
  int input = 0;  // 0, 1, 2 for x1, x2, x3
  MotionKind kind = MotionKind::kTranslate;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit vector, in `frame`
  std::string frame = kWorldFrame;                  // the frame the axis is expressed in
  // Rotations turn about this frame's origin ("" = the controlled frame's own origin):
  // rotating about the mug with the bottle in hand orbits the bottle around the mug.
  std::string pivot;
  double gain = 0.1;  // m/s or rad/s at |x_i| = 1
  bool operator==(const AxisMapping& o) const;
};

// While the controlled frame moves, its `axis` (in the controlled frame) keeps pointing at
// `target`, with `up` (world) as the roll reference: the hand turns towards the object as
// it approaches (Fig. 5). The orientation is a function of the position, exactly.
struct OrientTowards {
  std::string target;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // in the controlled frame
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();    // in world
  bool operator==(const OrientTowards& o) const;
};

// 1-D motion along a polyline (points in `frame`), driven by x_{input}.
struct PathMapping {
  int input = 0;
  std::string frame = kWorldFrame;
  std::vector<Eigen::Vector3d> points;  // at least 2
  double gain = 0.1;                    // m/s along the path at |x_i| = 1
  bool operator==(const PathMapping& o) const;
};

struct InputMapping {
  // The frame the command moves: the TCP, or a frame rigidly attached to it (a frame of the
  // grasped object, such as the bottle's tip). The TCP follows rigidly.
  std::string controlled = kTcpFrame;
  std::vector<AxisMapping> axes;
  std::optional<OrientTowards> orient;
  std::optional<PathMapping> path;
  bool operator==(const InputMapping& o) const;
};

// --- active constraints: projections applied after the mapping (eq. 2) ----------------------

// The angle between the controlled frame's `axis` and world `reference` stays <= max_angle
// (pouring: the bottle never tilts past the spill angle).
struct MaxTilt {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       // in the controlled frame
  Eigen::Vector3d reference = Eigen::Vector3d::UnitZ();  // in world
  double max_angle_rad = 0.0;
  bool operator==(const MaxTilt& o) const;
};

// The controlled frame's origin stays inside a cone: apex at `frame`'s origin, axis in
// `frame`, half-angle.
struct Cone {
  std::string frame;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double half_angle_rad = 0.0;
  bool operator==(const Cone& o) const;
};

// The origin stays on the side of a plane that `normal` points to: n . (p - p_F) >= offset.
struct Plane {
  std::string frame;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // in `frame`
  double offset_m = 0.0;
  bool operator==(const Plane& o) const;
};

// min <= |p - p_F| <= max.
struct DistanceBounds {
  std::string frame;
  double min_m = 0.0;
  double max_m = 1e9;
  bool operator==(const DistanceBounds& o) const;
};

// Axis-aligned box in `frame`.
struct Box {
  std::string frame;
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool operator==(const Box& o) const;
};

// Cylinder around `frame`'s z-axis: radius, and z in [z_min, z_max].
struct Cylinder {
  std::string frame;
  double radius_m = 0.0;
  double z_min_m = 0.0;
  double z_max_m = 0.0;
  bool operator==(const Cylinder& o) const;
};

// The controlled frame's orientation relative to `frame` stays as it was on entering the
// state (or as given).
struct OrientationLock {
  std::string frame = kWorldFrame;
  std::optional<Eigen::Matrix3d> R_FC;  // unset: captured on entering the state
  bool operator==(const OrientationLock& o) const;
};

using ConstraintShape =
    std::variant<MaxTilt, Cone, Plane, DistanceBounds, Box, Cylinder, OrientationLock>;

struct ActiveConstraint {
  std::string name;  // for messages and the UI ("max tilt")
  ConstraintShape shape;
  int line = 0;
  bool operator==(const ActiveConstraint& o) const;
};

// --- transitions ---------------------------------------------------------------------------

enum class MetricKind {
  kDistance,      // |p_b - p_a|
  kAxisDistance,  // (p_b - p_a) . axis, axis in `frame` (vertical distance: world z)
  kAngle,         // angle between axis_a (in a) and axis_b (in b)
  kForce,         // force along `axis` (world), from the wrench at the TCP
  kGripper,       // 1 if `object` is grasped ("" = anything), else 0
  kTime,          // seconds since entering the state
};

struct Metric {
  MetricKind kind = MetricKind::kDistance;
  std::string a = kTcpFrame, b;
  std::string frame = kWorldFrame;                    // kAxisDistance's axis frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();    // kAxisDistance, kForce; kAngle: axis_a
  Eigen::Vector3d axis_b = Eigen::Vector3d::UnitZ();  // kAngle
  std::string object;                                 // kGripper
  bool operator==(const Metric& o) const;
};

enum class Comparison { kBelow, kAbove };

struct Transition {
  std::string to;
  Metric metric;
  Comparison when = Comparison::kBelow;
  double threshold = 0.0;   // SI / radians
  double hysteresis = 0.0;  // a transition back needs the metric this far past the threshold
  // The condition must hold this long without a break before the transition fires: a
  // force threshold must not fire on the jolt of a motion starting.
  double hold_s = 0.0;
  // kForce transitions: the direction the controlled frame should move to produce the
  // expected force (the automaton's loss is the angle to it). Default: -axis.
  std::optional<Eigen::Vector3d> expected_motion;
  int line = 0;
  bool operator==(const Transition& o) const;
};

// --- states ------------------------------------------------------------------------------

// A motion the robot makes by itself on entering a state, with the user input silenced
// until it is done: move the controlled frame to a pose relative to `target` (orient the
// hand towards the object, lift by 5 cm, ...), at limited speed.
struct AutoMotion {
  std::string target;  // frame
  Eigen::Isometry3d X_target_goal = Eigen::Isometry3d::Identity();
  // Which parts of the goal matter: a position-only motion keeps the orientation.
  bool position = true;
  bool orientation = true;
  double speed_m_s = 0.05;
  double rate_rad_s = 0.5;
  bool operator==(const AutoMotion& o) const;
};

enum class GripperAction { kNone, kOpen, kClose };

struct State {
  std::string name;
  std::string description;
  InputMapping mapping;
  std::vector<ActiveConstraint> constraints;
  std::optional<AutoMotion> auto_motion;
  GripperAction on_enter_gripper = GripperAction::kNone;
  std::vector<Transition> transitions;
  int line = 0;
  bool operator==(const State& o) const;
};

// Robot-specific parameters, only where a robot needs them (sct §III: the template is in
// task space and object frames, so it runs unchanged on every robot otherwise).
struct RobotOverride {
  double gain_scale = 1.0;                                 // all IM gains
  std::map<std::string, Eigen::Isometry3d> frame_offsets;  // replaces a FrameDef's X_PF
  bool operator==(const RobotOverride& o) const;
};

// The automaton's parameters for this template (sct-integrated-autonomy Alg. 1); unset
// ones keep SciaOptions' defaults.
struct AutomatonParams {
  std::optional<int> n_samples;   // n
  std::optional<double> gamma;    // scale of the issued command, (0, 1]
  std::optional<double> p_elite;  // elite fraction, (0, 1)
  bool operator==(const AutomatonParams& o) const = default;
};

struct Template {
  std::string name;
  std::string description;
  std::string source;  // file it came from
  // Scene objects the template refers to (frames by their scene names); a scene without
  // one of them cannot run the template.
  std::vector<std::string> objects;
  std::vector<FrameDef> frames;
  std::vector<State> states;
  std::string initial;
  std::string goal;
  std::map<std::string, RobotOverride> overrides;  // by robot id
  AutomatonParams automaton;
  bool operator==(const Template& o) const;  // `source` and `line`s not compared

  [[nodiscard]] int state_index(const std::string& name) const;  // -1 if none
  [[nodiscard]] const FrameDef* frame(const std::string& name) const;
  // Fewest transitions from `initial` to `goal` (breadth first); -1 if there is no way
  // (the loader refuses such a template, so only a hand-built one gives -1).
  [[nodiscard]] int transitions_to_goal() const;
};

}  // namespace scs::sct
