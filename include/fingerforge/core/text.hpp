#pragma once
// Counting in messages: "1 face", "3 faces", "0 faces" (issue 13). One helper for every
// module that writes a count into a sentence, so that no message says "1 faces".
#include <cstddef>
#include <string>
#include <string_view>

namespace fingerforge {

// n followed by the noun in the number n takes: `one` for exactly 1, `many` otherwise
// (English uses the plural for 0 too). For irregular nouns: plural(n, "vertex", "vertices").
[[nodiscard]] inline std::string plural(std::size_t n, std::string_view one, std::string_view many) {
  std::string s = std::to_string(n);
  s += ' ';
  s += n == 1 ? one : many;
  return s;
}

// The regular plural: plural(2, "face") is "2 faces"; plural(1, "degenerate face") "1 degenerate face".
[[nodiscard]] inline std::string plural(std::size_t n, std::string_view one) {
  return plural(n, one, std::string(one) + "s");
}

}  // namespace fingerforge
