#pragma once
// The shortest decimal text that reads back as the same double: std::to_chars(first, last,
// value). repmon had its own formatter (Schubfach digits, 35 against 47 ns a number); timed in
// whole commands it made simulate's CSV 2 % and monitor 0.6 % faster than std::to_chars, and it
// was retired (docs/performance.md, "Formatting numbers").

#include <charconv>

namespace repmon::experiments {

/// The longest text: "-2.2250738585072014e-308".
inline constexpr int kShortestDoubleChars = 24;
/// The room WriteShortestDouble needs at `out`.
inline constexpr int kShortestDoubleRoom = kShortestDoubleChars;

/// Writes `value` at `out`, which has room for kShortestDoubleRoom characters, and returns the
/// end of the text (no terminating zero).
inline char* WriteShortestDouble(char* out, double value) {
  return std::to_chars(out, out + kShortestDoubleRoom, value).ptr;
}

}  // namespace repmon::experiments
