#pragma once
// Scores of the standard questionnaires a study gives after each condition. Answers are
// what the participant marked; a missing answer (optional item left empty) makes the
// score that needs it missing too, never a guess.
//
// - NASA-TLX (Hart & Staveland 1988; Hart 2006): six subscales rated 0-100 in steps of 5
//   (21 ticks; Performance anchored "good" at 0 and "poor" at 100, so higher is worse on
//   every scale). Raw TLX = the mean of the six ratings. Weighted TLX: each of the 15
//   pairwise comparisons names the subscale that contributed more to the workload; a
//   subscale's weight is the number of times it was chosen (0-5, summing to 15), and the
//   score is sum(weight * rating) / 15.
// - SUS (Brooke 1996): ten items on 1-5; odd items contribute (answer - 1), even items
//   (5 - answer); the sum times 2.5 gives 0-100.
// - UEQ-S (Schrepp, Hinderks & Thomaschewski 2017): eight items on 1-7, each scored
//   answer - 4 (-3..+3, negative pole left); pragmatic quality = mean of items 1-4,
//   hedonic quality = mean of items 5-8, overall = mean of all eight.
#include <array>
#include <optional>
#include <string>
#include <utility>

namespace scs::study {

enum class TlxScale { kMental, kPhysical, kTemporal, kPerformance, kEffort, kFrustration };
inline constexpr int kTlxScales = 6;
inline constexpr int kTlxPairs = 15;

[[nodiscard]] const char* tlx_scale_id(TlxScale s);  // "mental_demand", ...
[[nodiscard]] std::optional<TlxScale> tlx_scale_from_id(const std::string& id);

// The 15 pairs in the order the form presents them (every unordered pair once).
[[nodiscard]] const std::array<std::pair<TlxScale, TlxScale>, kTlxPairs>& tlx_pairs();

using TlxRatings = std::array<std::optional<int>, kTlxScales>;  // by TlxScale, 0..100
// The subscale chosen in each pair of tlx_pairs(), in that order.
using TlxChoices = std::array<std::optional<TlxScale>, kTlxPairs>;

// Whether a rating is on the form's scale (0..100 in steps of 5).
[[nodiscard]] bool valid_tlx_rating(int rating);

[[nodiscard]] std::optional<double> raw_tlx(const TlxRatings& ratings);
// Weights by subscale (0..5, summing to 15); missing if any choice is missing or names a
// subscale that is not in its pair.
[[nodiscard]] std::optional<std::array<int, kTlxScales>> tlx_weights(const TlxChoices& choices);
[[nodiscard]] std::optional<double> weighted_tlx(const TlxRatings& ratings,
                                                 const TlxChoices& choices);

[[nodiscard]] std::optional<double> sus_score(const std::array<std::optional<int>, 10>& answers);

struct UeqsScores {
  double pragmatic = 0.0;
  double hedonic = 0.0;
  double overall = 0.0;
};
[[nodiscard]] std::optional<UeqsScores> ueqs_scores(
    const std::array<std::optional<int>, 8>& answers);

}  // namespace scs::study
