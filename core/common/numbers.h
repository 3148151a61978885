#pragma once
// Number parsing for user files that does not depend on the process locale: Qt sets
// LC_ALL from the environment, and under a decimal-comma locale (de_DE) strtod would
// read "0.5" as 0. Files are always written with a decimal point.
#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

namespace scs {

// The whole of `text` as a finite double ("+1.5", "-2e-3", "0.5"), else nothing.
[[nodiscard]] inline std::optional<double> parse_double(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);  // from_chars takes no '+'
  if (text.empty() || text.front() == '+') return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

}  // namespace scs
