// The Results view's query: per metric, condition and group, the values of the measured
// trials and the questionnaire scores with Tukey box-plot statistics, read from a study
// database while a session may still be writing it.
#include <gtest/gtest.h>

#include "core/study/logged_trial.h"
#include "core/study/results_query.h"
#include "core/study/study_log.h"
#include "support/study_fixture.h"
#include "support/test_paths.h"

namespace scs::study {
namespace {

std::string arbitration_protocol() {
  return test::read_file(test::assets_dir() + "/studies/arbitration-reach.yaml");
}

std::unique_ptr<StudyLog> open_log(const std::string& path) {
  auto log = StudyLog::open(path, "arbitration-reach", arbitration_protocol());
  EXPECT_TRUE(log.ok()) << (log ? "" : log.error().str());
  return log ? std::move(*log) : nullptr;
}

TEST(ResultsQuery, BoxStatsHaveTukeyWhiskersAndOutliers) {
  // 1..9 and 30: quartiles (type 7) 3.25, 5.5, 7.75; IQR 4.5, fences -3.5 and 14.5.
  const BoxStats b = box_stats({30, 9, 8, 7, 6, 5, 4, 3, 2, 1});
  EXPECT_EQ(b.n, 10);
  EXPECT_DOUBLE_EQ(b.q1, 3.25);
  EXPECT_DOUBLE_EQ(b.median, 5.5);
  EXPECT_DOUBLE_EQ(b.q3, 7.75);
  EXPECT_DOUBLE_EQ(b.whisker_low, 1.0);
  EXPECT_DOUBLE_EQ(b.whisker_high, 9.0);
  EXPECT_EQ(b.outliers, std::vector<double>({30.0}));
  const BoxStats one = box_stats({4});
  EXPECT_DOUBLE_EQ(one.median, 4.0);
  EXPECT_DOUBLE_EQ(one.whisker_low, 4.0);
  EXPECT_DOUBLE_EQ(one.whisker_high, 4.0);
  EXPECT_TRUE(one.outliers.empty());
  EXPECT_EQ(box_stats({}).n, 0);
}

// Two groups (the arbitration paper's beginners and experts), two conditions logged in the
// participant's order (adaptive first), practice and aborted trials that must not count.
std::string make_grouped_study() {
  const std::string path = test::make_temp_dir("results-query") + "/study.db";
  auto log = open_log(path);
  EXPECT_TRUE(log->add_participant("B1", "beginner").ok());
  EXPECT_TRUE(log->add_participant("E1", "expert").ok());
  const double base[2] = {400, 200};
  for (int p = 0; p < 2; ++p) {
    const auto session = log->begin_session({p == 0 ? "B1" : "E1", 1, "", "", ""}).value();
    int index = 1;
    test::log_trial(*log, session, index++, {"adaptive", 999, "{}", true});  // practice
    for (const char* c : {"adaptive", "direct"}) {
      for (int t = 0; t < 3; ++t) {
        const double steps = base[p] + 10 * t + (c[0] == 'd' ? 100 : 0);
        const std::string metrics = "{\"steps\": " + std::to_string(static_cast<int>(steps)) +
                                    ", \"intervention_share\": 0.25}";
        test::log_trial(*log, session, index++, {c, steps / 2, metrics});
      }
      test::log_trial(*log, session, index++,
                      {c, 5, "{\"steps\": 1}", false, TrialStatus::kAborted});
      EXPECT_TRUE(log->add_score(session, c, "nasa_tlx", "raw", p == 0 ? 60 : 30).ok());
    }
  }
  return path;
}

TEST(ResultsQuery, PerConditionAndGroupValuesOfMeasuredCompletedTrials) {
  const Expected<StudyResults> r = query_results(make_grouped_study());
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(r->protocol_id, "arbitration-reach");
  // The protocol's order, not the order logged.
  EXPECT_EQ(r->conditions, std::vector<std::string>({"direct", "sa", "discretized", "adaptive"}));
  EXPECT_EQ(r->groups, std::vector<std::string>({"beginner", "expert"}));
  EXPECT_EQ(r->completed_trials, 12);
  const ResultsMetric* steps = r->metric("steps");
  ASSERT_NE(steps, nullptr);
  EXPECT_EQ(steps->title, "Total steps");
  ASSERT_EQ(steps->cells.size(), 4u);
  EXPECT_EQ(steps->cells[0].condition_id, "direct");
  EXPECT_EQ(steps->cells[0].group, "beginner");
  EXPECT_EQ(steps->cells[0].values, std::vector<double>({500, 510, 520}));
  EXPECT_DOUBLE_EQ(steps->cell("adaptive", "expert")->box.median, 210.0);
  const ResultsMetric* time = r->metric("duration_s");
  ASSERT_NE(time, nullptr);
  EXPECT_EQ(time->cell("adaptive", "beginner")->values, std::vector<double>({200, 205, 210}));
  // The share as the paper's percentage.
  EXPECT_DOUBLE_EQ(r->metric("intervention_share")->cell("direct", "expert")->box.median, 25.0);
  EXPECT_EQ(r->metric("mode_switches"), nullptr);  // no trial has it
  const ResultsMetric* tlx = r->metric("score:nasa_tlx.raw");
  ASSERT_NE(tlx, nullptr);
  EXPECT_FALSE(tlx->per_trial);
  EXPECT_EQ(tlx->title, "nasa_tlx raw");
  EXPECT_EQ(tlx->cell("direct", "beginner")->values, std::vector<double>({60}));
  EXPECT_EQ(tlx->cell("adaptive", "expert")->values, std::vector<double>({30}));
}

TEST(ResultsQuery, CsvHasOneRowPerConditionAndGroup) {
  const Expected<StudyResults> r = query_results(make_grouped_study());
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(results_csv(*r->metric("steps")),
            "metric,condition,group,n,median,q1,q3,whisker_low,whisker_high,outliers\n"
            "steps,direct,beginner,3,510,505,515,500,520,\n"
            "steps,direct,expert,3,310,305,315,300,320,\n"
            "steps,adaptive,beginner,3,410,405,415,400,420,\n"
            "steps,adaptive,expert,3,210,205,215,200,220,\n");
}

TEST(ResultsQuery, StudyWithoutGroupsHasOneUnnamedGroup) {
  const std::string path = test::make_temp_dir("results-query") + "/study.db";
  {
    auto log = open_log(path);
    ASSERT_TRUE(log->add_participant("P01").ok());
    const auto session = log->begin_session({"P01", 1, "", "", ""}).value();
    test::log_trial(*log, session, 1, {"sa", 12, "{\"mode_switches\": 4}"});
  }
  const Expected<StudyResults> r = query_results(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(r->groups, std::vector<std::string>({""}));
  EXPECT_DOUBLE_EQ(r->metric("mode_switches")->cell("sa")->box.median, 4.0);
}

TEST(ResultsQuery, ReaderSeesTrialsCommittedWhileItIsOpen) {
  const std::string path = test::make_temp_dir("results-query") + "/study.db";
  auto log = open_log(path);
  ASSERT_TRUE(log->add_participant("P01").ok());
  const auto session = log->begin_session({"P01", 1, "", "", ""}).value();
  test::log_trial(*log, session, 1, {"direct", 10});
  auto reader = ResultsReader::open(path);
  ASSERT_TRUE(reader.ok()) << reader.error().str();
  EXPECT_FALSE((*reader)->changed());
  EXPECT_EQ((*reader)->read()->completed_trials, 1);
  test::log_trial(*log, session, 2, {"direct", 30});
  EXPECT_TRUE((*reader)->changed());
  EXPECT_FALSE((*reader)->changed());
  const Expected<StudyResults> r = (*reader)->read();
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->completed_trials, 2);
  EXPECT_DOUBLE_EQ(r->metric("duration_s")->cell("direct")->box.median, 20.0);
}

TEST(ResultsQuery, RefusesWhatIsNotAStudyDatabase) {
  const std::string dir = test::make_temp_dir("results-query");
  const Expected<StudyResults> missing = query_results(dir + "/none.db");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().str(), dir + "/none.db: no such study database");
  test::write_file(dir + "/text.db", "hello");
  const Expected<StudyResults> text = query_results(dir + "/text.db");
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.error().str(), dir + "/text.db: not a study database");
}

