#include "core/common/precondition.h"

namespace scs {

void precondition_failed(const char* condition, const std::string& message, const char* file,
                         int line) {
  throw PreconditionError(message,
                          std::string(file) + ":" + std::to_string(line) + ": " + condition);
}

}  // namespace scs
