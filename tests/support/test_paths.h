#pragma once
// Paths tests read: the shipped assets and ../shared beside the checkout.
#include <string>

namespace scs::test {

[[nodiscard]] std::string assets_dir();              // <repo>/assets
[[nodiscard]] std::string shared_dir();              // <repo>/../shared
[[nodiscard]] std::string external_robots_dir();     // shared/external/example-robot-data/robots
[[nodiscard]] std::string example_robot_data_dir();  // shared/external/example-robot-data
// A fresh empty directory under the system temp dir, unique per call.
[[nodiscard]] std::string make_temp_dir(const std::string& prefix);
void write_file(const std::string& path, const std::string& contents);
[[nodiscard]] std::string read_file(const std::string& path);  // throws if unreadable

}  // namespace scs::test
