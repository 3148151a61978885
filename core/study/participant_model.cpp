#include "core/study/participant_model.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/common/shipped_files.h"
#include "core/common/yaml_reader.h"
#include "core/robot/robot_registry.h"

namespace scs::study {
namespace {

using Node = YAML::Node;

constexpr double kNoBound = std::numeric_limits<double>::infinity();

class Parser {
 public:
  explicit Parser(const std::string& file) : r_(file) {}

  ParticipantModel parse(const Node& root) const {
    ParticipantModel m;
    r_.expect_map(root, "");
    r_.check_keys(root, "",
                  {"name", "description", "reaction_time_s", "error_rate", "axis_preference",
                   "autonomy_button", "direct", "shelf"});
    m.name = name(r_.require(root, "name", ""));
    if (const Node d = root["description"]) m.description = r_.string(d, "description");
    m.reaction_time_s = reaction(r_.require(root, "reaction_time_s", ""));
    m.error_rate = fraction(r_.require(root, "error_rate", ""), "error_rate");
    m.axis_preference = axis(r_.require(root, "axis_preference", ""));
    const Node a = section(root, "autonomy_button", {"delay_s"});
    m.autonomy_press_delay_s = range(r_.require(a, "delay_s", "autonomy_button"),
                                     "autonomy_button.delay_s", 0.0, kNoBound);
    const Node d = section(root, "direct", {"misjudge_max_rad"});
    m.direct_misjudge_max_rad = bounded(r_.require(d, "misjudge_max_rad", "direct"),
                                        "direct.misjudge_max_rad", 0.0, 3.141592653589793);
    m.shelf = shelf(section(root, "shelf",
                            {"press_interval_s", "press_reaction_max_s", "approach_height_jitter_m",
                             "mode_switching"}));
    return m;
  }

 private:
  // Names become group names and parts of batch run keys: letters, digits, '_' and '-'.
  std::string name(const Node& n) const {
    const std::string s = r_.string(n, "name");
    const bool ok = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
    });
    if (!ok) r_.fail(n, "'" + s + "' is not a name (letters, digits, '_' and '-')", "name");
    return s;
  }

  Node section(const Node& root, const char* key, std::initializer_list<const char*> keys) const {
    const Node n = r_.require(root, key, "");
    r_.expect_map(n, key);
    r_.check_keys(n, key, keys);
    return n;
  }

  double bounded(const Node& n, const std::string& path, double lo, double hi) const {
    const double v = r_.number(n, path);
    if (v < lo || v > hi) {
      r_.fail(n, "expected a number in [" + num(lo) + ", " + num(hi) + "], got " + n.Scalar(),
              path);
    }
    return v;
  }
  double fraction(const Node& n, const std::string& path) const {
    return bounded(n, path, 0.0, 1.0);
  }
  double non_negative(const Node& n, const std::string& path) const {
    const double v = r_.number(n, path);
    if (v < 0.0) r_.fail(n, "expected a number >= 0, got " + n.Scalar(), path);
    return v;
  }

  // [min, max] within [lo, hi].
  UniformRange range(const Node& n, const std::string& path, double lo, double hi) const {
    if (!n.IsSequence() || n.size() != 2) {
      r_.fail(n,
              "expected a range [min, max], got " + (n.IsSequence()
                                                         ? std::to_string(n.size()) + " entries"
                                                         : std::string(YamlReader::kind_name(n))),
              path);
    }
    UniformRange r;
    r.min = r_.number(n[0], YamlReader::index(path, 0));
    r.max = r_.number(n[1], YamlReader::index(path, 1));
    if (r.min < lo) {
      r_.fail(n[0], "the range's min must be >= " + num(lo) + ", got " + n[0].Scalar(),
              YamlReader::index(path, 0));
    }
    if (r.max > hi) {
      r_.fail(n[1], "the range's max must be <= " + num(hi) + ", got " + n[1].Scalar(),
              YamlReader::index(path, 1));
    }
    if (r.max < r.min) {
      r_.fail(n, "the range's max " + n[1].Scalar() + " is below its min " + n[0].Scalar(), path);
    }
    return r;
  }

  ReactionTimeModel reaction(const Node& n) const {
    const std::string path = "reaction_time_s";
    r_.expect_map(n, path);
    r_.check_keys(n, path, {"fast_probability", "fast", "slow"});
    ReactionTimeModel m;
    m.fast_probability =
        fraction(r_.require(n, "fast_probability", path), path + ".fast_probability");
    m.fast_s = range(r_.require(n, "fast", path), path + ".fast", 0.0, kNoBound);
    m.slow_s = range(r_.require(n, "slow", path), path + ".slow", 0.0, kNoBound);
    return m;
  }

  AxisPreference axis(const Node& n) const {
    const std::string s = r_.string(n, "axis_preference");
    if (s == "best") return AxisPreference::kBest;
    if (s == "any_helpful") return AxisPreference::kAnyHelpful;
    const std::vector<std::string> names = {"best", "any_helpful"};
    r_.fail(n, "'" + s + "' is not one of best, any_helpful" + did_you_mean(s, names),
            "axis_preference");
  }

