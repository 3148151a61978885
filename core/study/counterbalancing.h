#pragma once
// The order of conditions each participant runs, so that order and carry-over effects
// cancel over the participants of a study.
//
// Balanced Latin square (Williams 1949): every condition appears in every position equally
// often, and every ordered pair of neighbours equally often. For n conditions it has n
// rows when n is even; when n is odd no n-row square balances the neighbours, so the
// square is doubled with each row reversed (2n rows, each ordered pair twice).
#include <cstdint>
#include <vector>

namespace scs::study {

enum class OrderDesign {
  kLatinSquare,  // Williams design by participant number
  kFixed,        // the protocol's order for everybody
  kRandom,       // a seeded shuffle per participant
};

// The rows of the Williams design for n >= 1 conditions (0-based condition indices).
[[nodiscard]] std::vector<std::vector<int>> williams_square(int n);

// Participants needed for a complete set of the design (n, or 2n for odd n; 1 for fixed).
[[nodiscard]] int complete_set_size(OrderDesign design, int n);

// The order of participant `participant_number` (1-based: P1 takes the first row). A
// random order depends only on (seed, participant_number), never on who ran before.
[[nodiscard]] std::vector<int> condition_order(OrderDesign design, int n, int participant_number,
                                               std::uint64_t seed = 1);

}  // namespace scs::study
