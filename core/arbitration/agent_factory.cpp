#include "core/arbitration/agent_factory.h"

#include "core/arbitration/dqn_agent.h"

namespace scs::arb {

Expected<std::shared_ptr<const ReachAgent>> make_reach_agent(const std::string& name,
                                                             const ReachTaskSettings& task) {
  if (name == "greedy") {
    return std::shared_ptr<const ReachAgent>(std::make_shared<GreedyReachAgent>(ReachTask(task)));
  }
  if (name == "dqn") {
    Expected<std::unique_ptr<DqnReachAgent>> dqn =
        DqnReachAgent::load(shipped_dqn_agent_path(), ReachTask(task));
    if (!dqn) return dqn.error();
    return std::shared_ptr<const ReachAgent>(std::move(dqn.value()));
  }
  return Diagnostic{"", 0, 0, "unknown agent '" + name + "' (dqn or greedy)", ""};
}

}  // namespace scs::arb
