#include "core/sct/sct_yaml_parser.h"

// Reading a template: constraints, automatic motions, transitions and their conditions, robot
// overrides.

namespace scs::sct {
using namespace yaml_detail;

std::optional<ActiveConstraint> Parser::constraint(const Node& node, const std::string& path) {
  ActiveConstraint c;
  c.line = node.Mark().line + 1;
  r_.expect_map(node, path);
  const std::size_t key_errors = keys(
      node, path,
      {"max_tilt", "cone", "plane", "distance", "box", "cylinder", "orientation_lock", "name"});
  const std::vector<std::string> shapes = keys_among(node, kShapeKeys);
  if (shapes.empty()) {
    if (key_errors > 0) return std::nullopt;  // a misspelt shape: already reported
    r_.fail(node,
            "a constraint needs one of max_tilt, cone, plane, distance, box, cylinder, "
            "orientation_lock",
            path);
  }
  if (shapes.size() > 1) {
    fail_key(node, shapes[1],
             "a constraint has one shape; got " + shapes[0] + " and " + shapes[1] +
                 " (write two constraints)",
             join(path, shapes[1]));
  }
  const std::string& kind = shapes[0];
  c.name = kind;
  std::replace(c.name.begin(), c.name.end(), '_', ' ');
  if (node["name"]) c.name = r_.string(node["name"], join(path, "name"));
  const Node body = node[kind];
  const std::string p = join(path, kind);
  if (kind == "max_tilt") {
    r_.expect_map(body, p);
    keys(body, p, {"axis", "reference", "max_deg"},
         {{"max", "max_tilt takes degrees: write max_deg"},
          {"max_angle", "max_tilt takes degrees: write max_deg"}});
    if (!body["max_deg"] && (body["max"] || body["max_angle"])) return std::nullopt;
    MaxTilt s;
    s.axis = optional_direction(body, "axis", p, s.axis);
    s.reference = optional_direction(body, "reference", p, s.reference);
    const Node max = r_.require(body, "max_deg", p);
    const double deg = r_.number(max, join(p, "max_deg"));
    if (!(deg > 0.0 && deg <= 180.0)) {
      r_.fail(max, "max_deg must lie in (0, 180] degrees, got " + max.Scalar(), join(p, "max_deg"));
    }
    s.max_angle_rad = rad_of_deg(deg);
    c.shape = s;
  } else if (kind == "cone") {
    r_.expect_map(body, p);
    keys(body, p, {"frame", "axis", "half_angle_deg"},
         {{"half_angle", "cone takes degrees: write half_angle_deg"}});
    if (!body["half_angle_deg"] && body["half_angle"]) return std::nullopt;
    Cone s;
    s.frame = frame_ref(r_.require(body, "frame", p), join(p, "frame"));
    s.axis = optional_direction(body, "axis", p, s.axis);
    const Node half = r_.require(body, "half_angle_deg", p);
    const double deg = r_.number(half, join(p, "half_angle_deg"));
    if (!(deg > 0.0 && deg < 90.0)) {
      r_.fail(half, "half_angle_deg must lie in (0, 90) degrees, got " + half.Scalar(),
              join(p, "half_angle_deg"));
    }
    s.half_angle_rad = rad_of_deg(deg);
    c.shape = s;
  } else if (kind == "plane") {
    r_.expect_map(body, p);
    keys(body, p, {"frame", "normal", "offset"});
    Plane s;
    s.frame = frame_ref(r_.require(body, "frame", p), join(p, "frame"));
    s.normal = optional_direction(body, "normal", p, s.normal);
    if (body["offset"]) s.offset_m = r_.number(body["offset"], join(p, "offset"));
    c.shape = s;
  } else if (kind == "distance") {
    r_.expect_map(body, p);
    keys(body, p, {"frame", "min", "max"});
    DistanceBounds s;
    s.frame = frame_ref(r_.require(body, "frame", p), join(p, "frame"));
    if (!body["min"] && !body["max"]) r_.fail(body, "give min, max or both (metres)", p);
    if (body["min"]) s.min_m = number_at_least(body["min"], join(p, "min"), 0.0, "min");
    if (body["max"]) {
      s.max_m = r_.positive(body["max"], join(p, "max"), "max");
      if (s.min_m > s.max_m) r_.fail(body["max"], "max must not be less than min", join(p, "max"));
    }
    c.shape = s;
  } else if (kind == "box") {
    r_.expect_map(body, p);
    keys(body, p, {"frame", "min", "max"});
    Box s;
    s.frame = frame_ref(r_.require(body, "frame", p), join(p, "frame"));
    s.min = r_.vector3(r_.require(body, "min", p), join(p, "min"));
    s.max = r_.vector3(r_.require(body, "max", p), join(p, "max"));
    for (int i = 0; i < 3; ++i) {
      if (s.min[i] > s.max[i]) {
        r_.fail(body["max"][static_cast<std::size_t>(i)],
                std::string("max must not be less than min in ") + "xyz"[i],
                index(join(p, "max"), static_cast<std::size_t>(i)));
      }
    }
    c.shape = s;
  } else if (kind == "cylinder") {
    r_.expect_map(body, p);
    keys(body, p, {"frame", "radius", "z_min", "z_max"});
    Cylinder s;
    s.frame = frame_ref(r_.require(body, "frame", p), join(p, "frame"));
    s.radius_m = r_.positive(r_.require(body, "radius", p), join(p, "radius"), "radius");
    s.z_min_m = r_.number(r_.require(body, "z_min", p), join(p, "z_min"));
    s.z_max_m = r_.number(r_.require(body, "z_max", p), join(p, "z_max"));
    if (s.z_min_m > s.z_max_m) {
      r_.fail(body["z_max"], "z_max must not be less than z_min", join(p, "z_max"));
    }
    c.shape = s;
  } else {  // orientation_lock
    expect_map_or_null(body, p);
    keys(body, p, {"frame", "rpy_deg"}, {{"rpy", "angles are in degrees: write rpy_deg"}});
    OrientationLock s;
    if (body.IsMap()) {
      s.frame = optional_frame(body, "frame", p, kWorldFrame);
      if (body["rpy_deg"]) {
        s.R_FC = rotation_of_rpy_deg(r_.vector3(body["rpy_deg"], join(p, "rpy_deg")));
      }
    }
    c.shape = s;
  }
  return c;
}

AutoMotion Parser::auto_motion(const Node& node, const std::string& path) {
  AutoMotion a;
  r_.expect_map(node, path);
  keys(node, path, {"target", "xyz", "rpy_deg", "position", "orientation", "speed", "rate_deg"},
       {{"rpy", "angles are in degrees: write rpy_deg"},
        {"rate", "rotation rates are in degrees per second: write rate_deg"}});
  a.target = frame_ref(r_.require(node, "target", path), join(path, "target"));
  if (node["xyz"]) a.X_target_goal.translation() = r_.vector3(node["xyz"], join(path, "xyz"));
  if (node["rpy_deg"]) {
    a.X_target_goal.linear() =
        rotation_of_rpy_deg(r_.vector3(node["rpy_deg"], join(path, "rpy_deg")));
  }
  if (node["position"]) a.position = r_.boolean(node["position"], join(path, "position"));
  if (node["orientation"]) {
    a.orientation = r_.boolean(node["orientation"], join(path, "orientation"));
  }
  if (!a.position && !a.orientation) {
    r_.fail(node, "auto_motion moves nothing: position and orientation are both false", path);
  }
  if (node["speed"]) a.speed_m_s = r_.positive(node["speed"], join(path, "speed"), "speed");
  if (node["rate_deg"]) {
    a.rate_rad_s = rad_of_deg(r_.positive(node["rate_deg"], join(path, "rate_deg"), "rate_deg"));
  }
  return a;
}

GripperAction Parser::on_enter(const Node& node, const std::string& path) {
  r_.expect_map(node, path);
  keys(node, path, {"gripper"});
  const Node g = r_.require(node, "gripper", path);
  const std::string s = r_.string(g, join(path, "gripper"));
  if (s == "open") return GripperAction::kOpen;
  if (s == "close") return GripperAction::kClose;
  r_.fail(g, "gripper must be open or close, got '" + s + "'", join(path, "gripper"));
}

void Parser::transitions(const Node& list, const std::string& path, State& s) {
  expect_list(list, path);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Node node = list[i];
    const std::string p = index(path, i);
    if (!node.IsMap()) {
      graph_incomplete_ = true;
      guarded([&] { r_.expect_map(node, p); });
      continue;
    }
    Transition tr;
    tr.line = node.Mark().line + 1;
    if (keys(node, p, {"to", "when", "hysteresis", "hysteresis_deg", "hold_s", "expected_motion"}) >
        0) {
      graph_incomplete_ = true;
    }
    bool ok = guarded([&] {
      const Node to = r_.require(node, "to", p);
      tr.to = r_.string(to, join(p, "to"));
      if (!contains(state_names_, tr.to)) {
        const std::string hint = did_you_mean(tr.to, state_names_);
        r_.fail(to,
                "transition to unknown state '" + tr.to + "'" +
                    (hint.empty() ? " (states are " + comma_list(state_names_) + ")" : hint),
                join(p, "to"));
      }
      edges_[s.name].push_back(tr.to);
    });
    if (!ok) graph_incomplete_ = true;
    const Node cond = node["when"];
    const bool angle = cond.IsMap() && cond["angle"];
    const bool force = cond.IsMap() && cond["force"];
    ok = guarded([&] { when(r_.require(node, "when", p), join(p, "when"), tr); }) && ok;
    ok = guarded([&] { hysteresis(node, p, angle, tr); }) && ok;
    if (node["hold_s"]) {
      ok = guarded([&] {
             tr.hold_s = number_at_least(node["hold_s"], join(p, "hold_s"), 0.0, "hold_s");
           }) &&
           ok;
    }
    if (node["expected_motion"]) {
      ok = guarded([&] {
             const std::string ep = join(p, "expected_motion");
             if (!force) {
               fail_key(node, "expected_motion",
                        "expected_motion is for force conditions (the way to move to feel "
                        "the force)",
                        ep);
             }
             tr.expected_motion = direction(node["expected_motion"], ep);
           }) &&
           ok;
    }
    if (ok) s.transitions.push_back(std::move(tr));
  }
}

