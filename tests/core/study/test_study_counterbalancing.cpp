// Counterbalanced condition orders: the Williams design balances positions and
// neighbours over a complete set of participants; fixed and random orders are what they
// say, the random one reproducible from the seed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/study/counterbalancing.h"

namespace scs::study {
namespace {

TEST(Counterbalancing, WilliamsDesignBalancesPositionsAndNeighboursForTwoToFiveConditions) {
  for (int n = 2; n <= 5; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const int participants = complete_set_size(OrderDesign::kLatinSquare, n);
    EXPECT_EQ(participants, n % 2 == 0 ? n : 2 * n);
    std::map<std::pair<int, int>, int> at_position;  // (position, condition) -> count
    std::map<std::pair<int, int>, int> neighbours;   // (before, after) -> count
    for (int p = 1; p <= participants; ++p) {
      const std::vector<int> order = condition_order(OrderDesign::kLatinSquare, n, p);
      ASSERT_EQ(static_cast<int>(order.size()), n);
      ASSERT_EQ(std::set<int>(order.begin(), order.end()).size(), static_cast<std::size_t>(n))
          << "P" << p << " runs a condition twice";
      for (int i = 0; i < n; ++i) ++at_position[{i, order[static_cast<std::size_t>(i)]}];
      for (int i = 0; i + 1 < n; ++i) {
        ++neighbours[{order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(i + 1)]}];
      }
    }
    ASSERT_EQ(static_cast<int>(at_position.size()), n * n);  // every (position, condition)
    for (const auto& [key, count] : at_position) EXPECT_EQ(count, participants / n);
    ASSERT_EQ(static_cast<int>(neighbours.size()), n * (n - 1));  // every ordered pair
    const int per_pair = participants / n;                        // 1 (even n) or 2 (odd n)
    for (const auto& [pair, count] : neighbours) {
      EXPECT_EQ(count, per_pair) << pair.first << " -> " << pair.second;
    }
  }
}

TEST(Counterbalancing, TheFirstParticipantsGetTheTextbookSquareForFourConditions) {
  // Williams (1949), n = 4: A B D C / B C A D / C D B A / D A C B.
  EXPECT_THAT(williams_square(4),
              ::testing::ElementsAre(std::vector<int>{0, 1, 3, 2}, std::vector<int>{1, 2, 0, 3},
                                     std::vector<int>{2, 3, 1, 0}, std::vector<int>{3, 0, 2, 1}));
  // The fifth participant starts the next complete set.
  EXPECT_EQ(condition_order(OrderDesign::kLatinSquare, 4, 5),
            condition_order(OrderDesign::kLatinSquare, 4, 1));
}

TEST(Counterbalancing, FixedOrderIsTheProtocolsForEverybody) {
  for (int p = 1; p <= 4; ++p) {
    EXPECT_THAT(condition_order(OrderDesign::kFixed, 3, p), ::testing::ElementsAre(0, 1, 2));
  }
}

TEST(Counterbalancing, RandomOrderIsAPermutationReproducibleFromSeedAndParticipant) {
  std::set<std::vector<int>> distinct;
  for (int p = 1; p <= 40; ++p) {
    const std::vector<int> a = condition_order(OrderDesign::kRandom, 4, p, 7);
    EXPECT_EQ(a, condition_order(OrderDesign::kRandom, 4, p, 7)) << "P" << p;
    std::vector<int> sorted = a;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_THAT(sorted, ::testing::ElementsAre(0, 1, 2, 3));
    distinct.insert(a);
  }
  EXPECT_GT(distinct.size(), 10u) << "40 participants should see many of the 24 orders";
  int differ = 0;
  for (int p = 1; p <= 20; ++p) {
    differ += condition_order(OrderDesign::kRandom, 4, p, 7) !=
              condition_order(OrderDesign::kRandom, 4, p, 8);
  }
  EXPECT_GT(differ, 10) << "another seed, other orders";
}

TEST(Counterbalancing, OneConditionOrNoneIsTrivial) {
  EXPECT_THAT(condition_order(OrderDesign::kLatinSquare, 1, 3), ::testing::ElementsAre(0));
  EXPECT_TRUE(condition_order(OrderDesign::kRandom, 0, 1).empty());
}

}  // namespace
}  // namespace scs::study
