#include "core/sct/sct_template.h"

#include <deque>
#include <map>

namespace scs::sct {
namespace {

bool same(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return a.matrix() == b.matrix();
}

}  // namespace

// Eigen's Isometry has no operator==, so these are spelt out; lines are not compared
// (a template saved and loaded again is the same template).
bool FrameDef::operator==(const FrameDef& o) const {
  return name == o.name && parent == o.parent && same(X_PF, o.X_PF);
}
bool AxisMapping::operator==(const AxisMapping& o) const {
  return input == o.input && kind == o.kind && axis == o.axis && frame == o.frame &&
         pivot == o.pivot && gain == o.gain;
}
bool OrientTowards::operator==(const OrientTowards& o) const {
  return target == o.target && axis == o.axis && up == o.up;
}
bool PathMapping::operator==(const PathMapping& o) const {
  return input == o.input && frame == o.frame && points == o.points && gain == o.gain;
}
bool InputMapping::operator==(const InputMapping& o) const {
  return controlled == o.controlled && axes == o.axes && orient == o.orient && path == o.path;
}
bool MaxTilt::operator==(const MaxTilt& o) const {
  return axis == o.axis && reference == o.reference && max_angle_rad == o.max_angle_rad;
}
bool Cone::operator==(const Cone& o) const {
  return frame == o.frame && axis == o.axis && half_angle_rad == o.half_angle_rad;
}
bool Plane::operator==(const Plane& o) const {
  return frame == o.frame && normal == o.normal && offset_m == o.offset_m;
}
bool DistanceBounds::operator==(const DistanceBounds& o) const {
  return frame == o.frame && min_m == o.min_m && max_m == o.max_m;
}
bool Box::operator==(const Box& o) const {
  return frame == o.frame && min == o.min && max == o.max;
}
bool Cylinder::operator==(const Cylinder& o) const {
  return frame == o.frame && radius_m == o.radius_m && z_min_m == o.z_min_m && z_max_m == o.z_max_m;
}
bool OrientationLock::operator==(const OrientationLock& o) const {
  return frame == o.frame && R_FC.has_value() == o.R_FC.has_value() && (!R_FC || *R_FC == *o.R_FC);
}
bool ActiveConstraint::operator==(const ActiveConstraint& o) const {
  return name == o.name && shape == o.shape;
}
bool Metric::operator==(const Metric& o) const {
  return kind == o.kind && a == o.a && b == o.b && frame == o.frame && axis == o.axis &&
         axis_b == o.axis_b && object == o.object;
}
bool Transition::operator==(const Transition& o) const {
  return to == o.to && metric == o.metric && when == o.when && threshold == o.threshold &&
         hysteresis == o.hysteresis && hold_s == o.hold_s && expected_motion == o.expected_motion;
}
bool AutoMotion::operator==(const AutoMotion& o) const {
  return target == o.target && same(X_target_goal, o.X_target_goal) && position == o.position &&
         orientation == o.orientation && speed_m_s == o.speed_m_s && rate_rad_s == o.rate_rad_s;
}
bool State::operator==(const State& o) const {
  return name == o.name && description == o.description && mapping == o.mapping &&
         constraints == o.constraints && auto_motion == o.auto_motion &&
         on_enter_gripper == o.on_enter_gripper && transitions == o.transitions;
}
bool RobotOverride::operator==(const RobotOverride& o) const {
  if (gain_scale != o.gain_scale || frame_offsets.size() != o.frame_offsets.size()) return false;
  for (const auto& [name, X] : frame_offsets) {
    const auto it = o.frame_offsets.find(name);
    if (it == o.frame_offsets.end() || !same(X, it->second)) return false;
  }
  return true;
}
bool Template::operator==(const Template& o) const {
  return name == o.name && description == o.description && objects == o.objects &&
         frames == o.frames && states == o.states && initial == o.initial && goal == o.goal &&
         overrides == o.overrides && automaton == o.automaton;
}

int Template::state_index(const std::string& state_name) const {
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (states[i].name == state_name) return static_cast<int>(i);
  }
  return -1;
}

int Template::transitions_to_goal() const {
  std::map<std::string, int> depth{{initial, 0}};
  std::deque<std::string> todo{initial};
  while (!todo.empty()) {
    const std::string s = todo.front();
    todo.pop_front();
    if (s == goal) return depth[s];
    const int i = state_index(s);
    if (i < 0) continue;
    for (const Transition& tr : states[static_cast<std::size_t>(i)].transitions) {
      if (depth.emplace(tr.to, depth[s] + 1).second) todo.push_back(tr.to);
    }
  }
  return -1;
}

const FrameDef* Template::frame(const std::string& frame_name) const {
  for (const FrameDef& f : frames) {
    if (f.name == frame_name) return &f;
  }
  return nullptr;
}

}  // namespace scs::sct
