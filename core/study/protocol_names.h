#pragma once
// The names a protocol (docs/study-protocol.md) gives its control schemes, tasks and
// arbitration methods, shared by every reader that takes them (protocols, batch specs), so
// a condition reads the same in both.
#include <cstddef>
#include <string>
#include <vector>

#include "core/study/protocol.h"

namespace scs::study {

template <typename E>
struct Named {
  const char* name;
  E value;
};

inline constexpr Named<ControlScheme> kSchemeNames[] = {
    {"direct", ControlScheme::kDirect},
    {"classic_modes", ControlScheme::kClassicModes},
    {"adaptive_dof", ControlScheme::kAdaptiveDof},
    {"template", ControlScheme::kTemplate},
    {"arbitration", ControlScheme::kArbitration}};
inline constexpr Named<TaskKind> kTaskNames[] = {{"template_goal", TaskKind::kTemplateGoal},
                                                 {"shelf", TaskKind::kShelf},
                                                 {"reach_grasp", TaskKind::kReachGrasp},
                                                 {"sct_trial", TaskKind::kSctTrial}};
inline constexpr const char* kArbitrationMethodNames[] = {"adaptive", "sa", "discretized",
                                                          "direct"};

template <typename E, std::size_t N>
std::vector<std::string> names_of(const Named<E> (&table)[N]) {
  std::vector<std::string> out;
  for (const auto& e : table) out.emplace_back(e.name);
  return out;
}

}  // namespace scs::study
