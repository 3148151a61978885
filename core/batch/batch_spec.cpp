#include "core/batch/batch_spec.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/common/yaml_reader.h"
#include "core/robot/robot_registry.h"
#include "core/sct/sct_yaml.h"
#include "core/sim/scene.h"
#include "core/study/participant_model.h"
#include "core/study/protocol_names.h"
#include "core/study/sct_trials.h"
#include "core/study/study_log.h"

namespace scs::batch {
namespace {

using Node = YAML::Node;
using study::ControlScheme;
using study::TaskKind;

// Which runner measures which task (as a protocol's conditions pair them).
bool task_fits(TaskKind task, ControlScheme scheme) {
  switch (task) {
    case TaskKind::kTemplateGoal:
    case TaskKind::kSctTrial:
      return scheme == ControlScheme::kTemplate;
    case TaskKind::kShelf:
      return scheme == ControlScheme::kClassicModes || scheme == ControlScheme::kAdaptiveDof ||
             scheme == ControlScheme::kDirect;
    case TaskKind::kReachGrasp:
      return scheme == ControlScheme::kArbitration || scheme == ControlScheme::kDirect;
  }
  return false;
}
constexpr const char* kFits =
    "template_goal: template; shelf: direct, classic_modes, adaptive_dof; reach_grasp: "
    "arbitration, direct; sct_trial: template";

struct TaskEntry {
  std::string id, scene;
  study::TaskSpec spec;
};

// One control after its setting lists are expanded: id "<entry>" or "<entry>-<value>".
struct ControlEntry {
  std::string id;
  study::ControlSpec spec;
  int line = 0;
};

class Parser {
 public:
  Parser(const std::string& file, const ParticipantFiles* stored) : r_(file), stored_(stored) {}

  BatchSpec parse(const Node& root) {
    BatchSpec s;
    r_.expect_map(root, "");
    r_.check_keys(root, "",
                  {"id", "title", "robots", "tasks", "controls", "users", "seeds", "record"});
    s.id = identifier(r_.require(root, "id", ""), "id");
    if (const Node t = root["title"]) s.title = r_.string(t, "title");
    const std::vector<std::string> robots = read_robots(r_.require(root, "robots", ""));
    const std::vector<TaskEntry> tasks = read_tasks(r_.require(root, "tasks", ""));
    const std::vector<ControlEntry> controls =
        read_controls(r_.require(root, "controls", ""), tasks);
    read_users(r_.require(root, "users", ""), s);
    const std::vector<std::uint64_t> seeds = read_seeds(r_.require(root, "seeds", ""));
    if (const Node n = root["record"]) s.record = read_record(n);
    expand(s, robots, tasks, controls, seeds);
    return s;
  }

 private:
  template <typename E, std::size_t N>
  E choose(const Node& n, const std::string& path, const study::Named<E> (&table)[N]) const {
    const std::string name = r_.string(n, path);
    for (const auto& e : table) {
      if (name == e.name) return e.value;
    }
    const std::vector<std::string> names = study::names_of(table);
    r_.fail(n, "'" + name + "' is not one of " + comma_list(names) + did_you_mean(name, names),
            path);
  }

  // Ids become parts of condition and participant ids: letters, digits, '_' and '-'.
  std::string identifier(const Node& n, const std::string& path) const {
    const std::string id = r_.string(n, path);
    const bool ok = !id.empty() && std::all_of(id.begin(), id.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
    });
    if (!ok) r_.fail(n, "'" + id + "' is not an id (letters, digits, '_' and '-')", path);
    return id;
  }

  double whole(const Node& n, const std::string& path, double min) const {
    const double v = r_.number(n, path);
    if (v != std::floor(v) || v < min || v > 1e15) {
      r_.fail(n, "expected a whole number >= " + std::to_string(static_cast<long long>(min)), path);
    }
    return v;
  }

