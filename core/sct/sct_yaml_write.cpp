#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>

#include "core/sct/sct_yaml.h"
#include "core/sct/sct_yaml_units.h"

// Writing a template back as YAML that loads equal (angles in degrees that map back to the
// same radians bit for bit).

namespace scs::sct {
using namespace yaml_detail;
namespace {

void emit_vector(YAML::Emitter& out, const Eigen::Vector3d& v) {
  out << YAML::Flow << YAML::BeginSeq << num(v.x()) << num(v.y()) << num(v.z()) << YAML::EndSeq;
}

void key_vector(YAML::Emitter& out, const char* key, const Eigen::Vector3d& v) {
  out << YAML::Key << key << YAML::Value;
  emit_vector(out, v);
}

void key_number(YAML::Emitter& out, const char* key, double v) {
  out << YAML::Key << key << YAML::Value << num(v);
}

void key_degrees(YAML::Emitter& out, const char* key, double rad) {
  out << YAML::Key << key << YAML::Value << num(degrees_of(rad));
}

void key_rpy(YAML::Emitter& out, const Eigen::Matrix3d& R) {
  key_vector(out, "rpy_deg", rpy_degrees_of(R));
}

void emit_metric_when(YAML::Emitter& out, const Transition& tr) {
  const Metric& m = tr.metric;
  out << YAML::Flow << YAML::BeginMap;
  switch (m.kind) {
    case MetricKind::kDistance:
      out << YAML::Key << "distance" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
          << "a" << YAML::Value << m.a << YAML::Key << "b" << YAML::Value << m.b << YAML::EndMap;
      break;
    case MetricKind::kAxisDistance:
      out << YAML::Key << "axis_distance" << YAML::Value << YAML::Flow << YAML::BeginMap
          << YAML::Key << "a" << YAML::Value << m.a << YAML::Key << "b" << YAML::Value << m.b;
      key_vector(out, "axis", m.axis);
      out << YAML::Key << "frame" << YAML::Value << m.frame << YAML::EndMap;
      break;
    case MetricKind::kAngle:
      out << YAML::Key << "angle" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "a"
          << YAML::Value << m.a;
      key_vector(out, "axis_a", m.axis);
      out << YAML::Key << "b" << YAML::Value << m.b;
      key_vector(out, "axis_b", m.axis_b);
      out << YAML::EndMap;
      break;
    case MetricKind::kForce:
      out << YAML::Key << "force" << YAML::Value << YAML::Flow << YAML::BeginMap;
      key_vector(out, "axis", m.axis);
      out << YAML::EndMap;
      break;
    case MetricKind::kGripper:
      out << YAML::Key << "gripper" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
          << (tr.when == Comparison::kAbove ? "grasped" : "released") << YAML::Value;
      if (m.object.empty()) {
        out << true;
      } else {
        out << m.object;
      }
      out << YAML::EndMap << YAML::EndMap;
      return;
    case MetricKind::kTime:
      out << YAML::Key << "time" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::EndMap;
      break;
  }
  const bool below = tr.when == Comparison::kBelow;
  if (m.kind == MetricKind::kAngle) {
    key_degrees(out, below ? "below_deg" : "above_deg", tr.threshold);
  } else {
    key_number(out, below ? "below" : "above", tr.threshold);
  }
  out << YAML::EndMap;
}

void emit_constraint(YAML::Emitter& out, const ActiveConstraint& c) {
  out << YAML::Flow << YAML::BeginMap;
  std::string default_name;
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, MaxTilt>) {
          default_name = "max tilt";
          out << YAML::Key << "max_tilt" << YAML::Value << YAML::Flow << YAML::BeginMap;
          key_vector(out, "axis", s.axis);
          key_vector(out, "reference", s.reference);
          key_degrees(out, "max_deg", s.max_angle_rad);
        } else if constexpr (std::is_same_v<T, Cone>) {
          default_name = "cone";
          out << YAML::Key << "cone" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
              << "frame" << YAML::Value << s.frame;
          key_vector(out, "axis", s.axis);
          key_degrees(out, "half_angle_deg", s.half_angle_rad);
        } else if constexpr (std::is_same_v<T, Plane>) {
          default_name = "plane";
          out << YAML::Key << "plane" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
              << "frame" << YAML::Value << s.frame;
          key_vector(out, "normal", s.normal);
          key_number(out, "offset", s.offset_m);
        } else if constexpr (std::is_same_v<T, DistanceBounds>) {
          default_name = "distance";
          out << YAML::Key << "distance" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
              << "frame" << YAML::Value << s.frame;
          key_number(out, "min", s.min_m);
          if (s.max_m != DistanceBounds{}.max_m) key_number(out, "max", s.max_m);
        } else if constexpr (std::is_same_v<T, Box>) {
          default_name = "box";
          out << YAML::Key << "box" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
              << "frame" << YAML::Value << s.frame;
          key_vector(out, "min", s.min);
          key_vector(out, "max", s.max);
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          default_name = "cylinder";
          out << YAML::Key << "cylinder" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
              << "frame" << YAML::Value << s.frame;
          key_number(out, "radius", s.radius_m);
          key_number(out, "z_min", s.z_min_m);
          key_number(out, "z_max", s.z_max_m);
        } else {
          static_assert(std::is_same_v<T, OrientationLock>);
          default_name = "orientation lock";
          out << YAML::Key << "orientation_lock" << YAML::Value << YAML::Flow << YAML::BeginMap
              << YAML::Key << "frame" << YAML::Value << s.frame;
          if (s.R_FC) key_rpy(out, *s.R_FC);
        }
        out << YAML::EndMap;
      },
      c.shape);
  if (c.name != default_name) out << YAML::Key << "name" << YAML::Value << c.name;
  out << YAML::EndMap;
}

