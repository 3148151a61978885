#pragma once
// Programmer errors: a caller broke a function's contract (a vector of the wrong size, an
// index out of range, an option outside its documented range). They are bugs to fix, not
// input to report, and all of them go through SCS_PRECONDITION, which throws a
// PreconditionError with the caller's message and where the check stands.
//
// What a user can get wrong (files, flags, devices) is an Expected<T> with a Diagnostic
// instead (diagnostic.h). Non-finite values arriving at run time (from physics or a
// device) are faults the simulation survives: it rejects them with a SimEvent.
#include <stdexcept>
#include <string>

namespace scs {

class PreconditionError : public std::invalid_argument {
 public:
  PreconditionError(const std::string& message, std::string where)
      : std::invalid_argument(message), where_(std::move(where)) {}
  // "file:line: condition" of the check that failed.
  [[nodiscard]] const std::string& where() const { return where_; }

 private:
  std::string where_;
};

[[noreturn]] void precondition_failed(const char* condition, const std::string& message,
                                      const char* file, int line);

}  // namespace scs

// Throws PreconditionError(message) unless `condition` holds; `message` is only
// evaluated when it fails.
#define SCS_PRECONDITION(condition, message)                                 \
  do {                                                                       \
    if (!(condition)) {                                                      \
      ::scs::precondition_failed(#condition, (message), __FILE__, __LINE__); \
    }                                                                        \
  } while (false)
