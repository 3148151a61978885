#pragma once
// The data files the app ships (templates, protocols, scenes, bindings): the `.yaml` files
// of one folder, named by their stem, and a name-or-path argument resolved against them.
#include <string>
#include <vector>

#include "core/common/diagnostic.h"

namespace scs {

// The stems of the regular `.yaml` files in `dir`, sorted; none if it cannot be read.
[[nodiscard]] std::vector<std::string> yaml_stems(const std::string& dir);

// `name_or_path` itself when it is a file; else `dir/NAME.yaml` for a bare name (no '/');
// else "no such KIND file, and no shipped KIND of that name (shipped: a, b)".
[[nodiscard]] Expected<std::string> resolve_shipped_yaml(const std::string& name_or_path,
                                                         const std::string& dir,
                                                         const std::string& kind);

}  // namespace scs
