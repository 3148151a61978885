#include "core/sct/sct_yaml_parser.h"

// Reading a template: the document, its objects, frames, states and input mappings.

namespace scs::sct {
using namespace yaml_detail;

Template Parser::parse(const Node& root) {
  Template t;
  r_.expect_map(root, "");
  keys(root, "",
       {"name", "description", "objects", "initial", "goal", "frames", "states", "robots",
        "automaton"});
  guarded([&] {
    const Node n = r_.require(root, "name", "");
    t.name = r_.string(n, "name");
    if (t.name.empty()) r_.fail(n, "name must not be empty", "name");
  });
  if (root["description"]) {
    guarded([&] { t.description = r_.string(root["description"], "description"); });
  }
  // Frames first: states may refer to frames whatever the order of the keys.
  objects_known_ = guarded([&] { t.objects = objects(r_.require(root, "objects", "")); });
  frames_known_ = objects_known_;
  if (root["frames"] && !guarded([&] { frames(root["frames"], t); })) frames_known_ = false;

  const bool states_ok = guarded([&] { states(r_.require(root, "states", ""), t); });
  Node initial, goal;
  const bool initial_ok = guarded([&] {
    initial = r_.require(root, "initial", "");
    t.initial = state_ref(initial, "initial", states_ok);
  });
  const bool goal_ok = guarded([&] {
    goal = r_.require(root, "goal", "");
    t.goal = state_ref(goal, "goal", states_ok);
  });
  if (root["robots"]) guarded([&] { robots(root["robots"], t); });
  if (root["automaton"]) guarded([&] { automaton(root["automaton"], t.automaton); });

  // A transition that could not be read would make this check report a consequence.
  if (states_ok && initial_ok && goal_ok && !graph_incomplete_) {
    guarded([&] { check_reachable(t, goal); });
  }
  return t;
}

bool Parser::guarded(const std::function<void()>& f) {
  try {
    f();
    return true;
  } catch (const YamlError& e) {
    errors_.push_back(e.diagnostic);
  } catch (const YAML::Exception& e) {
    Diagnostic d{r_.file(), 0, 0, "cannot read: " + e.msg, ""};
    if (!e.mark.is_null()) {
      d.line = e.mark.line + 1;
      d.column = e.mark.column + 1;
    }
    errors_.push_back(std::move(d));
  }
  return false;
}

std::size_t Parser::keys(const Node& map, const std::string& path,
                         std::initializer_list<const char*> allowed,
                         std::initializer_list<std::pair<const char*, const char*>> hints) {
  if (!map.IsMap()) return 0;
  std::vector<Diagnostic> found = r_.key_errors(map, path, allowed);
  const std::size_t n = found.size();
  for (Diagnostic& d : found) {
    for (const auto& [key, hint] : hints) {
      if (d.element == join(path, key) && d.message.rfind("unknown key '", 0) == 0) {
        d.message = hint;
      }
    }
    errors_.push_back(std::move(d));
  }
  return n;
}

[[noreturn]] void Parser::fail_key(const Node& map, const std::string& key,
                                   const std::string& message, const std::string& path) const {
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      r_.fail_at(it->first.Mark(), message, path);
    }
  }
  r_.fail(map, message, path);
}

void Parser::expect_list(const Node& node, const std::string& path) const {
  if (!node.IsSequence()) {
    r_.fail(node, std::string("expected a list, got ") + YamlReader::kind_name(node), path);
  }
}

void Parser::expect_map_or_null(const Node& node, const std::string& path) const {
  if (!node.IsNull()) r_.expect_map(node, path);
}

Eigen::Vector3d Parser::direction(const Node& node, const std::string& path) const {
  const Eigen::Vector3d v = r_.vector3(node, path);
  if (!(v.squaredNorm() > 0.0)) r_.fail(node, "a direction must not be the zero vector", path);
  return unit_or_same(v);
}

Eigen::Vector3d Parser::optional_direction(const Node& map, const char* key,
                                           const std::string& path,
                                           const Eigen::Vector3d& fallback) const {
  return map[key] ? direction(map[key], join(path, key)) : fallback;
}

