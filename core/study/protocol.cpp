#include "core/study/protocol.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/common/shipped_files.h"
#include "core/common/yaml_reader.h"
#include "core/robot/robot_registry.h"
#include "core/sct/sct_yaml.h"
#include "core/sim/scene.h"
#include "core/study/protocol_names.h"
#include "core/study/sct_trials.h"

namespace scs::study {
namespace {

namespace fs = std::filesystem;
using Node = YAML::Node;

constexpr Named<Design> kDesigns[] = {{"within", Design::kWithin}, {"between", Design::kBetween}};
constexpr Named<OrderDesign> kOrders[] = {{"latin_square", OrderDesign::kLatinSquare},
                                          {"fixed", OrderDesign::kFixed},
                                          {"random", OrderDesign::kRandom}};
constexpr Named<ItemKind> kItemKinds[] = {
    {"likert", ItemKind::kLikert}, {"choice", ItemKind::kChoice}, {"text", ItemKind::kText}};
constexpr Named<QuestionnaireKind> kStandard[] = {
    {"nasa_tlx", QuestionnaireKind::kNasaTlx},
    {"nasa_tlx_weighted", QuestionnaireKind::kNasaTlxWeighted},
    {"sus", QuestionnaireKind::kSus},
    {"ueq_s", QuestionnaireKind::kUeqS}};
constexpr const char* kLanguages[] = {"en", "de"};

class Parser {
 public:
  explicit Parser(const std::string& file) : r_(file) {}

  Protocol parse(const Node& root, const std::string& text) {
    Protocol p;
    p.text = text;
    r_.expect_map(root, "");
    r_.check_keys(root, "",
                  {"id", "title", "language", "design", "order", "seed", "trials_per_condition",
                   "practice_trials", "sample_rate_hz", "conditions", "end_questionnaires",
                   "questionnaires"});
    p.id = r_.string(r_.require(root, "id", ""), "id");
    p.title = r_.string(r_.require(root, "title", ""), "title");
    if (const Node n = root["language"]) p.language = language(n, "language");
    if (const Node n = root["design"]) p.design = choose(n, "design", kDesigns);
    if (const Node n = root["order"]) p.order = choose(n, "order", kOrders);
    if (const Node n = root["seed"]) p.seed = static_cast<std::uint64_t>(whole(n, "seed", 0));
    if (const Node n = root["trials_per_condition"]) {
      p.trials_per_condition = static_cast<int>(whole(n, "trials_per_condition", 1));
    }
    if (const Node n = root["practice_trials"]) {
      p.practice_trials = static_cast<int>(whole(n, "practice_trials", 0));
    }
    if (const Node n = root["sample_rate_hz"]) {
      p.sample_rate_hz = r_.number(n, "sample_rate_hz");
      if (!(p.sample_rate_hz > 0.0 && p.sample_rate_hz <= 1000.0)) {
        r_.fail(n, "sample_rate_hz must lie in (0, 1000] (the control loop runs at 1 kHz)",
                "sample_rate_hz");
      }
    }
    if (const Node n = root["questionnaires"]) read_custom_questionnaires(n, p);
    read_conditions(r_.require(root, "conditions", ""), p);
    if (const Node n = root["end_questionnaires"]) {
      p.end_questionnaires = questionnaire_refs(n, "end_questionnaires", p);
    }
    return p;
  }

 private:
  template <typename E, std::size_t N>
  E choose(const Node& n, const std::string& path, const Named<E> (&table)[N]) const {
    const std::string name = r_.string(n, path);
    for (const auto& e : table) {
      if (name == e.name) return e.value;
    }
    const std::vector<std::string> names = names_of(table);
    r_.fail(n, "'" + name + "' is not one of " + comma_list(names) + did_you_mean(name, names),
            path);
  }

  double whole(const Node& n, const std::string& path, double min) const {
    const double v = r_.number(n, path);
    if (v != std::floor(v) || v < min || v > 1e9) {
      r_.fail(n, "expected a whole number >= " + std::to_string(static_cast<int>(min)), path);
    }
    return v;
  }

