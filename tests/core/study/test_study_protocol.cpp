// Study protocols: the shipped ones load and reproduce the papers' designs; every mistake
// an experimenter can make in one is reported with its exact text, line, column and key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/study/protocol.h"
#include "support/test_paths.h"

namespace scs::study {
namespace {

using ::testing::ElementsAre;

// A valid two-condition protocol; each case below breaks one line of it.
std::string protocol(const std::string& head, const std::string& first_condition,
                     const std::string& tail = "") {
  return "id: p\n"
         "title: A protocol\n" +
         head +
         "conditions:\n"
         "  - id: classic\n"
         "    robot: jaco\n"
         "    scene: shelf\n" +
         first_condition +
         "  - id: adaptive\n"
         "    robot: jaco\n"
         "    scene: shelf\n"
         "    control: {scheme: adaptive_dof}\n"
         "    task: {kind: shelf, objects: [shelf_can], time_limit_s: 240}\n" +
         tail;
}

const std::string kClassic =
    "    control: {scheme: classic_modes}\n"
    "    task: {kind: shelf, objects: [shelf_can], time_limit_s: 240}\n";

std::string error_of(const std::string& yaml) {
  const Expected<Protocol> p = load_protocol_string(yaml, "p.yaml");
  return p.ok() ? "loaded" : p.error().str();
}

TEST(StudyProtocol, TheShippedProtocolsReproduceThePapersDesigns) {
  EXPECT_THAT(shipped_protocol_names(),
              ElementsAre("arbitration-reach", "dof-shelf-jaco", "sct-pour-automaton"));
  const Expected<Protocol> dof = resolve_protocol("dof-shelf-jaco");
  ASSERT_TRUE(dof.ok()) << dof.error().str();
  ASSERT_EQ(dof->conditions.size(), 2u);
  EXPECT_EQ(dof->conditions[0].control.scheme, ControlScheme::kClassicModes);
  EXPECT_EQ(dof->conditions[1].control.scheme, ControlScheme::kAdaptiveDof);
  EXPECT_THAT(dof->conditions[1].task.objects, ElementsAre("shelf_can", "shelf_box"));
  EXPECT_THAT(dof->conditions[0].questionnaires, ElementsAre("nasa_tlx"));
  EXPECT_THAT(dof->end_questionnaires, ElementsAre("preference"));
  ASSERT_NE(dof->questionnaire("preference"), nullptr);
  EXPECT_EQ(dof->questionnaire("preference")->items[0].options.size(), 2u);
  EXPECT_EQ(dof->questionnaire("nasa_tlx")->kind, QuestionnaireKind::kNasaTlx);

  const Expected<Protocol> arb = resolve_protocol("arbitration-reach");
  ASSERT_TRUE(arb.ok()) << arb.error().str();
  ASSERT_EQ(arb->conditions.size(), 4u);
  for (const Condition& c : arb->conditions) {
    EXPECT_EQ(c.control.scheme, ControlScheme::kArbitration);
    EXPECT_EQ(c.control.arbitration_method, c.id);
  }
  // Four methods, Williams design: the first four participants start with each once.
  std::vector<int> firsts;
  for (int p = 1; p <= 4; ++p) firsts.push_back(participant_conditions(*arb, p).front());
  EXPECT_THAT(firsts, ::testing::UnorderedElementsAre(0, 1, 2, 3));

  const Expected<Protocol> sct = resolve_protocol("sct-pour-automaton");
  ASSERT_TRUE(sct.ok()) << sct.error().str();
  EXPECT_FALSE(sct->conditions[0].control.automaton);
  EXPECT_TRUE(sct->conditions[1].control.automaton);
  EXPECT_EQ(sct->conditions[1].control.template_name, "pour");
}

TEST(StudyProtocol, TheGlassesHudIsTheDofSchemesUnlessTheConditionSaysOtherwise) {
  const Expected<Protocol> p = load_protocol_string(
      protocol("", kClassic,
               "  - id: reach\n    robot: panda\n    scene: table\n"
               "    control: {scheme: arbitration, method: adaptive}\n"
               "    task: {kind: reach_grasp, time_limit_s: 60}\n"
               "  - id: reach_hud\n    robot: panda\n    scene: table\n"
               "    control: {scheme: arbitration, method: adaptive, hud: true}\n"
               "    task: {kind: reach_grasp, time_limit_s: 60}\n"
               "  - id: no_glasses\n    robot: jaco\n    scene: shelf\n"
               "    control: {scheme: adaptive_dof, hud: false}\n"
               "    task: {kind: shelf, objects: [shelf_can], time_limit_s: 240}\n"),
      "p.yaml");
  ASSERT_TRUE(p.ok()) << p.error().str();
  std::vector<bool> hud;
  for (const Condition& c : p->conditions) hud.push_back(c.control.hud);
  EXPECT_THAT(hud, ElementsAre(true, true, false, true, false));
}

TEST(StudyProtocol, TheFileIsKeptVerbatimForTheStudyLog) {
  const std::string yaml = protocol("", kClassic);
  const Expected<Protocol> p = load_protocol_string(yaml, "p.yaml");
  ASSERT_TRUE(p.ok()) << p.error().str();
  EXPECT_EQ(p->text, yaml);
  EXPECT_EQ(p->conditions[0].line, 4);
}

TEST(StudyProtocol, ABetweenSubjectDesignAssignsConditionsInTurn) {
  const Expected<Protocol> p = load_protocol_string(protocol("design: between\n", kClassic), "p");
  ASSERT_TRUE(p.ok()) << p.error().str();
  EXPECT_THAT(participant_conditions(*p, 1), ElementsAre(0));
  EXPECT_THAT(participant_conditions(*p, 2), ElementsAre(1));
  EXPECT_THAT(participant_conditions(*p, 3), ElementsAre(0));
}

struct Mistake {
  const char* what;
  std::string yaml;
  std::string message;
};

TEST(StudyProtocol, EachMistakeGetsItsExactMessageLineColumnAndKey) {
  const std::vector<Mistake> cases = {
      {"misspelt top-level key", protocol("trails_per_condition: 3\n", kClassic),
       "p.yaml:3:1: unknown key 'trails_per_condition'; did you mean 'trials_per_condition'? "
       "(trails_per_condition)"},
      {"no title", "id: p\nconditions: []\n", "p.yaml:1:1: missing required key 'title' (title)"},
      {"no conditions", "id: p\ntitle: t\nconditions: []\n",
       "p.yaml:3:13: expected a list of at least one condition (conditions)"},
      {"unknown design", protocol("design: crossover\n", kClassic),
       "p.yaml:3:9: 'crossover' is not one of within, between (design)"},
      {"misspelt order", protocol("order: latin_sqare\n", kClassic),
       "p.yaml:3:8: 'latin_sqare' is not one of latin_square, fixed, random; did you mean "
       "'latin_square'? (order)"},
      {"fractional trials", protocol("trials_per_condition: 2.5\n", kClassic),
       "p.yaml:3:23: expected a whole number >= 1 (trials_per_condition)"},
      {"negative practice", protocol("practice_trials: -1\n", kClassic),
       "p.yaml:3:18: expected a whole number >= 0 (practice_trials)"},
      {"sample rate above the loop", protocol("sample_rate_hz: 2000\n", kClassic),
       "p.yaml:3:17: sample_rate_hz must lie in (0, 1000] (the control loop runs at 1 kHz) "
       "(sample_rate_hz)"},
      {"duplicate condition id",
       protocol("", kClassic, "  - id: classic\n    robot: jaco\n    scene: shelf\n" + kClassic),
       "p.yaml:14:9: condition id 'classic' is used twice (conditions[2].id)"},
      {"misspelt robot",
       "id: p\ntitle: t\nconditions:\n  - id: a\n    robot: jacco\n    scene: shelf\n" + kClassic,
       "p.yaml:5:12: no robot 'jacco' (known: edan, jaco, justin, panda); did you mean 'jaco'? "
       "(conditions[0].robot)"},
      {"unknown scene",
       "id: p\ntitle: t\nconditions:\n  - id: a\n    robot: jaco\n    scene: attic\n" + kClassic,
       "p.yaml:6:12: no scene 'attic' (known: kitchen, shelf, table) (conditions[0].scene)"},
      {"misspelt scheme",
       protocol("",
                "    control: {scheme: adaptive_doff}\n"
                "    task: {kind: shelf, objects: [shelf_can], time_limit_s: 240}\n"),
       "p.yaml:7:23: 'adaptive_doff' is not one of direct, classic_modes, adaptive_dof, template, "
       "arbitration; did you mean 'adaptive_dof'? (conditions[0].control.scheme)"},
      {"automaton without a template",
       protocol("",
                "    control: {scheme: classic_modes, automaton: true}\n"
                "    task: {kind: shelf, objects: [shelf_can], time_limit_s: 240}\n"),
       "p.yaml:7:49: automaton belongs to the template scheme, not 'classic_modes' "
       "(conditions[0].control.automaton)"},
      {"a HUD on the template scheme",
       protocol("",
                "    control: {scheme: template, template: grasp, hud: true}\n"
                "    task: {kind: template_goal, time_limit_s: 60}\n"),
       "p.yaml:7:55: hud belongs to the classic_modes, adaptive_dof and arbitration schemes, "
       "not 'template' (conditions[0].control.hud)"},
      {"template that does not exist",
       protocol("",
                "    control: {scheme: template, template: poor}\n"
                "    task: {kind: template_goal, time_limit_s: 60}\n"),
       "p.yaml:7:43: template 'poor' does not load: poor: no such template file, and no shipped "
       "template of that name (shipped: drawer-open, grasp, pick-and-place, pour, push-cube) "
       "(conditions[0].control.template)"},
      {"unknown arbitration method",
       protocol("",
                "    control: {scheme: arbitration, method: blended}\n"
                "    task: {kind: reach_grasp, time_limit_s: 60}\n"),
       "p.yaml:7:44: 'blended' is not one of adaptive, sa, discretized, direct "
       "(conditions[0].control.method)"},
      {"task the scheme cannot run",
       protocol("",
                "    control: {scheme: classic_modes}\n"
                "    task: {kind: reach_grasp, time_limit_s: 60}\n"),
       "p.yaml:8:18: task 'reach_grasp' cannot be run with control scheme 'classic_modes' "
       "(template_goal: template; shelf: direct, classic_modes, adaptive_dof; reach_grasp: "
       "arbitration, direct; sct_trial: template) (conditions[0].task.kind)"},
      {"an sct_trial without the automaton",
       protocol("",
                "    control: {scheme: template, template: pour}\n"
                "    task: {kind: sct_trial, time_limit_s: 60}\n"),
       "p.yaml:8:18: task 'sct_trial' runs the automaton: its control needs automaton: true "
       "(conditions[0].task.kind)"},
      {"an sct_trial of a template `trials` does not run",
       protocol("",
                "    control: {scheme: template, template: grasp, automaton: true}\n"
                "    task: {kind: sct_trial, time_limit_s: 60}\n"),
       "p.yaml:8:18: task 'sct_trial' runs the templates of `scstudio trials` (pour, "
       "pick-and-place, drawer-open), not 'grasp' (conditions[0].task.kind)"},
      {"no time limit",
       protocol("",
                "    control: {scheme: classic_modes}\n"
                "    task: {kind: shelf, objects: [shelf_can]}\n"),
       "p.yaml:8:11: missing required key 'time_limit_s' (conditions[0].task.time_limit_s)"},
      {"zero time limit",
       protocol("",
                "    control: {scheme: classic_modes}\n"
                "    task: {kind: shelf, objects: [shelf_can], time_limit_s: 0}\n"),
       "p.yaml:8:61: time_limit_s must be > 0, got 0 (conditions[0].task.time_limit_s)"},
      {"object not in the scene",
       protocol("",
                "    control: {scheme: classic_modes}\n"
                "    task: {kind: shelf, objects: [shelf_cann], time_limit_s: 240}\n"),
       "p.yaml:8:35: scene 'shelf' has no object 'shelf_cann'; did you mean 'shelf_can'? "
       "(conditions[0].task.objects[0])"},
      {"shelf task without objects",
       protocol("",
                "    control: {scheme: classic_modes}\n"
                "    task: {kind: shelf, time_limit_s: 240}\n"),
       "p.yaml:8:11: the shelf task needs the objects to retrieve (objects: [...]) "
       "(conditions[0].task)"},
      {"misspelt questionnaire", protocol("", kClassic + "    questionnaires: [nasa_tlxx]\n"),
       "p.yaml:9:22: no questionnaire 'nasa_tlxx': define it under questionnaires, or use "
       "nasa_tlx, nasa_tlx_weighted, sus, ueq_s; did you mean 'nasa_tlx'? "
       "(conditions[0].questionnaires[0])"},
      {"redefined standard questionnaire",
       protocol("questionnaires:\n  sus: {items: [{id: a, kind: text, text: t}]}\n", kClassic),
       "p.yaml:4:3: 'sus' is a standard questionnaire: use it without defining it "
       "(questionnaires.sus)"},
      {"choice with one option",
       protocol("questionnaires:\n  pref:\n    items:\n"
                "      - {id: a, kind: choice, text: \"Which?\", options: [one]}\n",
                kClassic),
       "p.yaml:6:56: a choice needs at least two options (questionnaires.pref.items[0].options)"},
      {"likert without anchors",
       protocol("questionnaires:\n  pref:\n    items:\n"
                "      - {id: a, kind: likert, text: \"How?\", points: 5}\n",
                kClassic),
       "p.yaml:6:9: missing required key 'anchors' (questionnaires.pref.items[0].anchors)"},
      {"duplicate item id",
       protocol("questionnaires:\n  pref:\n    items:\n"
                "      - {id: a, kind: text, text: One}\n"
                "      - {id: a, kind: text, text: Two}\n",
                kClassic),
       "p.yaml:7:14: item id 'a' is used twice in 'pref' (questionnaires.pref.items[1].id)"},
      {"unknown item kind",
       protocol("questionnaires:\n  pref:\n    items:\n"
                "      - {id: a, kind: slider, text: \"How?\"}\n",
                kClassic),
       "p.yaml:6:23: 'slider' is not one of likert, choice, text "
       "(questionnaires.pref.items[0].kind)"},
      {"misspelt language", protocol("language: deu\n", kClassic),
       "p.yaml:3:11: 'deu' is not a language the participant's screen is translated into (en, "
       "de); did you mean 'de'? (language)"},
      {"instructions in a language that is not translated",
       protocol("", kClassic + "    instructions: {en: Go., fr: Allez.}\n"),
       "p.yaml:9:29: 'fr' is not a language the participant's screen is translated into (en, "
       "de) (conditions[0].instructions.fr)"},
      {"instructions without the study's language",
       protocol("language: de\n", kClassic + "    instructions: {en: Go.}\n"),
       "p.yaml:10:19: no instructions in 'de', the study's language "
       "(conditions[0].instructions)"},
  };
  for (const Mistake& m : cases) EXPECT_EQ(error_of(m.yaml), m.message) << m.what;
  EXPECT_GE(cases.size(), 15u);
}

TEST(StudyProtocol, TheStudyLanguageChoosesTheInstructionsGivenPerLanguage) {
  const std::string per_language =
      kClassic +
      "    instructions: {en: Put the can in the basket., de: Legen Sie die Dose in "
      "den Korb.}\n";
  const Expected<Protocol> de = load_protocol_string(protocol("language: de\n", per_language), "p");
  ASSERT_TRUE(de.ok()) << de.error().str();
  EXPECT_EQ(de->language, "de");
  EXPECT_EQ(de->conditions[0].instructions, "Legen Sie die Dose in den Korb.");
  EXPECT_EQ(de->conditions[0].instructions_by_language.size(), 2u);
  const Expected<Protocol> en = load_protocol_string(protocol("", per_language), "p");
  ASSERT_TRUE(en.ok()) << en.error().str();
  EXPECT_EQ(en->language, "en");
  EXPECT_EQ(en->conditions[0].instructions, "Put the can in the basket.");
  const Expected<Protocol> plain =
      load_protocol_string(protocol("language: de\n", kClassic + "    instructions: Los.\n"), "p");
  ASSERT_TRUE(plain.ok()) << plain.error().str();
  EXPECT_EQ(plain->conditions[0].instructions, "Los.");
}

TEST(StudyProtocol, TheExampleInTheDocsLoads) {
  const std::string doc = test::read_file(test::assets_dir() + "/../docs/study-protocol.md");
  const std::size_t begin = doc.find("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = doc.find("```", begin + 8);
  const Expected<Protocol> p =
      load_protocol_string(doc.substr(begin + 8, end - begin - 8), "docs/study-protocol.md");
  ASSERT_TRUE(p.ok()) << p.error().str();
  EXPECT_EQ(p->conditions[0].task.objects.size(), 2u);
  EXPECT_EQ(p->questionnaire("preference")->items.size(), 3u);
}

TEST(StudyProtocol, AMissingFileAndAnUnknownNameAreReported) {
  EXPECT_EQ(load_protocol_file("/nonexistent/p.yaml").error().str(),
            "/nonexistent/p.yaml: cannot read the protocol file");
  EXPECT_EQ(resolve_protocol("dof-shelf").error().str(),
            "dof-shelf: no such protocol file, and no shipped protocol of that name (shipped: "
            "arbitration-reach, dof-shelf-jaco, sct-pour-automaton)");
}

}  // namespace
}  // namespace scs::study