double Parser::number_at_least(const Node& node, const std::string& path, double min,
                               const std::string& what) const {
  const double v = r_.number(node, path);
  if (v < min) r_.fail(node, what + " must be >= " + num(min) + ", got " + node.Scalar(), path);
  return v;
}

void Parser::automaton(const Node& node, AutomatonParams& a) {
  const std::string path = "automaton";
  r_.expect_map(node, path);
  keys(node, path, {"samples", "gamma", "elite"});
  if (const Node n = node["samples"]) {
    guarded([&] {
      const double v = r_.number(n, join(path, "samples"));
      if (v != std::floor(v) || v < 5 || v > 10000) {
        r_.fail(n, "samples must be a whole number in [5, 10000], got " + n.Scalar(),
                join(path, "samples"));
      }
      a.n_samples = static_cast<int>(v);
    });
  }
  if (const Node n = node["gamma"]) {
    guarded([&] {
      const double v = r_.number(n, join(path, "gamma"));
      if (!(v > 0.0 && v <= 1.0)) {
        r_.fail(n, "gamma must be in (0, 1], got " + n.Scalar(), join(path, "gamma"));
      }
      a.gamma = v;
    });
  }
  if (const Node n = node["elite"]) {
    guarded([&] {
      const double v = r_.number(n, join(path, "elite"));
      if (!(v > 0.0 && v < 1.0)) {
        r_.fail(n, "elite must be a fraction in (0, 1), got " + n.Scalar(), join(path, "elite"));
      }
      a.p_elite = v;
    });
  }
}

std::vector<std::string> Parser::objects(const Node& node) {
  const std::string path = "objects";
  if (!node.IsSequence()) {
    r_.fail(node,
            std::string("expected a list of object names, got ") + YamlReader::kind_name(node),
            path);
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    guarded([&] {
      const std::string p = index(path, i);
      const std::string name = r_.string(node[i], p);
      if (name.empty()) r_.fail(node[i], "an object name must not be empty", p);
      if (is_builtin(name)) {
        r_.fail(node[i], "'" + name + "' is a builtin frame, not a scene object", p);
      }
      if (contains(out, name)) r_.fail(node[i], "object '" + name + "' is listed twice", p);
      out.push_back(name);
    });
  }
  objects_ = out;
  return out;
}

std::vector<std::pair<Node, Node>> Parser::named_entries(
    const Node& node, const std::string& path, const std::string& noun,
    std::vector<std::string>& names,
    const std::function<void(const Node&, const std::string&)>& check) {
  std::vector<std::pair<Node, Node>> entries;
  std::map<std::string, int> first_line;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const Node key = it->first;
    const Node value = it->second;
    guarded([&] {
      if (!key.IsScalar()) r_.fail(key, noun + " names must be plain names", path);
      const std::string name = key.Scalar();
      if (name.empty()) r_.fail(key, "a " + noun + " name must not be empty", path);
      if (check) check(key, name);
      if (const auto f = first_line.find(name); f != first_line.end()) {
        r_.fail(key,
                "duplicate " + noun + " '" + name + "' (first defined on line " +
                    std::to_string(f->second) + ")",
                join(path, name));
      }
      first_line[name] = key.Mark().line + 1;
      names.push_back(name);
      entries.emplace_back(key, value);
    });
  }
  return entries;
}

