#pragma once
// Questionnaire answers for a headless session (`scstudio study run --answers FILE`), and
// the scores the session engine computes from them. The file maps each condition id (and
// `end`, the questionnaires after the last condition) to its questionnaires' items:
//
//   classic:
//     nasa_tlx: {mental_demand: 40, physical_demand: 20, temporal_demand: 35,
//                performance: 25, effort: 45, frustration: 30}
//   end:
//     preference: {preferred: adaptive DoF, why: fewer button presses}
//
// Items of the standard questionnaires: nasa_tlx the six subscale ids (0..100 in steps of
// 5); nasa_tlx_weighted those and pair_1..pair_15, each naming the subscale of that pair
// (questionnaire_scoring.h's order) that contributed more; sus item_1..item_10 (1..5);
// ueq_s item_1..item_8 (1..7); a custom questionnaire its own items. Every mistake is
// `file:line:col: message (key.path)`. What the file leaves out stays missing.
#include <map>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/study/protocol.h"

namespace scs::study {

inline constexpr const char* kEndOfSession = "end";

// answers[condition or "end"][questionnaire][item] = value as text.
using Answers = std::map<std::string, std::map<std::string, std::map<std::string, std::string>>>;

[[nodiscard]] Expected<Answers> load_answers_string(const std::string& yaml,
                                                    const std::string& source_name,
                                                    const Protocol& protocol);
[[nodiscard]] Expected<Answers> load_answers_file(const std::string& path,
                                                  const Protocol& protocol);

// The item ids of a questionnaire, in form order.
[[nodiscard]] std::vector<std::string> questionnaire_items(const Questionnaire& q);

// The scores of one filled-in questionnaire (scale -> score); a scale whose items are not
// all answered is left out.
[[nodiscard]] std::map<std::string, double> score_questionnaire(
    const Questionnaire& q, const std::map<std::string, std::string>& answers);

}  // namespace scs::study