void emit_pose(YAML::Emitter& out, const Eigen::Isometry3d& X) {
  key_vector(out, "xyz", X.translation());
  if (X.linear() != Eigen::Matrix3d::Identity()) key_rpy(out, X.linear());
}

void emit_mapping(YAML::Emitter& out, const InputMapping& m) {
  out << YAML::Key << "mapping" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "controlled" << YAML::Value << m.controlled;
  if (!m.axes.empty()) {
    out << YAML::Key << "axes" << YAML::Value << YAML::BeginSeq;
    for (const AxisMapping& a : m.axes) {
      const bool translate = a.kind == MotionKind::kTranslate;
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "input" << YAML::Value
          << input_name(a.input);
      key_vector(out, translate ? "translate" : "rotate", a.axis);
      out << YAML::Key << "frame" << YAML::Value << a.frame;
      if (!a.pivot.empty()) out << YAML::Key << "pivot" << YAML::Value << a.pivot;
      if (translate) {
        key_number(out, "gain", a.gain);
      } else {
        key_degrees(out, "gain_deg", a.gain);
      }
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (m.orient) {
    out << YAML::Key << "orient_towards" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "target" << YAML::Value << m.orient->target;
    key_vector(out, "axis", m.orient->axis);
    key_vector(out, "up", m.orient->up);
    out << YAML::EndMap;
  }
  if (m.path) {
    out << YAML::Key << "path" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "input" << YAML::Value << input_name(m.path->input) << YAML::Key << "frame"
        << YAML::Value << m.path->frame << YAML::Key << "points" << YAML::Value << YAML::Flow
        << YAML::BeginSeq;
    for (const Eigen::Vector3d& p : m.path->points) emit_vector(out, p);
    out << YAML::EndSeq;
    key_number(out, "gain", m.path->gain);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

void emit_state(YAML::Emitter& out, const State& s) {
  State empty;
  empty.name = s.name;
  out << YAML::Key << s.name << YAML::Value;
  if (s == empty) {
    out << YAML::Flow << YAML::BeginMap << YAML::EndMap;
    return;
  }
  out << YAML::BeginMap;
  if (!s.description.empty()) out << YAML::Key << "description" << YAML::Value << s.description;
  if (!(s.mapping == InputMapping{})) emit_mapping(out, s.mapping);
  if (!s.constraints.empty()) {
    out << YAML::Key << "constraints" << YAML::Value << YAML::BeginSeq;
    for (const ActiveConstraint& c : s.constraints) emit_constraint(out, c);
    out << YAML::EndSeq;
  }
  if (s.auto_motion) {
    const AutoMotion& a = *s.auto_motion;
    out << YAML::Key << "auto_motion" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "target" << YAML::Value << a.target;
    emit_pose(out, a.X_target_goal);
    out << YAML::Key << "position" << YAML::Value << a.position << YAML::Key << "orientation"
        << YAML::Value << a.orientation;
    key_number(out, "speed", a.speed_m_s);
    key_degrees(out, "rate_deg", a.rate_rad_s);
    out << YAML::EndMap;
  }
  if (s.on_enter_gripper != GripperAction::kNone) {
    out << YAML::Key << "on_enter" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "gripper" << YAML::Value
        << (s.on_enter_gripper == GripperAction::kOpen ? "open" : "close") << YAML::EndMap;
  }
  if (!s.transitions.empty()) {
    out << YAML::Key << "transitions" << YAML::Value << YAML::BeginSeq;
    for (const Transition& tr : s.transitions) {
      out << YAML::BeginMap << YAML::Key << "to" << YAML::Value << tr.to;
      out << YAML::Key << "when" << YAML::Value;
      emit_metric_when(out, tr);
      if (tr.hysteresis != 0.0) {
        if (tr.metric.kind == MetricKind::kAngle) {
          key_degrees(out, "hysteresis_deg", tr.hysteresis);
        } else {
          key_number(out, "hysteresis", tr.hysteresis);
        }
      }
      if (tr.hold_s != 0.0) key_number(out, "hold_s", tr.hold_s);
      if (tr.expected_motion) key_vector(out, "expected_motion", *tr.expected_motion);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
}

}  // namespace

std::string template_to_yaml(const Template& t) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << t.name;
  if (!t.description.empty()) out << YAML::Key << "description" << YAML::Value << t.description;
  out << YAML::Key << "objects" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& o : t.objects) out << o;
  out << YAML::EndSeq;
  out << YAML::Key << "initial" << YAML::Value << t.initial;
  out << YAML::Key << "goal" << YAML::Value << t.goal;
  if (!t.frames.empty()) {
    out << YAML::Key << "frames" << YAML::Value << YAML::BeginMap;
    for (const FrameDef& f : t.frames) {
      out << YAML::Key << f.name << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
          << "parent" << YAML::Value << f.parent;
      emit_pose(out, f.X_PF);
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::Key << "states" << YAML::Value << YAML::BeginMap;
  for (const State& s : t.states) emit_state(out, s);
  out << YAML::EndMap;
  const AutomatonParams& a = t.automaton;
  if (a.n_samples || a.gamma || a.p_elite) {
    out << YAML::Key << "automaton" << YAML::Value << YAML::Flow << YAML::BeginMap;
    if (a.n_samples) out << YAML::Key << "samples" << YAML::Value << *a.n_samples;
    if (a.gamma) key_number(out, "gamma", *a.gamma);
    if (a.p_elite) key_number(out, "elite", *a.p_elite);
    out << YAML::EndMap;
  }
  if (!t.overrides.empty()) {
    out << YAML::Key << "robots" << YAML::Value << YAML::BeginMap;
    for (const auto& [id, o] : t.overrides) {
      out << YAML::Key << id << YAML::Value << YAML::BeginMap;
      key_number(out, "gain_scale", o.gain_scale);
      if (!o.frame_offsets.empty()) {
        out << YAML::Key << "frames" << YAML::Value << YAML::BeginMap;
        for (const auto& [name, X] : o.frame_offsets) {
          out << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginMap;
          key_vector(out, "xyz", X.translation());
          // The loader keeps the frame's own rotation where the override gives none.
          const FrameDef* f = t.frame(name);
          const Eigen::Matrix3d R_base =
              f ? Eigen::Matrix3d(f->X_PF.linear()) : Eigen::Matrix3d::Identity();
          if (X.linear() != R_base) key_rpy(out, X.linear());
          out << YAML::EndMap;
        }
        out << YAML::EndMap;
      }
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string state_to_yaml(const State& s) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  emit_state(out, s);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string pose_to_yaml(const std::string& parent, const Eigen::Isometry3d& X_PF) {
  // Rounded to the step, then the shortest decimal of that: dividing by the whole number
  // of steps per unit gives 0.35, where multiplying by the step gives 0.35000000000000003.
  const auto rounded = [](const Eigen::Vector3d& v, double step) {
    const double per_unit = std::round(1.0 / step);
    Eigen::Vector3d r;
    for (int i = 0; i < 3; ++i) r[i] = std::round(v[i] * per_unit) / per_unit;
    return "[" + num(r.x()) + ", " + num(r.y()) + ", " + num(r.z()) + "]";
  };
  std::string out = "{parent: " + parent + ", xyz: " + rounded(X_PF.translation(), kPoseStepM);
  const Eigen::Vector3d rpy_deg = rpy_of(X_PF.linear()) / kRadPerDeg;
  if ((rpy_deg / kPoseStepDeg).array().round().matrix() != Eigen::Vector3d::Zero()) {
    out += ", rpy_deg: " + rounded(rpy_deg, kPoseStepDeg);
  }
  return out + "}";
}

}  // namespace scs::sct