void Parser::hysteresis(const Node& node, const std::string& path, bool angle, Transition& tr) {
  const char* right = angle ? "hysteresis_deg" : "hysteresis";
  const char* wrong = angle ? "hysteresis" : "hysteresis_deg";
  if (node[wrong]) {
    fail_key(node, wrong,
             angle ? "angle hysteresis is in degrees: write hysteresis_deg"
                   : "only angle hysteresis is in degrees: write hysteresis",
             join(path, wrong));
  }
  if (!node[right]) return;
  const double v = number_at_least(node[right], join(path, right), 0.0, right);
  tr.hysteresis = angle ? rad_of_deg(v) : v;
}

void Parser::when(const Node& node, const std::string& path, Transition& tr) {
  r_.expect_map(node, path);
  const std::size_t key_errors = keys(node, path,
                                      {"distance", "axis_distance", "angle", "force", "gripper",
                                       "time", "below", "above", "below_deg", "above_deg"});
  const std::vector<std::string> metrics = keys_among(node, kMetricKeys);
  if (metrics.empty()) {
    if (key_errors > 0) return;  // a misspelt metric: already reported
    r_.fail(node, "a condition needs one of distance, axis_distance, angle, force, gripper, time",
            path);
  }
  if (metrics.size() > 1) {
    fail_key(node, metrics[1],
             "a condition has one metric; got " + metrics[0] + " and " + metrics[1],
             join(path, metrics[1]));
  }
  const std::string& kind = metrics[0];
  const Node body = node[kind];
  const std::string p = join(path, kind);
  Metric& m = tr.metric;
  if (kind == "distance") {
    m.kind = MetricKind::kDistance;
    r_.expect_map(body, p);
    keys(body, p, {"a", "b"});
    m.a = optional_frame(body, "a", p, kTcpFrame);
    m.b = frame_ref(r_.require(body, "b", p), join(p, "b"));
  } else if (kind == "axis_distance") {
    m.kind = MetricKind::kAxisDistance;
    r_.expect_map(body, p);
    keys(body, p, {"a", "b", "axis", "frame"});
    m.a = optional_frame(body, "a", p, kTcpFrame);
    m.b = frame_ref(r_.require(body, "b", p), join(p, "b"));
    m.axis = optional_direction(body, "axis", p, m.axis);
    m.frame = optional_frame(body, "frame", p, kWorldFrame);
  } else if (kind == "angle") {
    m.kind = MetricKind::kAngle;
    r_.expect_map(body, p);
    keys(body, p, {"a", "axis_a", "b", "axis_b"},
         {{"axis", "an angle is between two axes: write axis_a (in a) and axis_b (in b)"}});
    m.a = optional_frame(body, "a", p, kTcpFrame);
    m.axis = optional_direction(body, "axis_a", p, m.axis);
    m.b = frame_ref(r_.require(body, "b", p), join(p, "b"));
    m.axis_b = optional_direction(body, "axis_b", p, m.axis_b);
  } else if (kind == "force") {
    m.kind = MetricKind::kForce;
    m.a = kTcpFrame;
    expect_map_or_null(body, p);
    keys(body, p, {"axis"});
    if (body.IsMap()) m.axis = optional_direction(body, "axis", p, m.axis);
  } else if (kind == "time") {
    m.kind = MetricKind::kTime;
    expect_map_or_null(body, p);
    keys(body, p, {});
  } else {  // gripper: no threshold, the state of the hand
    m.kind = MetricKind::kGripper;
    r_.expect_map(body, p);
    keys(body, p, {"grasped", "released"});
    const bool grasped = static_cast<bool>(body["grasped"]);
    if (grasped == static_cast<bool>(body["released"])) {
      r_.fail(body, "give grasped: OBJECT (or true for anything) or released: OBJECT (or true)", p);
    }
    const char* which = grasped ? "grasped" : "released";
    const Node v = body[which];
    const std::string vp = join(p, which);
    if (v.IsScalar() && v.Tag() != "!" &&
        (v.Scalar() == "true" || v.Scalar() == "false" || v.Scalar() == "True" ||
         v.Scalar() == "False")) {
      if (!r_.boolean(v, vp)) {
        r_.fail(v,
                std::string("write ") + which + ": true (any object) or " + which +
                    ": OBJECT; false is not a condition",
                vp);
      }
      m.object.clear();
    } else {
      m.object = object_ref(v, vp);
    }
    tr.when = grasped ? Comparison::kAbove : Comparison::kBelow;
    tr.threshold = 0.5;
    for (const char* k : {"below", "above", "below_deg", "above_deg"}) {
      if (node[k]) {
        fail_key(node, k,
                 "a gripper condition has no threshold: it fires when the object is grasped "
                 "or released",
                 join(path, k));
      }
    }
    return;
  }
  const bool angle = m.kind == MetricKind::kAngle;
  const char* below = angle ? "below_deg" : "below";
  const char* above = angle ? "above_deg" : "above";
  static constexpr const char* kPlain[] = {"below", "above"};
  static constexpr const char* kDegrees[] = {"below_deg", "above_deg"};
  for (const char* wrong : angle ? kPlain : kDegrees) {
    if (!node[wrong]) continue;
    const std::string w = wrong;
    const std::string right = angle ? w + "_deg" : w.substr(0, w.size() - 4);
    fail_key(node, w,
             angle ? "angle thresholds are in degrees: write " + right
                   : "only angle thresholds are in degrees: write " + right,
             join(path, w));
  }
  const bool has_below = static_cast<bool>(node[below]);
  const bool has_above = static_cast<bool>(node[above]);
  if (has_below && has_above) {
    r_.fail(node, std::string("give one of ") + below + " or " + above + ", not both", path);
  }
  if (!has_below && !has_above) {
    r_.fail(node, std::string("a condition needs a threshold: ") + below + " or " + above, path);
  }
  const char* key = has_below ? below : above;
  const Node v = node[key];
  const std::string vp = join(path, key);
  const double value = r_.number(v, vp);
  switch (m.kind) {
    case MetricKind::kDistance:
      if (value < 0.0) {
        r_.fail(v, "a distance threshold must be >= 0 (metres), got " + v.Scalar(), vp);
      }
      break;
    case MetricKind::kTime:
      if (value < 0.0) {
        r_.fail(v, "a time threshold must be >= 0 (seconds), got " + v.Scalar(), vp);
      }
      break;
    case MetricKind::kAngle:
      if (value < 0.0 || value > 180.0) {
        r_.fail(v, "an angle threshold must lie in [0, 180] degrees, got " + v.Scalar(), vp);
      }
      break;
    default:  // signed: axis distances and forces
      break;
  }
  tr.when = has_below ? Comparison::kBelow : Comparison::kAbove;
  tr.threshold = angle ? rad_of_deg(value) : value;
}