  void read_conditions(const Node& list, Protocol& p) {
    if (!list.IsSequence() || list.size() == 0) {
      r_.fail(list, "expected a list of at least one condition", "conditions");
    }
    std::set<std::string> ids;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = YamlReader::index("conditions", i);
      Condition c = read_condition(list[i], path, p);
      if (!ids.insert(c.id).second) {
        r_.fail(list[i]["id"], "condition id '" + c.id + "' is used twice", path + ".id");
      }
      p.conditions.push_back(std::move(c));
    }
  }

  Condition read_condition(const Node& n, const std::string& path, const Protocol& p) {
    r_.expect_map(n, path);
    r_.check_keys(n, path,
                  {"id", "robot", "scene", "control", "task", "instructions", "questionnaires"});
    Condition c;
    c.line = n.Mark().line + 1;
    c.id = r_.string(r_.require(n, "id", path), path + ".id");
    const Node robot = r_.require(n, "robot", path);
    c.robot = r_.string(robot, path + ".robot");
    check_robot(robot, c.robot, path + ".robot");
    const Node scene_node = r_.require(n, "scene", path);
    c.scene = r_.string(scene_node, path + ".scene");
    const Scene scene = load_checked_scene(scene_node, c.scene, path + ".scene");
    c.control = read_control(r_.require(n, "control", path), path + ".control");
    c.task = read_task(r_.require(n, "task", path), path + ".task", c.control, scene);
    if (const Node s = n["instructions"]) read_instructions(s, path + ".instructions", p, c);
    if (const Node q = n["questionnaires"]) {
      c.questionnaires = questionnaire_refs(q, path + ".questionnaires", p);
    }
    return c;
  }

  std::string language(const Node& n, const std::string& path) const {
    const std::string name = r_.string(n, path);
    const std::vector<std::string>& known = study_languages();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      // Any two two-letter codes are close: suggest only for a longer name ('deu').
      const std::string hint = name.size() > 2 ? did_you_mean(name, known) : "";
      r_.fail(n,
              "'" + name + "' is not a language the participant's screen is translated into (" +
                  comma_list(known) + ")" + hint,
              path);
    }
    return name;
  }

