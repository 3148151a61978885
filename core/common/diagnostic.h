#pragma once
// Errors from loaders of untrusted files: `file:line:col: message (element)`.
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace scs {

struct Diagnostic {
  std::string file;     // path as the user gave it
  int line = 0;         // 1-based; 0 = unknown
  int column = 0;       // 1-based; 0 = unknown
  std::string message;  // what is wrong
  std::string element;  // key path / XML element, e.g. "joint 'j1' > limit@lower"

  [[nodiscard]] std::string str() const;
};

// Minimal std::expected stand-in (C++23 is not available on Debian 12's g++).
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : v_(std::move(value)) {}           // NOLINT: implicit by design
  Expected(Diagnostic error) : v_(std::move(error)) {}  // NOLINT
  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  [[nodiscard]] const Diagnostic& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Diagnostic> v_;
};

// Success or a diagnostic, for operations that produce nothing (`return {};` is success).
template <>
class [[nodiscard]] Expected<void> {
 public:
  Expected() = default;
  Expected(Diagnostic error) : error_(std::move(error)), ok_(false) {}  // NOLINT
  [[nodiscard]] bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  [[nodiscard]] const Diagnostic& error() const { return error_; }

 private:
  Diagnostic error_;
  bool ok_ = true;
};

}  // namespace scs