  // A non-empty list of names, none twice.
  std::vector<std::string> name_list(const Node& n, const std::string& path) const {
    const std::vector<std::string> names = r_.strings(n, path);
    if (names.empty()) r_.fail(n, "expected a list of at least one entry", path);
    for (std::size_t i = 1; i < names.size(); ++i) {
      if (std::find(names.begin(), names.begin() + static_cast<long>(i), names[i]) !=
          names.begin() + static_cast<long>(i)) {
        r_.fail(n[i], "'" + names[i] + "' is listed twice", YamlReader::index(path, i));
      }
    }
    return names;
  }

  std::vector<std::string> read_robots(const Node& n) const {
    std::vector<std::string> ids;
    for (const RobotSpec& s : RobotRegistry::builtin().robots()) ids.push_back(s.id);
    const std::vector<std::string> robots = name_list(n, "robots");
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (std::find(ids.begin(), ids.end(), robots[i]) == ids.end()) {
        r_.fail(n[i],
                "no robot '" + robots[i] + "' (known: " + comma_list(ids) + ")" +
                    did_you_mean(robots[i], ids),
                YamlReader::index("robots", i));
      }
    }
    return robots;
  }

  std::vector<TaskEntry> read_tasks(const Node& map) const {
    r_.expect_map(map, "tasks");
    r_.check_keys(map, "tasks", {}, /*any_name=*/true);
    if (map.size() == 0) r_.fail(map, "expected at least one task", "tasks");
    std::vector<TaskEntry> out;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string path = "tasks." + it->first.Scalar();
      TaskEntry t;
      t.id = identifier(it->first, path);
      read_task(it->second, path, t);
      out.push_back(std::move(t));
    }
    return out;
  }

  void read_task(const Node& n, const std::string& path, TaskEntry& t) const {
    r_.expect_map(n, path);
    r_.check_keys(n, path, {"scene", "kind", "objects", "time_limit_s"});
    const Node scene_node = r_.require(n, "scene", path);
    t.scene = r_.string(scene_node, path + ".scene");
    const std::vector<std::string> names = available_scene_names();
    if (std::find(names.begin(), names.end(), t.scene) == names.end()) {
      r_.fail(scene_node,
              "no scene '" + t.scene + "' (known: " + comma_list(names) + ")" +
                  did_you_mean(t.scene, names),
              path + ".scene");
    }
    const Expected<Scene> scene = load_scene_by_name(t.scene);
    if (!scene) {
      r_.fail(scene_node, "scene '" + t.scene + "' does not load: " + scene.error().str(),
              path + ".scene");
    }
    t.spec.kind = choose(r_.require(n, "kind", path), path + ".kind", study::kTaskNames);
    t.spec.time_limit_s =
        r_.positive(r_.require(n, "time_limit_s", path), path + ".time_limit_s", "time_limit_s");
    const Node o = n["objects"];
    if (!o) {
      if (t.spec.kind == TaskKind::kShelf) {
        r_.fail(n, "the shelf task needs the objects to retrieve (objects: [...])", path);
      }
      return;
    }
    if (t.spec.kind != TaskKind::kShelf) {
      r_.fail(o, "objects belong to the shelf task", path + ".objects");
    }
    t.spec.objects = name_list(o, path + ".objects");
    std::vector<std::string> in_scene;
    for (const SceneObject& so : scene->objects) in_scene.push_back(so.name);
    for (std::size_t i = 0; i < t.spec.objects.size(); ++i) {
      if (std::find(in_scene.begin(), in_scene.end(), t.spec.objects[i]) == in_scene.end()) {
        r_.fail(o[i],
                "scene '" + t.scene + "' has no object '" + t.spec.objects[i] + "'" +
                    did_you_mean(t.spec.objects[i], in_scene),
                YamlReader::index(path + ".objects", i));
      }
    }
  }

  std::vector<ControlEntry> read_controls(const Node& map,
                                          const std::vector<TaskEntry>& tasks) const {
    r_.expect_map(map, "controls");
    r_.check_keys(map, "controls", {}, /*any_name=*/true);
    if (map.size() == 0) r_.fail(map, "expected at least one control", "controls");
    std::vector<ControlEntry> out;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string path = "controls." + it->first.Scalar();
      const std::string id = identifier(it->first, path);
      read_control(it->second, id, path, tasks, out);
    }
    return out;
  }

  // A setting's values: one scalar, or a list of them (a setting axis).
  std::vector<std::string> setting_values(const Node& n, const std::string& path) const {
    if (n.IsSequence()) return name_list(n, path);
    return {r_.string(n, path)};
  }

  void read_control(const Node& n, const std::string& id, const std::string& path,
                    const std::vector<TaskEntry>& tasks, std::vector<ControlEntry>& out) const {
    r_.expect_map(n, path);
    r_.check_keys(n, path, {"scheme", "template", "automaton", "method"});
    const ControlScheme scheme =
        choose(r_.require(n, "scheme", path), path + ".scheme", study::kSchemeNames);
    const char* scheme_text = study::scheme_name(scheme);
    for (const char* key : {"template", "automaton"}) {
      if (n[key] && scheme != ControlScheme::kTemplate) {
        r_.fail(n[key],
                std::string(key) + " belongs to the template scheme, not '" + scheme_text + "'",
                YamlReader::join(path, key));
      }
    }
    if (n["method"] && scheme != ControlScheme::kArbitration) {
      r_.fail(n["method"],
              std::string("method belongs to the arbitration scheme, not '") + scheme_text + "'",
              path + ".method");
    }
    if (std::none_of(tasks.begin(), tasks.end(),
                     [&](const TaskEntry& t) { return task_fits(t.spec.kind, scheme); })) {
      r_.fail(n["scheme"],
              "control '" + id + "' (" + scheme_text + ") runs none of the tasks (" + kFits + ")",
              path + ".scheme");
    }
    std::vector<ControlEntry> expanded{{id, {}, n.Mark().line + 1}};
    expanded[0].spec.scheme = scheme;
    if (scheme == ControlScheme::kTemplate) {
      expanded = expand_templates(n, path, expanded);
      if (const Node a = n["automaton"]) expanded = expand_automaton(a, path, expanded);
    }
    if (scheme == ControlScheme::kArbitration) {
      expanded = expand_methods(r_.require(n, "method", path), path, expanded);
    }
    out.insert(out.end(), expanded.begin(), expanded.end());
  }

  std::vector<ControlEntry> expand_templates(const Node& n, const std::string& path,
                                             const std::vector<ControlEntry>& in) const {
    const Node t = r_.require(n, "template", path);
    const std::vector<std::string> names = setting_values(t, path + ".template");
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (Expected<sct::Template> loaded = sct::resolve_template(names[i]); !loaded) {
        const Node at = t.IsSequence() ? t[i] : t;
        const std::string at_path =
            t.IsSequence() ? YamlReader::index(path + ".template", i) : path + ".template";
        r_.fail(at, "template '" + names[i] + "' does not load: " + loaded.error().str(), at_path);
      }
    }
    return times(in, names, t.IsSequence(),
                 [](ControlEntry& c, const std::string& v) { c.spec.template_name = v; });
  }

  std::vector<ControlEntry> expand_automaton(const Node& a, const std::string& path,
                                             const std::vector<ControlEntry>& in) const {
    std::vector<std::string> values;
    if (a.IsSequence()) {
      for (std::size_t i = 0; i < a.size(); ++i) {
        const bool on = r_.boolean(a[i], YamlReader::index(path + ".automaton", i));
        if (std::find(values.begin(), values.end(), on ? "auto" : "hand") != values.end()) {
          r_.fail(a[i], "'" + a[i].Scalar() + "' is listed twice",
                  YamlReader::index(path + ".automaton", i));
        }
        values.emplace_back(on ? "auto" : "hand");
      }
    } else {
      values.emplace_back(r_.boolean(a, path + ".automaton") ? "auto" : "hand");
    }
    return times(in, values, a.IsSequence(),
                 [](ControlEntry& c, const std::string& v) { c.spec.automaton = v == "auto"; });
  }

  std::vector<ControlEntry> expand_methods(const Node& m, const std::string& path,
                                           const std::vector<ControlEntry>& in) const {
    const std::vector<std::string> methods = setting_values(m, path + ".method");
    const std::vector<std::string> known(std::begin(study::kArbitrationMethodNames),
                                         std::end(study::kArbitrationMethodNames));
    for (std::size_t i = 0; i < methods.size(); ++i) {
      if (std::find(known.begin(), known.end(), methods[i]) == known.end()) {
        r_.fail(m.IsSequence() ? m[i] : m,
                "'" + methods[i] + "' is not one of " + comma_list(known) +
                    did_you_mean(methods[i], known),
                m.IsSequence() ? YamlReader::index(path + ".method", i) : path + ".method");
      }
    }
    return times(in, methods, m.IsSequence(),
                 [](ControlEntry& c, const std::string& v) { c.spec.arbitration_method = v; });
  }

  // Each control of `in` once per value; a setting axis (a list) adds "-<value>" to the id.
  template <typename F>
  static std::vector<ControlEntry> times(const std::vector<ControlEntry>& in,
                                         const std::vector<std::string>& values, bool axis, F set) {
    std::vector<ControlEntry> out;
    for (const ControlEntry& c : in) {
      for (const std::string& v : values) {
        out.push_back(c);
        set(out.back(), v);
        if (axis) out.back().id += "-" + v;
      }
    }
    return out;
  }

  // Preset names (assets/participants) or participant files, relative to the spec's folder.
  void read_users(const Node& n, BatchSpec& s) const {
    const std::vector<std::string> names = name_list(n, "users");
    const std::vector<std::string> presets = study::participant_preset_names();
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string path = YamlReader::index("users", i);
      const bool file = study::names_participant_file(names[i]);
      if (!file && std::find(presets.begin(), presets.end(), names[i]) == presets.end()) {
        r_.fail(n[i],
                "'" + names[i] + "' is not one of " + comma_list(presets) +
                    did_you_mean(names[i], presets),
                path);
      }
      std::filesystem::path at = names[i];
      if (file && at.is_relative()) at = std::filesystem::path(r_.file()).parent_path() / at;
      std::string text;
      Expected<study::ParticipantModel> m =
          file ? read_participant(names[i], at.string(), text)
               : study::load_participant_file(study::participants_dir() + "/" + names[i] + ".yaml");
      if (!m) {
        r_.fail(n[i],
                std::string(file ? "participant file '" : "participant preset '") + names[i] +
                    "' does not load: " + m.error().str(),
                path);
      }
      for (std::size_t k = 0; k < s.users.size(); ++k) {
        if (s.users[k].name == m->name) {
          r_.fail(n[i],
                  "'" + names[i] + "' is participant '" + m->name + "', as users[" +
                      std::to_string(k) + "] is: each user needs its own name",
                  path);
        }
      }
      s.users.push_back(std::move(m.value()));
      if (file) s.participant_files.emplace_back(names[i], std::move(text));
    }
  }

  Expected<study::ParticipantModel> read_participant(const std::string& entry,
                                                     const std::string& path,
                                                     std::string& text) const {
    if (stored_ != nullptr) {
      for (const auto& [e, t] : *stored_) {
        if (e == entry) {
          text = t;
          return study::load_participant_string(text, entry);
        }
      }
      return Diagnostic{entry, 0, 0, "not stored with the spec", ""};
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) return Diagnostic{path, 0, 0, "cannot read the participant file", ""};
    std::ostringstream t;
    t << in.rdbuf();
    text = t.str();
    return study::load_participant_string(text, path);
  }

  // A list of seeds, or {first: F, count: K} for F, F+1, ..., F+K-1.
  std::vector<std::uint64_t> read_seeds(const Node& n) const {
    std::vector<std::uint64_t> out;
    if (n.IsMap()) {
      r_.check_keys(n, "seeds", {"first", "count"});
      const auto first =
          static_cast<std::uint64_t>(whole(r_.require(n, "first", "seeds"), "seeds.first", 0));
      const auto count =
          static_cast<std::uint64_t>(whole(r_.require(n, "count", "seeds"), "seeds.count", 1));
      if (count > 1000000) r_.fail(n["count"], "at most 1000000 seeds", "seeds.count");
      for (std::uint64_t k = 0; k < count; ++k) out.push_back(first + k);
      return out;
    }
    if (!n.IsSequence() || n.size() == 0) {
      r_.fail(n, "expected a list of seeds or {first: F, count: K}", "seeds");
    }
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string path = YamlReader::index("seeds", i);
      const auto seed = static_cast<std::uint64_t>(whole(n[i], path, 0));
      if (std::find(out.begin(), out.end(), seed) != out.end()) {
        r_.fail(n[i], "seed " + std::to_string(seed) + " is listed twice", path);
      }
      out.push_back(seed);
    }
    return out;
  }

  RecordSpec read_record(const Node& n) const {
    r_.expect_map(n, "record");
    r_.check_keys(n, "record", {"samples_hz", "events", "input_recording"});
    RecordSpec r;
    if (const Node s = n["samples_hz"]) {
      r.samples_hz = r_.number(s, "record.samples_hz");
      if (!(r.samples_hz >= 0.0 && r.samples_hz <= 1000.0)) {
        r_.fail(s, "samples_hz must lie in [0, 1000] (0: none; the control loop runs at 1 kHz)",
                "record.samples_hz");
      }
    }
    if (const Node e = n["events"]) r.events = r_.boolean(e, "record.events");
    if (const Node i = n["input_recording"]) {
      r.input_recording = r_.boolean(i, "record.input_recording");
    }
    return r;
  }

  // sct_trial runs `scstudio trials`: the automaton on, one of its tasks' templates.
  static bool control_fits(const TaskEntry& t, const ControlEntry& c) {
    if (!task_fits(t.spec.kind, c.spec.scheme)) return false;
    return t.spec.kind != TaskKind::kSctTrial ||
           (c.spec.automaton && study::trial_task_for_template(c.spec.template_name, t.scene));
  }

  static void expand(BatchSpec& s, const std::vector<std::string>& robots,
                     const std::vector<TaskEntry>& tasks, const std::vector<ControlEntry>& controls,
                     const std::vector<std::uint64_t>& seeds) {
    for (const std::string& robot : robots) {
      for (const TaskEntry& t : tasks) {
        for (const ControlEntry& c : controls) {
          if (!control_fits(t, c)) {
            ++s.unfit_combinations;
            continue;
          }
          study::Condition cond;
          cond.id = robot + "." + t.id + "." + c.id;
          cond.robot = robot;
          cond.scene = t.scene;
          cond.control = c.spec;
          cond.task = t.spec;
          cond.line = c.line;
          s.conditions.push_back(std::move(cond));
        }
      }
    }
    for (std::size_t ci = 0; ci < s.conditions.size(); ++ci) {
      for (std::size_t u = 0; u < s.users.size(); ++u) {
        for (std::uint64_t seed : seeds) {
          BatchRun r;
          r.index = static_cast<int>(s.runs.size());
          r.condition = static_cast<int>(ci);
          r.user = static_cast<int>(u);
          r.seed = seed;
          r.participant_id =
              s.conditions[ci].id + "/" + s.users[u].name + "/seed-" + std::to_string(seed);
          s.runs.push_back(std::move(r));
        }
      }
    }
  }

  YamlReader r_;
  const ParticipantFiles* stored_;
};