  // A plain string, or a map language -> text that has the study's language.
  void read_instructions(const Node& n, const std::string& path, const Protocol& p,
                         Condition& c) const {
    if (!n.IsMap()) {
      c.instructions = r_.string(n, path);
      return;
    }
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = YamlReader::join(path, it->first.Scalar());
      const std::string lang = language(it->first, key);
      c.instructions_by_language[lang] = r_.string(it->second, key);
    }
    const auto own = c.instructions_by_language.find(p.language);
    if (own == c.instructions_by_language.end()) {
      r_.fail(n, "no instructions in '" + p.language + "', the study's language", path);
    }
    c.instructions = own->second;
  }

  void check_robot(const Node& n, const std::string& id, const std::string& path) const {
    std::vector<std::string> ids;
    for (const RobotSpec& s : RobotRegistry::builtin().robots()) ids.push_back(s.id);
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) {
      r_.fail(n, "no robot '" + id + "' (known: " + comma_list(ids) + ")" + did_you_mean(id, ids),
              path);
    }
  }

  Scene load_checked_scene(const Node& n, const std::string& name, const std::string& path) const {
    const std::vector<std::string> names = available_scene_names();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      r_.fail(
          n,
          "no scene '" + name + "' (known: " + comma_list(names) + ")" + did_you_mean(name, names),
          path);
    }
    Expected<Scene> scene = load_scene_by_name(name);
    if (!scene) r_.fail(n, "scene '" + name + "' does not load: " + scene.error().str(), path);
    return std::move(scene.value());
  }

  ControlSpec read_control(const Node& n, const std::string& path) const {
    r_.expect_map(n, path);
    r_.check_keys(n, path, {"scheme", "template", "automaton", "method", "hud"});
    ControlSpec c;
    c.scheme = choose(r_.require(n, "scheme", path), path + ".scheme", kSchemeNames);
    const bool is_template = c.scheme == ControlScheme::kTemplate;
    const bool is_arbitration = c.scheme == ControlScheme::kArbitration;
    for (const char* key : {"template", "automaton"}) {
      if (n[key] && !is_template) {
        r_.fail(n[key],
                std::string(key) + " belongs to the template scheme, not '" +
                    scheme_name(c.scheme) + "'",
                YamlReader::join(path, key));
      }
    }
    if (n["method"] && !is_arbitration) {
      r_.fail(n["method"],
              std::string("method belongs to the arbitration scheme, not '") +
                  scheme_name(c.scheme) + "'",
              path + ".method");
    }
    if (is_template) {
      const Node t = r_.require(n, "template", path);
      c.template_name = r_.string(t, path + ".template");
      if (Expected<sct::Template> loaded = sct::resolve_template(c.template_name); !loaded) {
        r_.fail(t, "template '" + c.template_name + "' does not load: " + loaded.error().str(),
                path + ".template");
      }
      if (const Node a = n["automaton"]) c.automaton = r_.boolean(a, path + ".automaton");
    }
    const bool dof =
        c.scheme == ControlScheme::kClassicModes || c.scheme == ControlScheme::kAdaptiveDof;
    c.hud = dof;
    if (const Node h = n["hud"]) {
      if (!dof && !is_arbitration) {
        r_.fail(h,
                std::string("hud belongs to the classic_modes, adaptive_dof and arbitration "
                            "schemes, not '") +
                    scheme_name(c.scheme) + "'",
                path + ".hud");
      }
      c.hud = r_.boolean(h, path + ".hud");
    }
    if (is_arbitration) {
      const Node m = r_.require(n, "method", path);
      c.arbitration_method = r_.string(m, path + ".method");
      const std::vector<std::string> methods(std::begin(kArbitrationMethodNames),
                                             std::end(kArbitrationMethodNames));
      if (std::find(methods.begin(), methods.end(), c.arbitration_method) == methods.end()) {
        r_.fail(m,
                "'" + c.arbitration_method + "' is not one of " + comma_list(methods) +
                    did_you_mean(c.arbitration_method, methods),
                path + ".method");
      }
    }
    return c;
  }

  TaskSpec read_task(const Node& n, const std::string& path, const ControlSpec& control,
                     const Scene& scene) const {
    r_.expect_map(n, path);
    r_.check_keys(n, path, {"kind", "objects", "time_limit_s"});
    TaskSpec t;
    const Node kind = r_.require(n, "kind", path);
    t.kind = choose(kind, path + ".kind", kTaskNames);
    check_task_fits(kind, t.kind, control.scheme, path + ".kind");
    if (t.kind == TaskKind::kSctTrial) check_sct_trial(kind, control, scene, path + ".kind");
    t.time_limit_s =
        r_.positive(r_.require(n, "time_limit_s", path), path + ".time_limit_s", "time_limit_s");
    if (const Node o = n["objects"]) {
      if (t.kind != TaskKind::kShelf) {
        r_.fail(o, "objects belong to the shelf task", path + ".objects");
      }
      t.objects = r_.strings(o, path + ".objects");
      std::vector<std::string> names;
      for (const SceneObject& so : scene.objects) names.push_back(so.name);
      for (std::size_t i = 0; i < t.objects.size(); ++i) {
        if (std::find(names.begin(), names.end(), t.objects[i]) == names.end()) {
          r_.fail(o[i],
                  "scene '" + scene.name + "' has no object '" + t.objects[i] + "'" +
                      did_you_mean(t.objects[i], names),
                  YamlReader::index(path + ".objects", i));
        }
      }
    } else if (t.kind == TaskKind::kShelf) {
      r_.fail(n, "the shelf task needs the objects to retrieve (objects: [...])", path);
    }
    return t;
  }

  // A task is measured by the scheme's own runner: say which pairs exist.
  void check_task_fits(const Node& at, TaskKind task, ControlScheme scheme,
                       const std::string& path) const {
    const bool fits = ((task == TaskKind::kTemplateGoal || task == TaskKind::kSctTrial) &&
                       scheme == ControlScheme::kTemplate) ||
                      (task == TaskKind::kShelf && (scheme == ControlScheme::kClassicModes ||
                                                    scheme == ControlScheme::kAdaptiveDof ||
                                                    scheme == ControlScheme::kDirect)) ||
                      (task == TaskKind::kReachGrasp &&
                       (scheme == ControlScheme::kArbitration || scheme == ControlScheme::kDirect));
    if (!fits) {
      r_.fail(at,
              std::string("task '") + task_name(task) + "' cannot be run with control scheme '" +
                  scheme_name(scheme) +
                  "' (template_goal: template; shelf: direct, classic_modes, adaptive_dof; "
                  "reach_grasp: arbitration, direct; sct_trial: template)",
              path);
    }
  }

  // `scstudio trials` runs the automaton on one of its tasks' templates.
  void check_sct_trial(const Node& at, const ControlSpec& control, const Scene& scene,
                       const std::string& path) const {
    if (!control.automaton) {
      r_.fail(at, "task 'sct_trial' runs the automaton: its control needs automaton: true", path);
    }
    if (!trial_task_for_template(control.template_name, scene.name)) {
      r_.fail(at,
              "task 'sct_trial' runs the templates of `scstudio trials` (pour, pick-and-place, "
              "drawer-open), not '" +
                  control.template_name + "'",
              path);
    }
  }

  void read_custom_questionnaires(const Node& map, Protocol& p) {
    r_.expect_map(map, "questionnaires");
    r_.check_keys(map, "questionnaires", {}, /*any_name=*/true);
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string id = it->first.as<std::string>();
      const std::string path = "questionnaires." + id;
      const std::vector<std::string> standard = standard_questionnaire_ids();
      if (std::find(standard.begin(), standard.end(), id) != standard.end()) {
        r_.fail(it->first, "'" + id + "' is a standard questionnaire: use it without defining it",
                path);
      }
      p.questionnaires.push_back(read_custom(it->second, id, path));
    }
  }

  Questionnaire read_custom(const Node& n, const std::string& id, const std::string& path) const {
    r_.expect_map(n, path);
    r_.check_keys(n, path, {"title", "items"});
    Questionnaire q;
    q.id = id;
    q.kind = QuestionnaireKind::kCustom;
    if (const Node t = n["title"]) q.title = r_.string(t, path + ".title");
    const Node items = r_.require(n, "items", path);
    if (!items.IsSequence() || items.size() == 0) {
      r_.fail(items, "expected a list of at least one item", path + ".items");
    }
    std::set<std::string> ids;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string ipath = YamlReader::index(path + ".items", i);
      CustomItem item = read_item(items[i], ipath);
      if (!ids.insert(item.id).second) {
        r_.fail(items[i]["id"], "item id '" + item.id + "' is used twice in '" + id + "'",
                ipath + ".id");
      }
      q.items.push_back(std::move(item));
    }
    return q;
  }

  CustomItem read_item(const Node& n, const std::string& path) const {
    r_.expect_map(n, path);
    r_.check_keys(n, path, {"id", "kind", "text", "points", "anchors", "options", "optional"});
    CustomItem item;
    item.id = r_.string(r_.require(n, "id", path), path + ".id");
    item.kind = choose(r_.require(n, "kind", path), path + ".kind", kItemKinds);
    item.text = r_.string(r_.require(n, "text", path), path + ".text");
    if (const Node o = n["optional"]) item.optional = r_.boolean(o, path + ".optional");
    if (item.kind == ItemKind::kLikert) {
      if (const Node pts = n["points"])
        item.points = static_cast<int>(whole(pts, path + ".points", 2));
      if (item.points > 11)
        r_.fail(n["points"], "a Likert item has at most 11 points", path + ".points");
      const Node anchors = r_.require(n, "anchors", path);
      const std::vector<std::string> a = r_.strings(anchors, path + ".anchors");
      if (a.size() != 2) {
        r_.fail(anchors, "anchors are two labels: [low, high]", path + ".anchors");
      }
      item.low_anchor = a[0];
      item.high_anchor = a[1];
    } else if (item.kind == ItemKind::kChoice) {
      const Node options = r_.require(n, "options", path);
      item.options = r_.strings(options, path + ".options");
      if (item.options.size() < 2) {
        r_.fail(options, "a choice needs at least two options", path + ".options");
      }
    }
    for (const char* key : {"points", "anchors"}) {
      if (n[key] && item.kind != ItemKind::kLikert) {
        r_.fail(n[key], std::string(key) + " belongs to a likert item",
                YamlReader::join(path, key));
      }
    }
    if (n["options"] && item.kind != ItemKind::kChoice) {
      r_.fail(n["options"], "options belong to a choice item", path + ".options");
    }
    return item;
  }

  std::vector<std::string> questionnaire_refs(const Node& n, const std::string& path,
                                              const Protocol& p) const {
    std::vector<std::string> ids = r_.strings(n, path);
    std::vector<std::string> known = standard_questionnaire_ids();
    for (const Questionnaire& q : p.questionnaires) known.push_back(q.id);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (std::find(known.begin(), known.end(), ids[i]) == known.end()) {
        r_.fail(n[i],
                "no questionnaire '" + ids[i] + "': define it under questionnaires, or use " +
                    comma_list(standard_questionnaire_ids()) + did_you_mean(ids[i], known),
                YamlReader::index(path, i));
      }
    }
    return ids;
  }

  YamlReader r_;
};