void Parser::check_reachable(const Template& t, const Node& goal) const {
  std::set<std::string> reached{t.initial};
  std::deque<std::string> todo{t.initial};
  while (!todo.empty()) {
    const std::string s = todo.front();
    todo.pop_front();
    const auto e = edges_.find(s);
    if (e == edges_.end()) continue;
    for (const std::string& to : e->second) {
      if (reached.insert(to).second) todo.push_back(to);
    }
  }
  if (reached.count(t.goal)) return;
  std::vector<std::string> in_order;
  for (const State& s : t.states) {
    if (reached.count(s.name) && !contains(in_order, s.name)) in_order.push_back(s.name);
  }
  r_.fail(goal,
          "goal state '" + t.goal + "' cannot be reached from initial state '" + t.initial +
              "' (reachable: " + comma_list(in_order) + ")",
          "goal");
}

void Parser::robots(const Node& node, Template& t) {
  const std::string path = "robots";
  r_.expect_map(node, path);
  for (Diagnostic& d : r_.key_errors(node, path, {}, true)) errors_.push_back(std::move(d));
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar() || t.overrides.count(it->first.Scalar())) continue;
    const std::string id = it->first.Scalar();
    const Node value = it->second;
    const std::string p = join(path, id);
    RobotOverride o;
    const bool ok = guarded([&] {
      r_.expect_map(value, p);
      keys(value, p, {"gain_scale", "frames"});
      if (value["gain_scale"]) {
        o.gain_scale = r_.positive(value["gain_scale"], join(p, "gain_scale"), "gain_scale");
      }
      if (value["frames"]) override_frames(value["frames"], join(p, "frames"), t, o);
    });
    if (ok) t.overrides[id] = std::move(o);
  }
}

