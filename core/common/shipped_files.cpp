#include "core/common/shipped_files.h"

#include <algorithm>
#include <filesystem>

#include "core/common/yaml_reader.h"

namespace scs {

namespace fs = std::filesystem;

std::vector<std::string> yaml_stems(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".yaml" && entry.is_regular_file(ec)) {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

Expected<std::string> resolve_shipped_yaml(const std::string& name_or_path, const std::string& dir,
                                           const std::string& kind) {
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  const std::string shipped = dir + "/" + name_or_path + ".yaml";
  if (name_or_path.find('/') == std::string::npos && fs::is_regular_file(shipped, ec)) {
    return shipped;
  }
  const std::vector<std::string> names = yaml_stems(dir);
  return Diagnostic{name_or_path, 0, 0,
                    "no such " + kind + " file, and no shipped " + kind +
                        " of that name (shipped: " +
                        (names.empty() ? std::string("none") : comma_list(names)) + ")",
                    ""};
}

}  // namespace scs
