#pragma once
// Paths tests read: the shipped assets, and the external robot descriptions that nobody
// here wrote (example-robot-data), which a clone outside the lab may not have.
#include <string>

namespace scs::test {

[[nodiscard]] std::string assets_dir();  // <repo>/assets
// The one setting for external data: the CMake cache variable SCS_EXTERNAL_DATA_DIR
// (default: ../shared/external beside the checkout).
[[nodiscard]] std::string external_data_dir();
[[nodiscard]] std::string example_robot_data_dir();  // <external>/example-robot-data
[[nodiscard]] std::string external_robots_dir();     // <external>/example-robot-data/robots
// "" when the external robot data is there; else what is missing and how to provide it.
[[nodiscard]] std::string missing_external_data();
// SCS_REQUIRE_EXTERNAL_DATA=1 (CI sets it): a missing data set fails instead of skipping.
[[nodiscard]] bool external_data_required();

// A fresh empty directory under the system temp dir, unique per call.
[[nodiscard]] std::string make_temp_dir(const std::string& prefix);
void write_file(const std::string& path, const std::string& contents);
[[nodiscard]] std::string read_file(const std::string& path);  // throws if unreadable

}  // namespace scs::test