// The standard questionnaires the protocol names are listed as entries too.
void add_standard_questionnaires(Protocol& p) {
  std::set<std::string> used(p.end_questionnaires.begin(), p.end_questionnaires.end());
  for (const Condition& c : p.conditions)
    used.insert(c.questionnaires.begin(), c.questionnaires.end());
  for (const auto& s : kStandard) {
    if (used.count(s.name) != 0) p.questionnaires.push_back({s.name, s.value, s.name, {}, false});
  }
}

}  // namespace

const char* scheme_name(ControlScheme s) {
  for (const auto& e : kSchemeNames) {
    if (e.value == s) return e.name;
  }
  return "?";
}

const char* task_name(TaskKind t) {
  for (const auto& e : kTaskNames) {
    if (e.value == t) return e.name;
  }
  return "?";
}

const std::vector<std::string>& study_languages() {
  static const std::vector<std::string> languages(std::begin(kLanguages), std::end(kLanguages));
  return languages;
}

std::vector<std::string> standard_questionnaire_ids() { return names_of(kStandard); }

const Condition* Protocol::condition(const std::string& cid) const {
  for (const Condition& c : conditions) {
    if (c.id == cid) return &c;
  }
  return nullptr;
}

const Questionnaire* Protocol::questionnaire(const std::string& qid) const {
  for (const Questionnaire& q : questionnaires) {
    if (q.id == qid) return &q;
  }
  return nullptr;
}