void Parser::override_frames(const Node& node, const std::string& path, const Template& t,
                             RobotOverride& o) {
  r_.expect_map(node, path);
  for (Diagnostic& d : r_.key_errors(node, path, {}, true)) errors_.push_back(std::move(d));
  for (auto it = node.begin(); it != node.end(); ++it) {
    const Node key = it->first;
    const Node value = it->second;
    if (!key.IsScalar() || o.frame_offsets.count(key.Scalar())) continue;
    guarded([&] {
      const std::string name = key.Scalar();
      const std::string p = join(path, name);
      const FrameDef* f = t.frame(name);
      if (!f) {
        if (contains(frame_names_, name) || !frames_known_) return;  // reported already
        if (is_builtin(name) || contains(objects_, name)) {
          r_.fail(key,
                  "robot overrides move frames defined under frames:; '" + name + "' is " +
                      (is_builtin(name) ? "a builtin frame" : "a scene object"),
                  p);
        }
        r_.fail(key,
                "unknown frame '" + name + "'" + did_you_mean(name, frame_names_) +
                    " (robot overrides move frames defined under frames: [" +
                    comma_list(frame_names_) + "])",
                p);
      }
      r_.expect_map(value, p);
      keys(value, p, {"xyz", "rpy_deg"},
           {{"rpy", "angles are in degrees: write rpy_deg"},
            {"parent", "a robot override moves a frame; its parent stays"}});
      Eigen::Isometry3d X = f->X_PF;  // what the override leaves out stays as defined
      if (value["xyz"]) X.translation() = r_.vector3(value["xyz"], join(p, "xyz"));
      if (value["rpy_deg"]) {
        X.linear() = rotation_of_rpy_deg(r_.vector3(value["rpy_deg"], join(p, "rpy_deg")));
      }
      o.frame_offsets[name] = X;
    });
  }
}

}  // namespace scs::sct
