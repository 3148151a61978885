#pragma once
// A study protocol (docs/study-protocol.md): the conditions a participant runs, in which
// order, how many trials, the instructions and the questionnaires. Read from YAML as
// strictly as the templates: every mistake is `file:line:col: message (key.path)`, with
// a did-you-mean for names that are close to a known one.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/study/counterbalancing.h"

namespace scs::study {

enum class Design { kWithin, kBetween };

// How the participant's input reaches the robot in a condition.
enum class ControlScheme {
  kDirect,        // the command moves the TCP
  kClassicModes,  // cardinal DoF modes (adaptive-dof paper's baseline)
  kAdaptiveDof,   // adaptive DoF suggestions (adaptive-dof paper)
  kTemplate,      // a Shared Control Template, with or without the automaton (sct paper)
  kArbitration,   // blending with an agent (adaptive-arbitration paper)
};
[[nodiscard]] const char* scheme_name(ControlScheme s);

// What ends a trial as a success.
enum class TaskKind {
  kTemplateGoal,  // the template reaches its goal state (with the trial judge of the task)
  kShelf,         // every object of `objects` is in the basket (adaptive DoF study task)
  kReachGrasp,    // the goal cubes are grasped in turn (arbitration study task)
  // One trial of `scstudio trials` (core/study/sct_trials.h): the automaton on from a
  // random hand start and object placement, judged by the sct paper's Table II criteria.
  // Headless only (batch sweeps); the template picks the task (trial_task_for_template).
  kSctTrial,
};
[[nodiscard]] const char* task_name(TaskKind t);

struct ControlSpec {
  ControlScheme scheme = ControlScheme::kDirect;
  std::string template_name;       // kTemplate: shipped name or file
  bool automaton = false;          // kTemplate: the automaton may be switched on
  std::string arbitration_method;  // kArbitration: adaptive, sa, discretized, direct
  // The participant sees the smart-glasses HUD (the participant window's HUD panel): by
  // default for the DoF schemes (the adaptive-DoF paper's glasses), on request
  // (`hud: true`) for arbitration (its paper shows none), never for the others.
  bool hud = false;
};

struct TaskSpec {
  TaskKind kind = TaskKind::kTemplateGoal;
  std::vector<std::string> objects;  // kShelf: scene objects to retrieve, in order
  double time_limit_s = 120.0;
};

struct Condition {
  std::string id;
  std::string robot;  // robot id (robots/<id>/robot.yaml)
  std::string scene;  // shipped scene name
  ControlSpec control;
  TaskSpec task;
  // Shown before the condition's first trial, in the study's language.
  std::string instructions;
  // `instructions: {en: ..., de: ...}`: the text in each language given (empty for a
  // plain string, which is in the study's language).
  std::map<std::string, std::string> instructions_by_language;
  std::vector<std::string> questionnaires;  // after the condition's last trial
  int line = 0;
};

enum class QuestionnaireKind { kNasaTlx, kNasaTlxWeighted, kSus, kUeqS, kCustom };

enum class ItemKind { kLikert, kChoice, kText };

struct CustomItem {
  std::string id;
  ItemKind kind = ItemKind::kLikert;
  std::string text;
  int points = 7;                       // kLikert: 1..points
  std::string low_anchor, high_anchor;  // kLikert: the labels of 1 and of `points`
  std::vector<std::string> options;     // kChoice
  bool optional = false;                // answers are required unless said otherwise
};

struct Questionnaire {
  std::string id;
  QuestionnaireKind kind = QuestionnaireKind::kCustom;
  std::string title;
  std::vector<CustomItem> items;  // kCustom
  bool optional = false;          // the standard forms: may be left empty as a whole
};

// The languages a study can be run in: the participant's screen and the questionnaires are
// translated into each (translations/scstudio_<language>.ts).
[[nodiscard]] const std::vector<std::string>& study_languages();  // en, de

struct Protocol {
  std::string id;
  std::string title;
  std::string language = "en";  // of the participant's screen and questionnaires
  Design design = Design::kWithin;
  OrderDesign order = OrderDesign::kLatinSquare;
  std::uint64_t seed = 1;  // of a random order
  int trials_per_condition = 1;
  int practice_trials = 0;  // per condition, before the measured trials
  double sample_rate_hz = 100.0;
  std::vector<Condition> conditions;
  std::vector<std::string> end_questionnaires;  // after the last condition
  // The custom questionnaires the protocol defines, and the standard ones it uses.
  std::vector<Questionnaire> questionnaires;
  std::string text;  // the file verbatim (the study log stores it with its hash)

  [[nodiscard]] const Condition* condition(const std::string& id) const;
  [[nodiscard]] const Questionnaire* questionnaire(const std::string& id) const;
};

// The standard questionnaires a protocol may name without defining them.
[[nodiscard]] std::vector<std::string> standard_questionnaire_ids();

[[nodiscard]] Expected<Protocol> load_protocol_string(const std::string& yaml,
                                                      const std::string& source_name);
[[nodiscard]] Expected<Protocol> load_protocol_file(const std::string& path);

// Whether a file's text is a protocol rather than a template: its top-level map has a
// `conditions` key and no `states` key (a template has states; a protocol never does). A
// text that is not YAML is a protocol when `path` lies in a folder named `studies`.
[[nodiscard]] bool looks_like_protocol(const std::string& yaml, const std::string& path);

// The conditions participant `number` (1-based) runs, in order (one for a between-subject
// design: conditions assigned in turn).
[[nodiscard]] std::vector<int> participant_conditions(const Protocol& p, int number);

// Shipped protocols (assets/studies/*.yaml).
[[nodiscard]] std::string studies_dir();
[[nodiscard]] std::vector<std::string> shipped_protocol_names();
[[nodiscard]] Expected<Protocol> resolve_protocol(const std::string& name_or_path);

}  // namespace scs::study