void Parser::frames(const Node& node, Template& t) {
  const std::string path = "frames";
  r_.expect_map(node, path);
  // Names first, so a frame may have a parent defined below it.
  const auto entries = named_entries(
      node, path, "frame", frame_names_, [&](const Node& key, const std::string& name) {
        const std::string p = join(path, name);
        if (is_builtin(name)) {
          r_.fail(key, "'" + name + "' is a builtin frame; give this frame another name", p);
        }
        if (contains(objects_, name)) {
          r_.fail(key, "'" + name + "' is a scene object (objects:); give this frame another name",
                  p);
        }
      });
  std::map<std::string, Node> parent_nodes;
  for (const auto& [key, value] : entries) {
    guarded([&] {
      FrameDef f;
      f.name = key.Scalar();
      f.line = key.Mark().line + 1;
      const std::string p = join(path, f.name);
      r_.expect_map(value, p);
      keys(value, p, {"parent", "xyz", "rpy_deg"},
           {{"rpy", "angles are in degrees: write rpy_deg"}});
      const Node parent = r_.require(value, "parent", p);
      f.parent = frame_ref(parent, join(p, "parent"));
      parent_nodes[f.name] = parent;
      if (value["xyz"]) f.X_PF.translation() = r_.vector3(value["xyz"], join(p, "xyz"));
      if (value["rpy_deg"]) {
        f.X_PF.linear() = rotation_of_rpy_deg(r_.vector3(value["rpy_deg"], join(p, "rpy_deg")));
      }
      t.frames.push_back(std::move(f));
    });
  }
  // Parents must lead to a builtin frame or an object.
  std::set<std::string> reported;
  for (const FrameDef& f : t.frames) {
    std::vector<std::string> chain{f.name};
    const FrameDef* at = &f;
    while ((at = t.frame(at->parent)) != nullptr) {
      if (at->name == f.name) {
        chain.push_back(f.name);
        if (!reported.count(f.name)) {
          for (const std::string& c : chain) reported.insert(c);
          std::string text;
          for (const std::string& c : chain) text += (text.empty() ? "" : " -> ") + c;
          guarded([&] {
            r_.fail(parent_nodes[f.name], "frames form a cycle: " + text,
                    join(join(path, f.name), "parent"));
          });
        }
        break;
      }
      if (contains(chain, at->name)) break;  // a cycle that does not pass through f
      chain.push_back(at->name);
    }
  }
}

bool Parser::is_frame(const std::string& name) const {
  return is_builtin(name) || contains(objects_, name) || contains(frame_names_, name);
}

std::string Parser::unknown_frame(const std::string& name) const {
  std::vector<std::string> all(std::begin(kBuiltinFrames), std::end(kBuiltinFrames));
  all.insert(all.end(), objects_.begin(), objects_.end());
  all.insert(all.end(), frame_names_.begin(), frame_names_.end());
  return "unknown frame '" + name + "'" + did_you_mean(name, all) +
         " (frames are world, base, tcp, the objects [" + comma_list(objects_) + "] and frames: [" +
         comma_list(frame_names_) + "])";
}

std::string Parser::frame_ref(const Node& node, const std::string& path) const {
  const std::string name = r_.string(node, path);
  if (name.empty()) r_.fail(node, "expected a frame name, got an empty string", path);
  if (frames_known_ && !is_frame(name)) r_.fail(node, unknown_frame(name), path);
  return name;
}

std::string Parser::optional_frame(const Node& map, const char* key, const std::string& path,
                                   const std::string& fallback) const {
  return map[key] ? frame_ref(map[key], join(path, key)) : fallback;
}

std::string Parser::object_ref(const Node& node, const std::string& path) const {
  const std::string name = r_.string(node, path);
  if (objects_known_ && !contains(objects_, name)) {
    r_.fail(node,
            "unknown object '" + name + "'" + did_you_mean(name, objects_) + " (objects: [" +
                comma_list(objects_) + "])",
            path);
  }
  return name;
}

void Parser::states(const Node& node, Template& t) {
  const std::string path = "states";
  r_.expect_map(node, path);
  const auto entries = named_entries(node, path, "state", state_names_);
  if (entries.empty()) r_.fail(node, "a template needs at least one state", path);
  for (const auto& [key, value] : entries) {
    State s;
    s.name = key.Scalar();
    s.line = key.Mark().line + 1;
    if (!guarded([&] { state(value, join(path, s.name), s); })) graph_incomplete_ = true;
    t.states.push_back(std::move(s));
  }
}

