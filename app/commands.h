#pragma once
// Subcommands of the scstudio binary. Each returns the process exit code:
// 0 success, 1 a failed check, 2 bad input.
#include <string>
#include <vector>

#include "app/cli.h"

namespace scs::app {

int cmd_urdf_info(const std::vector<std::string>& args);
int cmd_run(const std::vector<std::string>& args);
int cmd_screenshot(const std::vector<std::string>& args);
int cmd_bench(const std::vector<std::string>& args);
int cmd_validate(const std::vector<std::string>& args);
int cmd_trials(const std::vector<std::string>& args);
int cmd_dof_study(const std::vector<std::string>& args);
int cmd_train_agent(const std::vector<std::string>& args);
int cmd_arbitration_study(const std::vector<std::string>& args);
int cmd_study(const std::vector<std::string>& args);
int cmd_study_run(const std::vector<std::string>& args);
int cmd_export(const std::vector<std::string>& args);
int cmd_replay(const std::vector<std::string>& args);
int cmd_batch(const std::vector<std::string>& args);
int cmd_reproduce(const std::vector<std::string>& args);

}  // namespace scs::app
