#include "core/common/diagnostic.h"

namespace scs {

std::string Diagnostic::str() const {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  out += ": " + message;
  if (!element.empty()) out += " (" + element + ")";
  return out;
}

}  // namespace scs
