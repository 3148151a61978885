#include "support/test_paths.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace scs::test {

std::string assets_dir() { return SCS_SOURCE_ASSETS_DIR; }
std::string external_data_dir() { return SCS_EXTERNAL_DATA_DIR; }
std::string example_robot_data_dir() { return external_data_dir() + "/example-robot-data"; }
std::string external_robots_dir() { return example_robot_data_dir() + "/robots"; }

std::string missing_external_data() {
  // The two descriptions the tests read; either missing means the data set is incomplete.
  for (const char* urdf :
       {"/panda_description/urdf/panda.urdf", "/kinova_description/robots/kinova.urdf"}) {
    if (!std::filesystem::is_regular_file(external_robots_dir() + urdf)) {
      return "external robot data not found: no " + external_robots_dir() + urdf +
             " (set the CMake cache variable SCS_EXTERNAL_DATA_DIR to the folder that holds "
             "example-robot-data)";
    }
  }
  return "";
}

bool external_data_required() {
  const char* v = std::getenv("SCS_REQUIRE_EXTERNAL_DATA");
  return v != nullptr && std::string(v) == "1";
}

std::string make_temp_dir(const std::string& prefix) {
  static std::atomic<int> counter{0};
  const auto dir = std::filesystem::temp_directory_path() /
                   (prefix + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

void write_file(const std::string& path, const std::string& contents) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << contents;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;  // (istreambuf_iterator trips GCC 12's -Wnull-dereference)
  text << in.rdbuf();
  return text.str();
}

}  // namespace scs::test
