// The study summary: per condition the medians and IQRs an experimenter reports, computed
// like R's and numpy's default quantiles, over measured trials only.
#include <gtest/gtest.h>

#include "core/study/study_log.h"
#include "core/study/study_summary.h"
#include "support/test_paths.h"

namespace scs::study {
namespace {

TEST(StudySummary, SpreadInterpolatesLikeRAndNumpy) {
  // numpy.percentile([1, 2, 3, 4, 10], [25, 50, 75]) = 2, 3, 4.
  const Spread a = spread_of({10, 2, 4, 1, 3});
  EXPECT_EQ(a.n, 5);
  EXPECT_DOUBLE_EQ(a.median, 3.0);
  EXPECT_DOUBLE_EQ(a.q1, 2.0);
  EXPECT_DOUBLE_EQ(a.q3, 4.0);
  // [1, 2, 3, 4]: 1.75, 2.5, 3.25.
  const Spread b = spread_of({4, 3, 2, 1});
  EXPECT_DOUBLE_EQ(b.median, 2.5);
  EXPECT_DOUBLE_EQ(b.q1, 1.75);
  EXPECT_DOUBLE_EQ(b.q3, 3.25);
  EXPECT_DOUBLE_EQ(b.iqr(), 1.5);
  EXPECT_EQ(spread_of({}).n, 0);
}

TEST(StudySummary, PerConditionTimesSuccessMetricsAndScoresOfMeasuredTrials) {
  const std::string path = test::make_temp_dir("study-summary") + "/study.db";
  {
    auto log = std::move(StudyLog::open(path, "summary-test", "id: s\n").value());
    for (const char* p : {"P01", "P02"}) ASSERT_TRUE(log->add_participant(p).ok());
    const double times[2][3] = {{20, 30, 40}, {25, 35, 45}};
    for (int p = 0; p < 2; ++p) {
      const auto session = log->begin_session({p == 0 ? "P01" : "P02", 1, "", "", ""}).value();
      const auto practice = log->begin_trial(session, {"classic", 1, 1, true}, {}).value();
      TrialResult slow;
      slow.duration_s = 999;  // a practice trial: never in the summary
      ASSERT_TRUE(log->end_trial(practice, slow).ok());
      for (int t = 0; t < 3; ++t) {
        const auto id = log->begin_trial(session, {"classic", 1, t + 2, false}, {}).value();
        TrialResult r;
        r.duration_s = times[p][t];
        r.success = t != 2 || p != 1;  // one failure
        r.metrics_json = "{\"mode_switches\": " + std::to_string(10 + t) + "}";
        ASSERT_TRUE(log->end_trial(id, r).ok());
      }
      const auto aborted = log->begin_trial(session, {"classic", 1, 5, false}, {}).value();
      TrialResult a;
      a.status = TrialStatus::kAborted;
      ASSERT_TRUE(log->end_trial(aborted, a).ok());
      ASSERT_TRUE(log->add_score(session, "classic", "nasa_tlx", "raw_tlx", p == 0 ? 40 : 60).ok());
    }
  }
  const Expected<StudySummary> s = summarize_study(path);
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_EQ(s->protocol_id, "summary-test");
  EXPECT_EQ(s->participants, 2);
  ASSERT_EQ(s->conditions.size(), 1u);
  const ConditionSummary& c = s->conditions[0];
  EXPECT_EQ(c.participants, 2);
  EXPECT_EQ(c.trials, 8);  // 3 completed + 1 aborted, twice; practice left out
  EXPECT_EQ(c.completed, 6);
  EXPECT_EQ(c.successes, 5);
  EXPECT_DOUBLE_EQ(c.success_rate(), 5.0 / 6.0);
  // 20 25 30 35 40 45: median 32.5, q1 26.25, q3 38.75.
  EXPECT_DOUBLE_EQ(c.duration_s.median, 32.5);
  EXPECT_DOUBLE_EQ(c.duration_s.q1, 26.25);
  EXPECT_DOUBLE_EQ(c.duration_s.q3, 38.75);
  EXPECT_DOUBLE_EQ(c.metrics.at("mode_switches").median, 11.0);
  EXPECT_DOUBLE_EQ(c.scores.at("nasa_tlx.raw_tlx").median, 50.0);
}

TEST(StudySummary, AnotherFileIsNotAStudy) {
  const std::string dir = test::make_temp_dir("study-summary-bad");
  test::write_file(dir + "/x.db", "text");
  EXPECT_EQ(summarize_study(dir + "/x.db").error().str(), dir + "/x.db: not a study database");
  EXPECT_EQ(summarize_study(dir + "/none.db").error().str(),
            dir + "/none.db: no such study database");
}

}  // namespace
}  // namespace scs::study
