#include "core/study/questionnaire_scoring.h"

namespace scs::study {
namespace {

constexpr std::array<const char*, kTlxScales> kTlxIds = {
    "mental_demand", "physical_demand", "temporal_demand", "performance", "effort", "frustration"};

template <std::size_t N>
bool all_in(const std::array<std::optional<int>, N>& a, int lo, int hi) {
  for (const auto& v : a) {
    if (!v || *v < lo || *v > hi) return false;
  }
  return true;
}

}  // namespace

const char* tlx_scale_id(TlxScale s) { return kTlxIds[static_cast<std::size_t>(s)]; }

std::optional<TlxScale> tlx_scale_from_id(const std::string& id) {
  for (int i = 0; i < kTlxScales; ++i) {
    if (id == kTlxIds[static_cast<std::size_t>(i)]) return static_cast<TlxScale>(i);
  }
  return std::nullopt;
}

const std::array<std::pair<TlxScale, TlxScale>, kTlxPairs>& tlx_pairs() {
  static const auto pairs = [] {
    std::array<std::pair<TlxScale, TlxScale>, kTlxPairs> p{};
    std::size_t k = 0;
    for (int a = 0; a < kTlxScales; ++a) {
      for (int b = a + 1; b < kTlxScales; ++b) {
        p[k++] = {static_cast<TlxScale>(a), static_cast<TlxScale>(b)};
      }
    }
    return p;
  }();
  return pairs;
}

bool valid_tlx_rating(int rating) { return rating >= 0 && rating <= 100 && rating % 5 == 0; }

std::optional<double> raw_tlx(const TlxRatings& ratings) {
  double sum = 0.0;
  for (const auto& r : ratings) {
    if (!r || !valid_tlx_rating(*r)) return std::nullopt;
    sum += *r;
  }
  return sum / kTlxScales;
}

std::optional<std::array<int, kTlxScales>> tlx_weights(const TlxChoices& choices) {
  std::array<int, kTlxScales> w{};
  for (std::size_t k = 0; k < kTlxPairs; ++k) {
    const auto& [a, b] = tlx_pairs()[k];
    if (!choices[k] || (*choices[k] != a && *choices[k] != b)) return std::nullopt;
    ++w[static_cast<std::size_t>(*choices[k])];
  }
  return w;
}

std::optional<double> weighted_tlx(const TlxRatings& ratings, const TlxChoices& choices) {
  const auto w = tlx_weights(choices);
  if (!w || !raw_tlx(ratings)) return std::nullopt;
  double sum = 0.0;
  for (std::size_t i = 0; i < kTlxScales; ++i) sum += (*w)[i] * *ratings[i];
  return sum / kTlxPairs;
}

std::optional<double> sus_score(const std::array<std::optional<int>, 10>& answers) {
  if (!all_in(answers, 1, 5)) return std::nullopt;
  int sum = 0;
  for (std::size_t i = 0; i < answers.size(); ++i) {
    sum += i % 2 == 0 ? *answers[i] - 1 : 5 - *answers[i];  // item i + 1: odd, even
  }
  return 2.5 * sum;
}

std::optional<UeqsScores> ueqs_scores(const std::array<std::optional<int>, 8>& answers) {
  if (!all_in(answers, 1, 7)) return std::nullopt;
  UeqsScores s;
  for (std::size_t i = 0; i < 4; ++i) s.pragmatic += (*answers[i] - 4) / 4.0;
  for (std::size_t i = 4; i < 8; ++i) s.hedonic += (*answers[i] - 4) / 4.0;
  s.overall = (s.pragmatic + s.hedonic) / 2.0;
  return s;
}

}  // namespace scs::study
