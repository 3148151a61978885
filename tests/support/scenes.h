#pragma once
// The shipped table scene, loaded once per test binary (tests that build a control loop).
#include <stdexcept>

#include "core/sim/scene.h"

namespace scs::test {

inline const Scene& table_scene() {
  static const Scene scene = [] {
    Expected<Scene> s = load_scene_by_name("table");
    if (!s.ok()) throw std::runtime_error(s.error().str());
    return std::move(s.value());
  }();
  return scene;
}

}  // namespace scs::test
