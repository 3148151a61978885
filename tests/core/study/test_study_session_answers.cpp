// Questionnaire answers for a headless session: what fits the protocol is kept item by item
// and scored; every mistake names its file, line, column and key.
#include <gtest/gtest.h>

#include "core/study/protocol.h"
#include "core/study/session_answers.h"
#include "core/study/session_engine.h"

namespace scs::study {
namespace {

const Protocol& dof() {
  static const Protocol p = resolve_protocol("dof-shelf-jaco").value();
  return p;
}

std::string error_of(const std::string& yaml) {
  const Expected<Answers> a = load_answers_string(yaml, "a.yaml", dof());
  return a.ok() ? "loaded" : a.error().str();
}

TEST(StudySessionAnswers, AnswersAreKeptAndScored) {
  const Expected<Answers> a = load_answers_string(
      "classic:\n"
      "  nasa_tlx: {mental_demand: 40, physical_demand: 20, temporal_demand: 35,\n"
      "             performance: 25, effort: 45, frustration: 30}\n"
      "end:\n"
      "  preference: {preferred: adaptive DoF}\n",
      "a.yaml", dof());
  ASSERT_TRUE(a.ok()) << a.error().str();
  EXPECT_EQ(a->at("classic").at("nasa_tlx").at("effort"), "45");
  EXPECT_EQ(a->at("end").at("preference").at("preferred"), "adaptive DoF");
  const auto scores =
      score_questionnaire(*dof().questionnaire("nasa_tlx"), a->at("classic").at("nasa_tlx"));
  ASSERT_EQ(scores.count("raw"), 1u);
  EXPECT_DOUBLE_EQ(scores.at("raw"), (40 + 20 + 35 + 25 + 45 + 30) / 6.0);
  // One rating left out: no raw score, never a guess.
  auto partial = a->at("classic").at("nasa_tlx");
  partial.erase("effort");
  EXPECT_TRUE(score_questionnaire(*dof().questionnaire("nasa_tlx"), partial).empty());
}

TEST(StudySessionAnswers, EachMistakeIsReportedWithItsPlace) {
  EXPECT_EQ(error_of("clasic:\n  nasa_tlx: {effort: 40}\n"),
            "a.yaml:1:1: no condition 'clasic' in protocol dof-shelf-jaco (classic, adaptive, "
            "end) (clasic)");
  EXPECT_EQ(error_of("classic:\n  sus: {item_1: 3}\n"),
            "a.yaml:2:3: questionnaire 'sus' is not given after condition classic (nasa_tlx) "
            "(classic.sus)");
  EXPECT_EQ(error_of("classic:\n  nasa_tlx: {efort: 40}\n"),
            "a.yaml:2:14: no item 'efort' in nasa_tlx (mental_demand, physical_demand, "
            "temporal_demand, performance, effort, frustration) (classic.nasa_tlx.efort)");
  EXPECT_EQ(error_of("classic:\n  nasa_tlx: {effort: 42}\n"),
            "a.yaml:2:22: '42' is not an answer to nasa_tlx.effort (0..100 in steps of 5) "
            "(classic.nasa_tlx.effort)");
  EXPECT_EQ(error_of("end:\n  preference: {preferred: both}\n"),
            "a.yaml:2:27: 'both' is not one of classic modes, adaptive DoF "
            "(end.preference.preferred)");
}

TEST(StudySessionPlan, ATrialsSeedDependsOnlyOnItsPlace) {
  const std::vector<TrialKey> plan = session_plan(dof(), 2);
  ASSERT_EQ(plan.size(), 8u);  // 2 conditions x (1 practice + 3 measured)
  // Participant 2 takes the Williams square's second row: adaptive first.
  EXPECT_EQ(plan.front().condition_id, "adaptive");
  EXPECT_TRUE(plan.front().practice);
  EXPECT_FALSE(plan[1].practice);
  EXPECT_EQ(plan[4].condition_id, "classic");
  EXPECT_EQ(plan[4].condition_position, 2);
  EXPECT_EQ(trial_seed(1, 2, plan[3]), trial_seed(1, 2, plan[3]));
  EXPECT_NE(trial_seed(1, 2, plan[3]), trial_seed(1, 2, plan[2]));
  EXPECT_NE(trial_seed(1, 2, plan[3]), trial_seed(2, 2, plan[3]));
  EXPECT_NE(trial_seed(1, 2, plan[3]), trial_seed(1, 3, plan[3]));
}

}  // namespace
}  // namespace scs::study