  ShelfParticipant shelf(const Node& n) const {
    ShelfParticipant s;
    s.press_interval_s =
        range(r_.require(n, "press_interval_s", "shelf"), "shelf.press_interval_s", 0.0, kNoBound);
    s.press_reaction_max_s =
        non_negative(r_.require(n, "press_reaction_max_s", "shelf"), "shelf.press_reaction_max_s");
    s.approach_height_jitter_m = non_negative(r_.require(n, "approach_height_jitter_m", "shelf"),
                                              "shelf.approach_height_jitter_m");
    const std::string path = "shelf.mode_switching";
    const Node m = r_.require(n, "mode_switching", "shelf");
    r_.expect_map(m, path);
    r_.check_keys(m, path, {"helps_cos", "helps_min_m", "accept_cos", "accept_ratio"});
    s.helps_cos = range(r_.require(m, "helps_cos", path), path + ".helps_cos", -1.0, 1.0);
    s.helps_min_m = non_negative(r_.require(m, "helps_min_m", path), path + ".helps_min_m");
    s.accept_cos = range(r_.require(m, "accept_cos", path), path + ".accept_cos", -1.0, 1.0);
    s.accept_ratio =
        range(r_.require(m, "accept_ratio", path), path + ".accept_ratio", 0.0, kNoBound);
    return s;
  }

  static std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  YamlReader r_;
};

}  // namespace

const UniformRange& ReactionTimeModel::pick(std::mt19937_64& rng) const {
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng) < fast_probability ? fast_s : slow_s;
}

double ReactionTimeModel::draw(std::mt19937_64& rng) const {
  const UniformRange& r = pick(rng);
  return r.min + std::uniform_real_distribution<double>(0.0, 1.0)(rng) * (r.max - r.min);
}

const char* axis_preference_name(AxisPreference a) {
  return a == AxisPreference::kBest ? "best" : "any_helpful";
}

ParticipantModel builtin_participant(bool beginner) {
  ParticipantModel m;
  if (beginner) {
    m.name = "beginner";
    m.reaction_time_s = {0.3, {0.04, 0.09}, {0.2, 0.9}};
    m.error_rate = 0.35;
    m.axis_preference = AxisPreference::kAnyHelpful;
    m.autonomy_press_delay_s = {0.2, 0.9};  // the slow range: a decision
    m.shelf.press_interval_s = {0.35, 0.6};
    m.shelf.press_reaction_max_s = 0.6;
    m.shelf.approach_height_jitter_m = 0.03;
    m.shelf.helps_cos = {0.2, 0.4};
    m.shelf.accept_cos = {0.75, 0.9};
    m.shelf.accept_ratio = {2.5, 3.5};
  } else {
    m.name = "expert";
    m.reaction_time_s = {0.9, {0.02, 0.08}, {0.12, 0.35}};
    m.error_rate = 0.05;
    m.axis_preference = AxisPreference::kBest;
    m.autonomy_press_delay_s = {0.12, 0.35};
    m.shelf.press_interval_s = {0.25, 0.4};
    m.shelf.press_reaction_max_s = 0.3;
    m.shelf.approach_height_jitter_m = 0.02;
    m.shelf.helps_cos = {0.2, 0.4};
    m.shelf.accept_cos = {0.6, 0.8};
    m.shelf.accept_ratio = {1.5, 2.5};
  }
  m.direct_misjudge_max_rad = 0.8;
  m.shelf.helps_min_m = 0.004;
  return m;
}

Expected<ParticipantModel> load_participant_string(const std::string& yaml,
                                                   const std::string& source_name) {
  Expected<YAML::Node> root = load_yaml_string(yaml, source_name);
  if (!root) return root.error();
  return parse_yaml(source_name, [&] { return Parser(source_name).parse(root.value()); });
}

Expected<ParticipantModel> load_participant_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Diagnostic{path, 0, 0, "cannot read the participant file", ""};
  std::ostringstream text;
  text << in.rdbuf();
  return load_participant_string(text.str(), path);
}

std::string participants_dir() { return assets_dir() + "/participants"; }

std::vector<std::string> participant_preset_names() { return yaml_stems(participants_dir()); }

bool names_participant_file(const std::string& name_or_path) {
  const std::string ext = ".yaml";
  return name_or_path.find('/') != std::string::npos ||
         (name_or_path.size() > ext.size() &&
          name_or_path.compare(name_or_path.size() - ext.size(), ext.size(), ext) == 0);
}

Expected<ParticipantModel> resolve_participant(const std::string& name_or_path) {
  if (names_participant_file(name_or_path)) return load_participant_file(name_or_path);
  const std::vector<std::string> names = participant_preset_names();
  if (std::find(names.begin(), names.end(), name_or_path) == names.end()) {
    return Diagnostic{"", 0, 0,
                      "'" + name_or_path + "' is not one of " + comma_list(names) +
                          did_you_mean(name_or_path, names),
                      ""};
  }
  return load_participant_file(participants_dir() + "/" + name_or_path + ".yaml");
}

}  // namespace scs::study
