#pragma once
// The key the shipped keyboard bindings give a discrete action (assets/bindings/
// keyboard.yaml), so tests press what a user would and follow the file if it changes.
#include <stdexcept>
#include <string>

#include "core/input/bindings.h"

namespace scs::test {

inline std::string keyboard_key_of(DiscreteAction a) {
  static const Bindings bindings = [] {
    Expected<Bindings> b = load_shipped_bindings("keyboard");
    if (!b.ok()) throw std::runtime_error(b.error().str());
    return std::move(b.value());
  }();
  const auto& ref = bindings.discrete[static_cast<std::size_t>(a)];
  if (!ref) throw std::runtime_error(std::string("no key for ") + discrete_action_name(a));
  return ref->control;
}

}  // namespace scs::test
