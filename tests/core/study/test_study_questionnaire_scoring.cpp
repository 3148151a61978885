// Questionnaire scores against cases computed by hand from the instruments' manuals.
#include <gtest/gtest.h>

#include "core/study/questionnaire_scoring.h"

namespace scs::study {
namespace {

TlxRatings ratings(int mental, int physical, int temporal, int performance, int effort,
                   int frustration) {
  return {mental, physical, temporal, performance, effort, frustration};
}

// The winners of the 15 pairs, in the form's order (tlx_pairs()).
TlxChoices choose(std::initializer_list<TlxScale> winners) {
  TlxChoices c{};
  std::size_t k = 0;
  for (TlxScale s : winners) c[k++] = s;
  return c;
}

TEST(QuestionnaireScoring, RawTlxIsTheMeanOfTheSixRatings) {
  // (70 + 20 + 55 + 30 + 60 + 25) / 6 = 260 / 6.
  EXPECT_DOUBLE_EQ(*raw_tlx(ratings(70, 20, 55, 30, 60, 25)), 260.0 / 6.0);
  EXPECT_DOUBLE_EQ(*raw_tlx(ratings(0, 0, 0, 0, 0, 0)), 0.0);
  EXPECT_DOUBLE_EQ(*raw_tlx(ratings(100, 100, 100, 100, 100, 100)), 100.0);
}

TEST(QuestionnaireScoring, TlxRatingsOffTheTwentyOneTicksOrMissingGiveNoScore) {
  EXPECT_FALSE(raw_tlx(ratings(70, 20, 57, 30, 60, 25)));  // not a multiple of 5
  EXPECT_FALSE(raw_tlx(ratings(70, 20, 55, 30, 105, 25)));
  TlxRatings r = ratings(70, 20, 55, 30, 60, 25);
  r[2].reset();
  EXPECT_FALSE(raw_tlx(r));
}

TEST(QuestionnaireScoring, WeightedTlxCountsThePairwiseChoices) {
  using S = TlxScale;
  // The 15 pairs in form order: MP MT MPe ME MF PT PPe PE PF TPe TE TF PeE PeF EF.
  // Chosen: M M M M M | T P E F | T E T | E Pe | E
  //   weights: mental 5, physical 1, temporal 3, performance 1, effort 4, frustration 1.
  const TlxChoices c =
      choose({S::kMental, S::kMental, S::kMental, S::kMental, S::kMental, S::kTemporal,
              S::kPhysical, S::kEffort, S::kFrustration, S::kTemporal, S::kEffort, S::kTemporal,
              S::kEffort, S::kPerformance, S::kEffort});
  const auto w = tlx_weights(c);
  ASSERT_TRUE(w);
  EXPECT_EQ(*w, (std::array<int, 6>{5, 1, 3, 1, 4, 1}));
  // (5*70 + 1*20 + 3*55 + 1*30 + 4*60 + 1*25) / 15 = (350+20+165+30+240+25)/15 = 830/15.
  EXPECT_DOUBLE_EQ(*weighted_tlx(ratings(70, 20, 55, 30, 60, 25), c), 830.0 / 15.0);
}

TEST(QuestionnaireScoring, AChoiceOutsideItsPairOrAMissingOneGivesNoWeightedScore) {
  using S = TlxScale;
  TlxChoices c = choose({S::kMental, S::kMental, S::kMental, S::kMental, S::kMental, S::kTemporal,
                         S::kPhysical, S::kEffort, S::kFrustration, S::kTemporal, S::kEffort,
                         S::kTemporal, S::kEffort, S::kPerformance, S::kEffort});
  c[0] = S::kFrustration;  // pair 0 is mental vs physical
  EXPECT_FALSE(tlx_weights(c));
  c[0].reset();
  EXPECT_FALSE(weighted_tlx(ratings(70, 20, 55, 30, 60, 25), c));
}

TEST(QuestionnaireScoring, TheFifteenPairsAreEveryUnorderedPairOnce) {
  int count[6][6] = {};
  for (const auto& [a, b] : tlx_pairs()) {
    ASSERT_NE(a, b);
    ++count[static_cast<int>(std::min(a, b))][static_cast<int>(std::max(a, b))];
  }
  for (int a = 0; a < 6; ++a) {
    for (int b = a + 1; b < 6; ++b) EXPECT_EQ(count[a][b], 1) << a << "," << b;
  }
  EXPECT_STREQ(tlx_scale_id(TlxScale::kPerformance), "performance");
  EXPECT_EQ(tlx_scale_from_id("frustration"), TlxScale::kFrustration);
  EXPECT_FALSE(tlx_scale_from_id("frustrations"));
}

TEST(QuestionnaireScoring, SusAlternatesItemPolarityAndScalesToOneHundred) {
  // Brooke's worked example pattern: odd items 4, even items 2 -> (3 * 5 + 3 * 5) * 2.5 = 75.
  EXPECT_DOUBLE_EQ(*sus_score({4, 2, 4, 2, 4, 2, 4, 2, 4, 2}), 75.0);
  EXPECT_DOUBLE_EQ(*sus_score({5, 1, 5, 1, 5, 1, 5, 1, 5, 1}), 100.0);
  EXPECT_DOUBLE_EQ(*sus_score({1, 5, 1, 5, 1, 5, 1, 5, 1, 5}), 0.0);
  // 5,3,4,1,4,2,5,2,4,1: (4+2+3+4+3+3+4+3+3+4) = 33 -> 82.5.
  EXPECT_DOUBLE_EQ(*sus_score({5, 3, 4, 1, 4, 2, 5, 2, 4, 1}), 82.5);
  EXPECT_FALSE(sus_score({5, 3, 4, 1, 4, 2, 5, 2, 4, 6}));
  EXPECT_FALSE(sus_score({5, 3, 4, 1, 4, std::nullopt, 5, 2, 4, 1}));
}

TEST(QuestionnaireScoring, UeqsSplitsPragmaticAndHedonicQuality) {
  // Answers 6,7,5,6 | 3,4,2,5 -> scored 2,3,1,2 | -1,0,-2,1.
  const auto s = ueqs_scores({6, 7, 5, 6, 3, 4, 2, 5});
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->pragmatic, 2.0);
  EXPECT_DOUBLE_EQ(s->hedonic, -0.5);
  EXPECT_DOUBLE_EQ(s->overall, 0.75);
  EXPECT_FALSE(ueqs_scores({6, 7, 5, 6, 3, 4, 2, 8}));
  EXPECT_FALSE(ueqs_scores({6, 7, 5, 0, 3, 4, 2, 5}));
}

}  // namespace
}  // namespace scs::study
