#include <iostream>

#include "app/commands.h"

namespace scs::app {
int cmd_run(const std::vector<std::string>&) {
  std::cerr << "scstudio run: not built yet\n";
  return kExitBadInput;
}
}  // namespace scs::app
