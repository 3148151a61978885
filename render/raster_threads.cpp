#include "render/raster_threads.h"

#ifdef __linux__
#include <sys/resource.h>
#include <sys/types.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#endif

namespace scs::render {

int lower_rasteriser_thread_priority(int nice_increment) {
#ifdef __linux__
  int changed = 0;
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::ifstream comm(task.path() / "comm");
    std::string name;
    if (!std::getline(comm, name) || name.rfind("llvmpipe", 0) != 0) continue;
    const auto tid = static_cast<id_t>(std::stol(task.path().filename().string()));
    errno = 0;
    const int nice = getpriority(PRIO_PROCESS, tid);
    if (nice == -1 && errno != 0) continue;
    if (setpriority(PRIO_PROCESS, tid, nice + nice_increment) == 0) ++changed;
  }
  return changed;
#else
  (void)nice_increment;
  return 0;
#endif
}

}  // namespace scs::render