Expected<Protocol> load_protocol_string(const std::string& yaml, const std::string& source_name) {
  Expected<YAML::Node> root = load_yaml_string(yaml, source_name);
  if (!root) return root.error();
  Expected<Protocol> p =
      parse_yaml(source_name, [&] { return Parser(source_name).parse(root.value(), yaml); });
  if (p) add_standard_questionnaires(p.value());
  return p;
}

Expected<Protocol> load_protocol_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Diagnostic{path, 0, 0, "cannot read the protocol file", ""};
  std::ostringstream text;
  text << in.rdbuf();
  return load_protocol_string(text.str(), path);
}

bool looks_like_protocol(const std::string& yaml, const std::string& path) {
  try {
    const YAML::Node root = YAML::Load(yaml);
    if (root.IsMap()) return root["conditions"] && !root["states"];
  } catch (const YAML::Exception&) {
    // Not YAML: the folder decides.
  }
  return fs::path(path).parent_path().filename() == "studies";
}

std::vector<int> participant_conditions(const Protocol& p, int number) {
  const int n = static_cast<int>(p.conditions.size());
  if (p.design == Design::kBetween) return {(std::max(number, 1) - 1) % std::max(n, 1)};
  return condition_order(p.order, n, number, p.seed);
}

std::string studies_dir() { return assets_dir() + "/studies"; }

std::vector<std::string> shipped_protocol_names() { return yaml_stems(studies_dir()); }

Expected<Protocol> resolve_protocol(const std::string& name_or_path) {
  Expected<std::string> path = resolve_shipped_yaml(name_or_path, studies_dir(), "protocol");
  if (!path.ok()) return path.error();
  return load_protocol_file(path.value());
}

}  // namespace scs::study
