#include "core/study/session_answers.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/common/yaml_reader.h"
#include "core/study/questionnaire_scoring.h"

namespace scs::study {
namespace {

std::string list(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::optional<int> integer(const std::string& s) {
  try {
    std::size_t used = 0;
    const int v = std::stoi(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

// Why `value` is no answer to `item` of `q` (empty: it is one).
std::string check_value(const Questionnaire& q, const std::string& item, const std::string& value) {
  const auto in_range = [&](int lo, int hi, int step) -> std::string {
    const std::optional<int> v = integer(value);
    if (v && *v >= lo && *v <= hi && (*v - lo) % step == 0) return "";
    return "'" + value + "' is not an answer to " + q.id + "." + item + " (" + std::to_string(lo) +
           ".." + std::to_string(hi) + (step > 1 ? " in steps of " + std::to_string(step) : "") +
           ")";
  };
  switch (q.kind) {
    case QuestionnaireKind::kNasaTlx:
    case QuestionnaireKind::kNasaTlxWeighted:
      if (item.rfind("pair_", 0) == 0) {
        const int k = integer(item.substr(5)).value_or(0) - 1;
        const auto& [a, b] = tlx_pairs()[static_cast<std::size_t>(k)];
        if (value == tlx_scale_id(a) || value == tlx_scale_id(b)) return "";
        return "'" + value + "' is not in pair " + std::to_string(k + 1) + " (" + tlx_scale_id(a) +
               " or " + tlx_scale_id(b) + ")";
      }
      return in_range(0, 100, 5);
    case QuestionnaireKind::kSus:
      return in_range(1, 5, 1);
    case QuestionnaireKind::kUeqS:
      return in_range(1, 7, 1);
    case QuestionnaireKind::kCustom:
      break;
  }
  for (const CustomItem& c : q.items) {
    if (c.id != item) continue;
    if (c.kind == ItemKind::kLikert) return in_range(1, c.points, 1);
    if (c.kind == ItemKind::kChoice &&
        std::find(c.options.begin(), c.options.end(), value) == c.options.end()) {
      return "'" + value + "' is not one of " + list(c.options);
    }
  }
  return "";
}

class AnswersParser {
 public:
  AnswersParser(const std::string& source, const Protocol& p) : r_(source), p_(p) {}

  Answers parse(const YAML::Node& root) {
    Answers out;
    if (!root || root.IsNull()) return out;
    r_.expect_map(root, "");
    for (const auto& kv : root) {
      const std::string where = kv.first.as<std::string>();
      const std::vector<std::string>* names = questionnaires_of(where);
      if (names == nullptr) {
        std::vector<std::string> ids;
        for (const Condition& c : p_.conditions) ids.push_back(c.id);
        ids.push_back(kEndOfSession);
        r_.fail(kv.first,
                "no condition '" + where + "' in protocol " + p_.id + " (" + list(ids) + ")",
                where);
      }
      r_.expect_map(kv.second, where);
      for (const auto& qkv : kv.second) {
        const std::string qid = qkv.first.as<std::string>();
        const std::string path = YamlReader::join(where, qid);
        if (std::find(names->begin(), names->end(), qid) == names->end()) {
          r_.fail(qkv.first,
                  "questionnaire '" + qid + "' is not given " +
                      (where == kEndOfSession ? "at the end" : "after condition " + where) + " (" +
                      (names->empty() ? std::string("none") : list(*names)) + ")",
                  path);
        }
        out[where][qid] = items(*p_.questionnaire(qid), qkv.second, path);
      }
    }
    return out;
  }

 private:
  const std::vector<std::string>* questionnaires_of(const std::string& where) const {
    if (where == kEndOfSession) return &p_.end_questionnaires;
    const Condition* c = p_.condition(where);
    return c != nullptr ? &c->questionnaires : nullptr;
  }

  std::map<std::string, std::string> items(const Questionnaire& q, const YAML::Node& map,
                                           const std::string& path) const {
    r_.expect_map(map, path);
    const std::vector<std::string> known = questionnaire_items(q);
    std::map<std::string, std::string> out;
    for (const auto& kv : map) {
      const std::string item = kv.first.as<std::string>();
      const std::string item_path = YamlReader::join(path, item);
      if (std::find(known.begin(), known.end(), item) == known.end()) {
        r_.fail(kv.first, "no item '" + item + "' in " + q.id + " (" + list(known) + ")",
                item_path);
      }
      if (!kv.second.IsScalar()) r_.fail(kv.second, "an answer is one value", item_path);
      const std::string value = kv.second.Scalar();
      if (const std::string why = check_value(q, item, value); !why.empty()) {
        r_.fail(kv.second, why, item_path);
      }
      out[item] = value;
    }
    return out;
  }

  YamlReader r_;
  const Protocol& p_;
};

}  // namespace

std::vector<std::string> questionnaire_items(const Questionnaire& q) {
  std::vector<std::string> items;
  const auto numbered = [&](const char* prefix, int n) {
    for (int i = 1; i <= n; ++i) items.push_back(prefix + std::to_string(i));
  };
  switch (q.kind) {
    case QuestionnaireKind::kNasaTlxWeighted:
    case QuestionnaireKind::kNasaTlx:
      for (int s = 0; s < kTlxScales; ++s) items.push_back(tlx_scale_id(static_cast<TlxScale>(s)));
      if (q.kind == QuestionnaireKind::kNasaTlxWeighted) numbered("pair_", kTlxPairs);
      break;
    case QuestionnaireKind::kSus:
      numbered("item_", 10);
      break;
    case QuestionnaireKind::kUeqS:
      numbered("item_", 8);
      break;
    case QuestionnaireKind::kCustom:
      for (const CustomItem& c : q.items) items.push_back(c.id);
      break;
  }
  return items;
}

std::map<std::string, double> score_questionnaire(const Questionnaire& q,
                                                  const std::map<std::string, std::string>& a) {
  const auto value = [&](const std::string& item) -> std::optional<int> {
    const auto it = a.find(item);
    return it == a.end() ? std::nullopt : integer(it->second);
  };
  std::map<std::string, double> scores;
  if (q.kind == QuestionnaireKind::kNasaTlx || q.kind == QuestionnaireKind::kNasaTlxWeighted) {
    TlxRatings ratings;
    for (int s = 0; s < kTlxScales; ++s) {
      ratings[static_cast<std::size_t>(s)] = value(tlx_scale_id(static_cast<TlxScale>(s)));
    }
    if (const auto raw = raw_tlx(ratings)) scores["raw"] = *raw;
    if (q.kind == QuestionnaireKind::kNasaTlxWeighted) {
      TlxChoices choices;
      for (int k = 0; k < kTlxPairs; ++k) {
        const auto it = a.find("pair_" + std::to_string(k + 1));
        if (it != a.end()) choices[static_cast<std::size_t>(k)] = tlx_scale_from_id(it->second);
      }
      if (const auto w = weighted_tlx(ratings, choices)) scores["weighted"] = *w;
    }
  } else if (q.kind == QuestionnaireKind::kSus) {
    std::array<std::optional<int>, 10> items;
    for (int i = 0; i < 10; ++i)
      items[static_cast<std::size_t>(i)] = value("item_" + std::to_string(i + 1));
    if (const auto s = sus_score(items)) scores["score"] = *s;
  } else if (q.kind == QuestionnaireKind::kUeqS) {
    std::array<std::optional<int>, 8> items;
    for (int i = 0; i < 8; ++i)
      items[static_cast<std::size_t>(i)] = value("item_" + std::to_string(i + 1));
    if (const auto s = ueqs_scores(items)) {
      scores["pragmatic"] = s->pragmatic;
      scores["hedonic"] = s->hedonic;
      scores["overall"] = s->overall;
    }
  }
  return scores;
}

Expected<Answers> load_answers_string(const std::string& yaml, const std::string& source_name,
                                      const Protocol& protocol) {
  Expected<YAML::Node> root = load_yaml_string(yaml, source_name);
  if (!root) return root.error();
  return parse_yaml(source_name,
                    [&] { return AnswersParser(source_name, protocol).parse(root.value()); });
}

Expected<Answers> load_answers_file(const std::string& path, const Protocol& protocol) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Diagnostic{path, 0, 0, "cannot read the answers file", ""};
  std::ostringstream text;
  text << in.rdbuf();
  return load_answers_string(text.str(), path, protocol);
}

}  // namespace scs::study
