// The loader's "did you mean" as a text edit (core/sct/template_fixes.h): applied, the
// file loads.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/sct/sct_yaml.h"
#include "core/sct/template_fixes.h"

namespace scs::test {
namespace {

std::string shipped_text(const std::string& name) {
  std::ifstream in(sct::templates_dir() + "/" + name + ".yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct Typo {
  std::string from, to;
};

TEST(SctTemplateFixes, EachDidYouMeanFixMakesTheShippedTemplateLoadAgain) {
  const std::string pour = shipped_text("pour");
  ASSERT_TRUE(sct::load_template_string(pour, "pour.yaml").ok());
  const Typo typos[] = {
      {"    transitions:\n      - to: tilt", "    tranistions:\n      - to: tilt"},  // key
      {"controlled: tip\n", "controlled: tipp\n"},                                   // frame
      {"- to: rotate_tip", "- to: rotate_tpi"},                                      // state
      {"initial: translate", "initial: transalte"},                                  // state
      {"{distance: {a: tip, b: pour_point}, below: 0.08}",
       "{distance: {a: tip, b: pour_piont}, below: 0.08}"},  // a frame in a flow map
  };
  for (const Typo& typo : typos) {
    SCOPED_TRACE(typo.to);
    const std::string broken = replaced(pour, typo.from, typo.to);
    std::vector<Diagnostic> errors;
    ASSERT_FALSE(sct::load_template_string(broken, "pour.yaml", &errors).ok());
    ASSERT_EQ(errors.size(), 1u);
    const std::optional<sct::TextEdit> fix = sct::did_you_mean_fix(broken, errors[0]);
    ASSERT_TRUE(fix.has_value()) << errors[0].str();
    EXPECT_EQ(sct::apply_edit(broken, *fix), pour);
  }
}

TEST(SctTemplateFixes, TwoEquallyNearNamesAreBothOfferedAndNeitherIsGuessed) {
  // 'mix' is one edit from both 'min' and 'max'.
  const std::string text =
      "name: t\n"
      "objects: [table]\n"
      "initial: a\n"
      "goal: b\n"
      "states:\n"
      "  a:\n"
      "    mapping: {axes: []}\n"
      "    constraints:\n"
      "      - {box: {frame: world, mix: [0, 0, 0], max: [1, 1, 1]}}\n"
      "    transitions:\n"
      "      - to: b\n"
      "        when: {time: {}, above: 1.0}\n"
      "  b:\n"
      "    mapping: {axes: []}\n";
  std::vector<Diagnostic> errors;
  ASSERT_FALSE(sct::load_template_string(text, "t.yaml", &errors).ok());
  const Diagnostic* mix = nullptr;
  for (const Diagnostic& d : errors) {
    if (d.element == "states.a.constraints[0].box.mix") mix = &d;
  }
  ASSERT_NE(mix, nullptr) << errors[0].str();
  EXPECT_EQ(mix->str(),
            "t.yaml:9:30: unknown key 'mix'; did you mean 'min' or 'max'? "
            "(states.a.constraints[0].box.mix)");
  EXPECT_FALSE(sct::did_you_mean_fix(text, *mix).has_value()) << "no guess between the two";
}

TEST(SctTemplateFixes, AMessageWithoutAHintOrANameNotOnItsLineHasNoFix) {
  const std::string text = "name: t\nfoo: 1\n";
  Diagnostic d{"t.yaml", 2, 1, "unknown key 'foo'", "foo"};
  EXPECT_FALSE(sct::did_you_mean_fix(text, d).has_value());
  d.message = "unknown key 'bar'; did you mean 'name'?";
  EXPECT_FALSE(sct::did_you_mean_fix(text, d).has_value()) << "'bar' is not on line 2";
  d.message = "unknown key 'foo'; did you mean 'goal'?";
  EXPECT_EQ(sct::did_you_mean_fix(text, d), (sct::TextEdit{2, 1, 3, "goal"}));
  EXPECT_EQ(sct::apply_edit(text, {2, 1, 3, "goal"}), "name: t\ngoal: 1\n");
}

}  // namespace
}  // namespace scs::test
