#include "core/adaptive_dof/behavior.h"

namespace scs::adof {

std::string_view behavior_name(BehaviorKind kind) {
  switch (kind) {
    case BehaviorKind::kLookAround:
      return "Look Around";
    case BehaviorKind::kForward:
      return "Forward";
    case BehaviorKind::kGrasp:
      return "Grasp";
    case BehaviorKind::kRotateUpright:
      return "Rotate Upright";
    case BehaviorKind::kLiftoff:
      return "Liftoff";
    case BehaviorKind::kApproachHome:
      return "Approach Home";
    case BehaviorKind::kApproachObject:
      return "Approach Object";
  }
  return "?";
}

}  // namespace scs::adof