TEST(LoggedTrial, ListsTrialsAndReadsSamplesAsSeries) {
  const std::string path = test::make_temp_dir("logged-trial") + "/study.db";
  std::int64_t trial = 0;
  {
    auto log = open_log(path);
    ASSERT_TRUE(log->add_participant("P01", "expert").ok());
    const auto session = log->begin_session({"P01", 1, "", "", ""}).value();
    trial = log->begin_trial(session, {"sa", 1, 1, false}, {"beta", "e_x"}).value();
    for (int k = 0; k < 5; ++k) {
      TickSample s;
      s.step = k;
      s.t_s = 0.01 * k;
      s.joints = 2;
      s.q_rad = {0.1 * k, -0.1 * k};
      s.p_WT_m = {0.5, 0.0, 0.2 + 0.01 * k};
      s.channels = 2;
      s.channel = {1.0 - 0.1 * k, 2.0};
      log->push_sample(s);
    }
    log->push_event(0.02, "mode_switch", "translation");
    TrialResult r;
    r.duration_s = 0.04;
    ASSERT_TRUE(log->end_trial(trial, r).ok());
  }
  const auto trials = list_logged_trials(path);
  ASSERT_TRUE(trials.ok()) << trials.error().str();
  ASSERT_EQ(trials->size(), 1u);
  EXPECT_EQ((*trials)[0].participant_id, "P01");
  EXPECT_EQ((*trials)[0].group, "expert");
  EXPECT_EQ((*trials)[0].key.condition_id, "sa");
  EXPECT_EQ((*trials)[0].status, "completed");
  EXPECT_EQ((*trials)[0].samples_logged, 5);
  const Expected<LoggedSamples> s = load_trial_samples(path, trial);
  ASSERT_TRUE(s.ok()) << s.error().str();
  ASSERT_EQ(s->size(), 5u);
  EXPECT_EQ(s->channel_names, std::vector<std::string>({"beta", "e_x"}));
  ASSERT_EQ(s->channels.size(), 2u);
  EXPECT_DOUBLE_EQ(s->channels[0][3], 0.7);
  ASSERT_EQ(s->q_rad.size(), 2u);
  EXPECT_DOUBLE_EQ(s->q_rad[1][4], -0.4);
  EXPECT_DOUBLE_EQ(s->p_WT_m[2][2], 0.22);
  ASSERT_EQ(s->events.size(), 1u);
  EXPECT_EQ(s->events[0].kind, "mode_switch");
  EXPECT_EQ(s->index_at(0.025), 2u);
  EXPECT_EQ(s->index_at(-1.0), 0u);
  EXPECT_EQ(s->index_at(9.0), 4u);
  const Expected<LoggedSamples> none = load_trial_samples(path, 99);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().str(), path + ": trial 99 has no logged samples");
}

}  // namespace
}  // namespace scs::study
