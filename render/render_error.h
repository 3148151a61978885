#pragma once
// The render layer's errors are faults of the environment (no display, no OpenGL 3.3
// context, a shader that does not compile), not of a file a user wrote: a Diagnostic with
// only its message, which callers show as it is.
#include <string>
#include <utility>

#include "core/common/diagnostic.h"

namespace scs::render {

[[nodiscard]] inline Diagnostic render_error(std::string message) {
  return Diagnostic{"", 0, 0, std::move(message), ""};
}

}  // namespace scs::render
