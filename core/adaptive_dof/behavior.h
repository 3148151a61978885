#pragma once
// A behavior of adaptive-dof-heuristic-behaviors §3.1: for a situation it returns weighted
// sigma-point sets (Q_b, omega_b), eqs. (1)-(4), in the motion space of motion.h (velocities
// in the end-effector frame E). Behaviors are stateless: everything they read is in
// DofSituation, which is plain data (perception fills the targets, the controller the rest).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <initializer_list>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/adaptive_dof/motion.h"

namespace scs::adof {

// A remembered graspable object (§4.2 "Perception").
struct DofTarget {
  int id = 0;
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();
  double t_since_seen_s = 0.0;  // t_o: 0 while in view
};

// What the behaviors see of one tick, Z_{1:t} of eq. (1).
struct DofSituation {
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();  // E's z: the pointing axis
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // robot base
  Eigen::Vector3d vertical_W = Eigen::Vector3d::UnitZ();   // unit, pointing up
  bool holding = false;                                    // an object is grasped
  double t_standstill_s = 0.0;            // t_s: time since the end-effector last moved
  double d_since_grasp_m = 0.0;           // d_g: distance travelled since grasping
  double t_since_grasp_s = 0.0;           // t_g: time since grasping
  int close_pixels = 0;                   // px: close depth pixels between the fingers
  std::optional<Eigen::Isometry3d> X_WH;  // the Home pose, if the scene has one
  // The direction in E that points up when the hand is upright (Rotate Upright, eq. 24).
  // Unset: the paper's hand, E's x along RotateUprightSettings::x_E_along_vertical. A hand
  // whose tool z points down at home (the shipped Panda and Jaco) sets it from its home
  // pose (-z), so "upright" is the way the hand is held at home.
  std::optional<Eigen::Vector3d> up_E;
  std::vector<DofTarget> targets;  // remembered objects
};

enum class BehaviorKind : int {
  kLookAround,
  kForward,
  kGrasp,
  kRotateUpright,
  kLiftoff,
  kApproachHome,
  kApproachObject,
};
inline constexpr int kBehaviorKindCount = 7;
[[nodiscard]] std::string_view behavior_name(BehaviorKind kind);  // "Look Around", ...

// Which part of a behavior a set is: Approach Object/Home give their rotation lambda(o) and
// translation v_{EE<-o} separate weights (eq. (27)), so each is a set of its own.
enum class SigmaPart : int { kWhole, kRotation, kTranslation };

// One weighted set: points [begin, begin + count) of SigmaPointSets::points().
struct SigmaSet {
  BehaviorKind behavior = BehaviorKind::kLookAround;
  SigmaPart part = SigmaPart::kWhole;
  int target_id = -1;   // Approach Object: DofTarget::id
  double weight = 0.0;  // omega_b >= 0
  int begin = 0;
  int count = 0;
};

// All sets of one tick, in one buffer that keeps its capacity across ticks (no allocation
// per update once it has grown to the scene's number of targets).
class SigmaPointSets {
 public:
  SigmaPointSets() { reserve(16); }
  void reserve(int max_targets) {
    sets_.reserve(8 + 2 * static_cast<std::size_t>(max_targets));
    points_.reserve(12 + 2 * static_cast<std::size_t>(max_targets));
  }
  void clear() {
    sets_.clear();
    points_.clear();
  }
  // Adds Q_b with weight omega (negative or non-finite weights count as 0).
  void add(BehaviorKind behavior, SigmaPart part, int target_id, double weight,
           std::initializer_list<Motion> points) {
    add(behavior, part, target_id, weight, std::span<const Motion>(points.begin(), points.size()));
  }
  void add(BehaviorKind behavior, SigmaPart part, int target_id, double weight,
           std::span<const Motion> points) {
    SigmaSet s;
    s.behavior = behavior;
    s.part = part;
    s.target_id = target_id;
    s.weight = weight > 0.0 && weight < kHuge ? weight : 0.0;
    s.begin = static_cast<int>(points_.size());
    s.count = static_cast<int>(points.size());
    points_.insert(points_.end(), points.begin(), points.end());
    sets_.push_back(s);
  }
  [[nodiscard]] const std::vector<SigmaSet>& sets() const { return sets_; }
  [[nodiscard]] const std::vector<Motion>& points() const { return points_; }
  [[nodiscard]] const Motion& point(const SigmaSet& s, int i) const { return points_[s.begin + i]; }

 private:
  static constexpr double kHuge = 1e300;
  std::vector<SigmaSet> sets_;
  std::vector<Motion> points_;  // 7 doubles: not a vectorised type, no aligned allocator
};

class Behavior {
 public:
  virtual ~Behavior() = default;
  [[nodiscard]] virtual BehaviorKind kind() const = 0;
  // Appends this behavior's sets (Q_b, omega_b) for `situation` to `out`.
  virtual void evaluate(const DofSituation& situation, SigmaPointSets& out) const = 0;
};

}  // namespace scs::adof
