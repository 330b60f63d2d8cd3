#pragma once
// Shared pieces of the mesh readers (STL, OBJ, PLY, OFF): a bounds-checked byte cursor,
// line and token scanners, locale-independent number parsing, and fan triangulation.
// The readers are fed untrusted bytes (and fuzzed), so everything here is total: every
// read is bounds-checked, nothing allocates more than a constant times the input size,
// and every failure is an InputError "<source>: <what>".
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "fingerforge/core/error.hpp"
#include "fingerforge/part/mesh.hpp"
#include "fingerforge/part/readers.hpp"

namespace fingerforge::detail {

// Throws InputError(source + ": " + what).
[[noreturn]] void fail(const std::string& source, const std::string& what);

// A piece of the input made safe to print inside an error message: at most `max_len`
// characters, non-printable bytes as \xNN, in single quotes.
[[nodiscard]] std::string quote(std::string_view text, std::size_t max_len = 40);

// "12,946"-style thousands separators are not used: plain decimal digits.
[[nodiscard]] inline std::string num(std::uint64_t v) { return std::to_string(v); }

// ---------------------------------------------------------------------------------
// Numbers. std::from_chars is locale-independent; a leading '+' is accepted (from_chars
// does not), as are exponents. "nan", "inf" and "infinity" are recognised so that the
// caller can reject them with a precise message; a value too large for a double is
// reported as not finite; one too small underflows to ±0 like any parser would.
enum class NumberStatus { ok, not_a_number, not_finite };

struct ParsedDouble {
  double value = 0.0;
  NumberStatus status = NumberStatus::not_a_number;
};

[[nodiscard]] ParsedDouble parse_double(std::string_view token);
// Whole-token integers (leading '+' allowed). False when not an integer or out of range.
[[nodiscard]] bool parse_int64(std::string_view token, std::int64_t& out);
[[nodiscard]] bool parse_uint64(std::string_view token, std::uint64_t& out);

// ---------------------------------------------------------------------------------
// Text scanning.
[[nodiscard]] constexpr bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}
[[nodiscard]] bool iequals(std::string_view a, std::string_view b);
[[nodiscard]] std::string_view trim(std::string_view s);
// The line up to the first `c` (for '#' comments).
[[nodiscard]] std::string_view strip_comment(std::string_view line, char c);
// Whitespace-separated tokens of one line into `out` (cleared first; reused by callers
// so that a long file costs no allocation per line).
void split_tokens(std::string_view line, std::vector<std::string_view>& out);

// Lines of a text, ended by "\n", "\r\n" or a lone "\r"; numbers count from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view data) : data_(data) {}
  // The next line without its terminator; false at the end of the data.
  bool next(std::string_view& line);
  [[nodiscard]] std::size_t line_number() const { return line_; }
  [[nodiscard]] std::size_t remaining() const { return data_.size() - pos_; }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

// Whitespace-separated tokens across lines, with the line of the last token returned.
class TokenReader {
 public:
  explicit TokenReader(std::string_view data, std::size_t first_line = 1) : data_(data), line_(first_line) {}
  // The next token; empty at the end of the data (line() then stays on the last token).
  std::string_view next();
  // Drops everything up to and including the next line end.
  void skip_rest_of_line();
  [[nodiscard]] std::size_t line() const { return token_line_; }
  [[nodiscard]] std::size_t remaining() const { return data_.size() - pos_; }
  [[nodiscard]] std::string_view rest() const { return data_.substr(pos_); }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;        // line at pos_
  std::size_t token_line_ = 0;  // line of the last token returned
};

// ---------------------------------------------------------------------------------
// Binary data.
class ByteCursor {
 public:
  ByteCursor(std::string_view data, const std::string& source, std::size_t offset = 0)
      : data_(data), source_(source), pos_(offset <= data.size() ? offset : data.size()) {}

  [[nodiscard]] std::size_t offset() const { return pos_; }
  [[nodiscard]] std::size_t remaining() const { return data_.size() - pos_; }
  [[nodiscard]] bool has(std::size_t n) const { return n <= remaining(); }
  // InputError "truncated: <what> needs N bytes at byte offset X but only Y remain".
  void need(std::size_t n, std::string_view what) const;
  void skip(std::size_t n, std::string_view what) {
    need(n, what);
    pos_ += n;
  }
  // An arithmetic value stored little- or big-endian.
  template <class T>
  T read(bool big_endian, std::string_view what) {
    static_assert(std::is_arithmetic_v<T>);
    need(sizeof(T), what);
    unsigned char b[sizeof(T)];
    std::memcpy(b, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    if (big_endian != (std::endian::native == std::endian::big)) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  template <class T>
  T read_le(std::string_view what) {
    return read<T>(false, what);
  }

 private:
  std::string_view data_;
  const std::string& source_;
  std::size_t pos_;
};

// ---------------------------------------------------------------------------------
// Mesh building.
inline constexpr std::uint64_t kMaxVertices = std::numeric_limits<std::uint32_t>::max();

// InputError when a mesh would have more vertices than a uint32 index can address.
void check_vertex_count(std::uint64_t count, const std::string& source);

// Triangles (p0, p_i, p_i+1) of a convex-ish polygon, in its winding; needs ≥ 3 corners.
inline void add_fan(std::vector<Triangle>& out, std::span<const std::uint32_t> polygon) {
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) out.push_back({polygon[0], polygon[i], polygon[i + 1]});
}

// The three coordinates of a text vertex ("line <line>: vertex coordinate … is not finite",
// "line <line>: expected a number (vertex coordinate), found …"), as OBJ and OFF write them.
[[nodiscard]] Vec3 parse_vertex_coordinates(std::span<const std::string_view> tokens, const std::string& source,
                                            std::size_t line);

// Runs a parser, turning an allocation failure (which validated counts should make
// impossible, but a real out-of-memory still can) into an InputError naming the source.
template <class F>
auto guarded(const std::string& source, std::size_t size, F&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    fail(source, "not enough memory to read " + num(size) + " bytes of mesh data");
  } catch (const std::length_error&) {
    fail(source, "the mesh is too large to hold in memory");
  }
}

// guarded() around the parser of a whole text or binary mesh file, refusing an empty one
// ("the file is empty").
template <class F>
RawGeometry parse_file(std::string_view data, const std::string& source, F&& parse) {
  return guarded(source, data.size(), [&]() -> RawGeometry {
    if (data.empty()) fail(source, "the file is empty");
    return parse();
  });
}

}  // namespace fingerforge::detail
