// A whole string read as a double, the one reader of numbers in text for the case loader and
// the run folder's files. std::from_chars, not std::stod: stod throws for a subnormal value
// (1e-310), which is a double all the same, and the locale does not enter.
#pragma once

#include <charconv>
#include <optional>
#include <string_view>

namespace fish::cases {

// The value of text, which must be a number and nothing else (an optional leading '+' allowed);
// nullopt for anything else, and for a number out of a double's range (1e400, or 1e-400, which
// would read as 0). "inf" and "nan" read as such; callers that refuse them check isfinite.
inline std::optional<double> parse_double(std::string_view text) {
  if (!text.empty() && text.front() == '+') {  // from_chars takes no '+'
    text.remove_prefix(1);
    if (!text.empty() && (text.front() == '+' || text.front() == '-')) return std::nullopt;
  }
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace fish::cases