std::string Parser::state_ref(const Node& node, const std::string& path, bool check) const {
  const std::string name = r_.string(node, path);
  if (check && !contains(state_names_, name)) {
    const std::string hint = did_you_mean(name, state_names_);
    r_.fail(node,
            "unknown state '" + name + "'" +
                (hint.empty() ? " (states are " + comma_list(state_names_) + ")" : hint),
            path);
  }
  return name;
}

void Parser::state(const Node& node, const std::string& path, State& s) {
  if (node.IsNull()) return;  // `retreat:` with nothing in it: a state that only ends
  r_.expect_map(node, path);
  // A misspelt key may be the transitions: the goal check would report a consequence.
  if (keys(node, path,
           {"description", "mapping", "constraints", "auto_motion", "on_enter", "transitions"}) >
      0) {
    graph_incomplete_ = true;
  }
  if (node["description"]) {
    guarded([&] { s.description = r_.string(node["description"], join(path, "description")); });
  }
  if (node["mapping"]) {
    guarded([&] { s.mapping = mapping(node["mapping"], join(path, "mapping")); });
  }
  if (node["constraints"]) {
    guarded([&] {
      const Node list = node["constraints"];
      const std::string p = join(path, "constraints");
      expect_list(list, p);
      for (std::size_t i = 0; i < list.size(); ++i) {
        guarded([&] {
          if (auto c = constraint(list[i], index(p, i))) s.constraints.push_back(std::move(*c));
        });
      }
    });
  }
  if (node["auto_motion"]) {
    guarded([&] { s.auto_motion = auto_motion(node["auto_motion"], join(path, "auto_motion")); });
  }
  if (node["on_enter"]) {
    guarded([&] { s.on_enter_gripper = on_enter(node["on_enter"], join(path, "on_enter")); });
  }
  if (node["transitions"]) {
    const bool ok =
        guarded([&] { transitions(node["transitions"], join(path, "transitions"), s); });
    if (!ok) graph_incomplete_ = true;
  }
}

int Parser::input(const Node& node, const std::string& path) const {
  const std::string s = r_.string(node, path);
  for (int i = 0; i < 3; ++i) {
    if (s == input_name(i)) return i;
  }
  r_.fail(node, "input must be x1, x2 or x3, got '" + s + "'", path);
}

InputMapping Parser::mapping(const Node& node, const std::string& path) {
  InputMapping m;
  r_.expect_map(node, path);
  keys(node, path, {"controlled", "axes", "orient_towards", "path"});
  if (node["controlled"]) {
    guarded([&] { m.controlled = frame_ref(node["controlled"], join(path, "controlled")); });
  }
  if (node["axes"]) {
    guarded([&] {
      const Node list = node["axes"];
      const std::string p = join(path, "axes");
      expect_list(list, p);
      for (std::size_t i = 0; i < list.size(); ++i) {
        guarded([&] { m.axes.push_back(axis(list[i], index(p, i))); });
      }
    });
  }
  if (node["orient_towards"]) {
    guarded(
        [&] { m.orient = orient_towards(node["orient_towards"], join(path, "orient_towards")); });
  }
  if (node["path"]) guarded([&] { m.path = path_mapping(node["path"], join(path, "path")); });
  return m;
}

AxisMapping Parser::axis(const Node& node, const std::string& path) {
  AxisMapping a;
  r_.expect_map(node, path);
  keys(node, path, {"input", "translate", "rotate", "frame", "pivot", "gain", "gain_deg"});
  a.input = input(r_.require(node, "input", path), join(path, "input"));
  const bool translate = static_cast<bool>(node["translate"]);
  if (translate == static_cast<bool>(node["rotate"])) {
    r_.fail(node, "give exactly one of translate: or rotate: (the axis of the motion)", path);
  }
  const char* kind = translate ? "translate" : "rotate";
  a.kind = translate ? MotionKind::kTranslate : MotionKind::kRotate;
  a.axis = direction(node[kind], join(path, kind));
  a.frame = optional_frame(node, "frame", path, kWorldFrame);
  if (node["pivot"]) {
    if (translate) {
      fail_key(node, "pivot", "pivot is for rotate axes (the point they turn about)",
               join(path, "pivot"));
    }
    a.pivot = frame_ref(node["pivot"], join(path, "pivot"));
  }
  if (translate) {
    if (node["gain_deg"]) {
      fail_key(node, "gain_deg", "translation gains are in metres per second: write gain",
               join(path, "gain_deg"));
    }
    a.gain = r_.positive(r_.require(node, "gain", path), join(path, "gain"), "gain");
  } else {
    if (node["gain"]) {
      fail_key(node, "gain", "rotation gains are in degrees per second: write gain_deg",
               join(path, "gain"));
    }
    a.gain = rad_of_deg(
        r_.positive(r_.require(node, "gain_deg", path), join(path, "gain_deg"), "gain_deg"));
  }
  return a;
}

