#pragma once
// The autonomous agent a_R by name, as the app, the study and the CLI choose it: "dqn" (the
// shipped network, assets/agents/reach_dqn.json, the paper's agent) or "greedy" (the
// analytic optimum).
#include <memory>
#include <string>

#include "core/arbitration/reach_agent.h"
#include "core/common/diagnostic.h"

namespace scs::arb {

[[nodiscard]] Expected<std::shared_ptr<const ReachAgent>> make_reach_agent(
    const std::string& name, const ReachTaskSettings& task);

}  // namespace scs::arb