// The study log's protocol for the batch: one condition per robot x task x control. Its
// first line names the spec's hash, so two specs never share a protocol.
std::string protocol_yaml(const BatchSpec& s) {
  YAML::Emitter out;
  out << YAML::Comment("generated by scstudio batch from spec '" + s.id + "' (sha256 " + s.sha256 +
                       ")");
  out << YAML::BeginMap;
  out << YAML::Key << "id" << YAML::Value << s.id;
  out << YAML::Key << "title" << YAML::Value << (s.title.empty() ? s.id : s.title);
  out << YAML::Key << "design" << YAML::Value << "between";
  out << YAML::Key << "order" << YAML::Value << "fixed";
  if (s.record.samples_hz > 0.0) {
    out << YAML::Key << "sample_rate_hz" << YAML::Value << s.record.samples_hz;
  }
  out << YAML::Key << "conditions" << YAML::Value << YAML::BeginSeq;
  for (const study::Condition& c : s.conditions) {
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << c.id;
    out << YAML::Key << "robot" << YAML::Value << c.robot;
    out << YAML::Key << "scene" << YAML::Value << c.scene;
    out << YAML::Key << "control" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "scheme" << YAML::Value << study::scheme_name(c.control.scheme);
    if (c.control.scheme == ControlScheme::kTemplate) {
      out << YAML::Key << "template" << YAML::Value << c.control.template_name;
      out << YAML::Key << "automaton" << YAML::Value << c.control.automaton;
    }
    if (c.control.scheme == ControlScheme::kArbitration) {
      out << YAML::Key << "method" << YAML::Value << c.control.arbitration_method;
    }
    out << YAML::EndMap;
    out << YAML::Key << "task" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "kind" << YAML::Value << study::task_name(c.task.kind);
    if (!c.task.objects.empty()) {
      out << YAML::Key << "objects" << YAML::Value << YAML::Flow << c.task.objects;
    }
    out << YAML::Key << "time_limit_s" << YAML::Value << c.task.time_limit_s;
    out << YAML::EndMap;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace

Expected<BatchSpec> load_batch_spec_string(const std::string& yaml, const std::string& source_name,
                                           const ParticipantFiles* stored) {
  Expected<YAML::Node> root = load_yaml_string(yaml, source_name);
  if (!root) return root.error();
  Expected<BatchSpec> s =
      parse_yaml(source_name, [&] { return Parser(source_name, stored).parse(root.value()); });
  if (!s) return s;
  s->source = source_name;
  s->text = yaml;
  // The participant files are part of the spec: a changed one is another spec. (Without
  // them the hash is the file's, as before they existed.)
  std::string hashed = yaml;
  for (const auto& file : s->participant_files)
    hashed += std::string("\0participant\0", 13) + file.second;
  s->sha256 = study::sha256_hex(hashed);
  s->protocol_yaml = protocol_yaml(*s);
  // The study log's readers load the protocol: it must be one (the spec's checks are its).
  if (Expected<study::Protocol> p = study::load_protocol_string(s->protocol_yaml, source_name);
      !p) {
    return Diagnostic{source_name, 0, 0,
                      "internal error: the spec's study protocol does not load: " + p.error().str(),
                      ""};
  }
  return s;
}

Expected<BatchSpec> load_batch_spec_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Diagnostic{path, 0, 0, "cannot read the batch spec", ""};
  std::ostringstream text;
  text << in.rdbuf();
  return load_batch_spec_string(text.str(), path);
}

std::string participant_files_json(const ParticipantFiles& files) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& [entry, text] : files) j.push_back({entry, text});
  return j.dump();
}

ParticipantFiles participant_files_from_json(const std::string& json) {
  ParticipantFiles out;
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (!j.is_array()) return out;
  for (const nlohmann::json& f : j) {
    if (f.is_array() && f.size() == 2 && f[0].is_string() && f[1].is_string()) {
      out.emplace_back(f[0].get<std::string>(), f[1].get<std::string>());
    }
  }
  return out;
}

std::string Shard::str() const { return std::to_string(index) + "/" + std::to_string(count); }

Expected<Shard> parse_shard(const std::string& text, const std::string& what) {
  const std::size_t slash = text.find('/');
  const auto bad = [&] {
    return Diagnostic{"", 0, 0, what + ": '" + text + "' is not a shard I/N (0 <= I < N, e.g. 0/4)",
                      ""};
  };
  if (slash == std::string::npos) return bad();
  const std::string i = text.substr(0, slash), n = text.substr(slash + 1);
  const auto digits = [](const std::string& s) {
    return !s.empty() && s.size() < 9 &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (!digits(i) || !digits(n)) return bad();
  Shard s{std::stoi(i), std::stoi(n)};
  if (s.count < 1 || s.index >= s.count) return bad();
  return s;
}

}  // namespace scs::batch