OrientTowards Parser::orient_towards(const Node& node, const std::string& path) {
  OrientTowards o;
  r_.expect_map(node, path);
  keys(node, path, {"target", "axis", "up"});
  o.target = frame_ref(r_.require(node, "target", path), join(path, "target"));
  o.axis = optional_direction(node, "axis", path, o.axis);
  o.up = optional_direction(node, "up", path, o.up);
  return o;
}

PathMapping Parser::path_mapping(const Node& node, const std::string& path) {
  PathMapping m;
  r_.expect_map(node, path);
  keys(node, path, {"input", "frame", "points", "gain"},
       {{"gain_deg", "path gains are in metres per second: write gain"}});
  m.input = input(r_.require(node, "input", path), join(path, "input"));
  m.frame = optional_frame(node, "frame", path, kWorldFrame);
  const Node points = r_.require(node, "points", path);
  const std::string pp = join(path, "points");
  expect_list(points, pp);
  if (points.size() < 2) {
    r_.fail(points, "a path needs at least 2 points, got " + std::to_string(points.size()), pp);
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    m.points.push_back(r_.vector3(points[i], index(pp, i)));
  }
  m.gain = r_.positive(r_.require(node, "gain", path), join(path, "gain"), "gain");
  return m;
}

namespace {

Expected<Template> finish(std::vector<Diagnostic> errors, Template t,
                          const std::string& source_name, std::vector<Diagnostic>* all_errors) {
  std::stable_sort(errors.begin(), errors.end(), [](const Diagnostic& l, const Diagnostic& r) {
    return std::tie(l.line, l.column) < std::tie(r.line, r.column);
  });
  if (all_errors) *all_errors = errors;
  if (!errors.empty()) {
    Diagnostic first = errors.front();
    if (errors.size() > 1) {
      first.message += " (and " + std::to_string(errors.size() - 1) + " more error" +
                       (errors.size() > 2 ? "s" : "") + ")";
    }
    return first;
  }
  t.source = source_name;
  return t;
}

Expected<Template> parse_template(const Expected<YAML::Node>& root, const std::string& source_name,
                                  std::vector<Diagnostic>* all_errors) {
  if (!root) return finish({root.error()}, {}, source_name, all_errors);
  std::vector<Diagnostic> errors;
  Template t;
  const YamlReader reader(source_name);
  try {
    Parser parser(reader, errors);
    t = parser.parse(*root);
  } catch (const YamlError& e) {
    errors.push_back(e.diagnostic);
  } catch (const YAML::Exception& e) {
    errors.push_back(Diagnostic{source_name, 0, 0, std::string("cannot read: ") + e.what(), ""});
  }
  return finish(std::move(errors), std::move(t), source_name, all_errors);
}

}  // namespace

Expected<Template> load_template_string(const std::string& yaml, const std::string& source_name,
                                        std::vector<Diagnostic>* all_errors) {
  return parse_template(load_yaml_string(yaml, source_name), source_name, all_errors);
}

Expected<Template> load_template_file(const std::string& path,
                                      std::vector<Diagnostic>* all_errors) {
  return parse_template(load_yaml_file(path), path, all_errors);
}

}  // namespace scs::sct
