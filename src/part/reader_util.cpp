#include "part/reader_util.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "fingerforge/core/text.hpp"

namespace fingerforge::detail {

void fail(const std::string& source, const std::string& what) { throw InputError(source + ": " + what); }

std::string quote(std::string_view text, std::size_t max_len) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "'";
  const std::size_t n = text.size() < max_len ? text.size() : max_len;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (n < text.size()) out += "...";
  out += "'";
  return out;
}

// ---------------------------------------------------------------------------------

namespace {

// Strips one leading '+' (from_chars rejects it); "+-1" and "++1" stay invalid.
std::string_view strip_plus(std::string_view t) {
  if (t.size() >= 2 && t[0] == '+' && t[1] != '+' && t[1] != '-') t.remove_prefix(1);
  return t;
}

// Decimal exponent of the leading significant digit of a syntactically valid decimal
// number (digits, optional point, optional exponent), to tell overflow from underflow
// when from_chars reports result_out_of_range. Zero digits only → very negative.
long long leading_exponent(std::string_view t) {
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
  long long int_digits = 0;  // significant digits before the point
  long long zeros_after_point = 0;
  bool seen_nonzero = false;
  for (; i < t.size() && t[i] >= '0' && t[i] <= '9'; ++i) {
    if (t[i] != '0') seen_nonzero = true;
    if (seen_nonzero) ++int_digits;
  }
  if (i < t.size() && t[i] == '.') {
    ++i;
    for (; i < t.size() && t[i] >= '0' && t[i] <= '9'; ++i) {
      if (seen_nonzero) continue;
      if (t[i] == '0') {
        ++zeros_after_point;
      } else {
        seen_nonzero = true;
      }
    }
  }
  if (!seen_nonzero) return std::numeric_limits<int>::min();
  long long exp = 0;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    std::string_view e = strip_plus(t.substr(i + 1));
    std::int64_t v = 0;
    const auto r = std::from_chars(e.data(), e.data() + e.size(), v);
    if (r.ec == std::errc::result_out_of_range) {
      exp = (!e.empty() && e[0] == '-') ? -(1LL << 40) : (1LL << 40);
    } else {
      exp = v;
      if (exp > (1LL << 40)) exp = 1LL << 40;
      if (exp < -(1LL << 40)) exp = -(1LL << 40);
    }
  }
  return (int_digits > 0 ? int_digits - 1 : -(zeros_after_point + 1)) + exp;
}

}  // namespace

ParsedDouble parse_double(std::string_view token) {
  ParsedDouble out;
  const std::string_view t = strip_plus(token);
  if (t.empty()) return out;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  double v = 0.0;
  const auto r = std::from_chars(first, last, v, std::chars_format::general);
  if (r.ptr != last) return out;  // trailing garbage, or not a number at all
  if (r.ec == std::errc::result_out_of_range) {
    if (leading_exponent(t) < 0) {
      out.value = t[0] == '-' ? -0.0 : 0.0;
      out.status = NumberStatus::ok;
    } else {
      out.value = t[0] == '-' ? -HUGE_VAL : HUGE_VAL;
      out.status = NumberStatus::not_finite;
    }
    return out;
  }
  if (r.ec != std::errc()) return out;
  out.value = v;
  out.status = std::isfinite(v) ? NumberStatus::ok : NumberStatus::not_finite;
  return out;
}

bool parse_int64(std::string_view token, std::int64_t& out) {
  const std::string_view t = strip_plus(token);
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool parse_uint64(std::string_view token, std::uint64_t& out) {
  const std::string_view t = strip_plus(token);
  if (t.empty() || t[0] == '-') return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

// ---------------------------------------------------------------------------------

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i];
    char y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string_view strip_comment(std::string_view line, char c) {
  const std::size_t p = line.find(c);
  return p == std::string_view::npos ? line : line.substr(0, p);
}

void split_tokens(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= data_.size()) return false;
  const std::size_t start = pos_;
  std::size_t i = start;
  while (i < data_.size() && data_[i] != '\n' && data_[i] != '\r') ++i;
  line = data_.substr(start, i - start);
  if (i < data_.size()) {
    if (data_[i] == '\r' && i + 1 < data_.size() && data_[i + 1] == '\n') ++i;
    ++i;
  }
  pos_ = i;
  ++line_;
  return true;
}

std::string_view TokenReader::next() {
  while (pos_ < data_.size() && is_space(data_[pos_])) {
    // "\r\n" is one line end; a lone '\r' is one too.
    if (data_[pos_] == '\n' || (data_[pos_] == '\r' && (pos_ + 1 >= data_.size() || data_[pos_ + 1] != '\n'))) {
      ++line_;
    }
    ++pos_;
  }
  const std::size_t start = pos_;
  while (pos_ < data_.size() && !is_space(data_[pos_])) ++pos_;
  if (pos_ > start) token_line_ = line_;  // at the end, line() stays on the last token
  return data_.substr(start, pos_ - start);
}

void TokenReader::skip_rest_of_line() {
  while (pos_ < data_.size() && data_[pos_] != '\n' && data_[pos_] != '\r') ++pos_;
  if (pos_ < data_.size()) {
    if (data_[pos_] == '\r' && pos_ + 1 < data_.size() && data_[pos_ + 1] == '\n') ++pos_;
    ++pos_;
    ++line_;
  }
}

// ---------------------------------------------------------------------------------

void ByteCursor::need(std::size_t n, std::string_view what) const {
  if (n > remaining()) {
    fail(source_, "truncated: " + std::string(what) + " needs " + num(n) + " bytes at byte offset " + num(pos_) +
                      " but only " + num(remaining()) + " remain (the file has " + plural(data_.size(), "byte") + ")");
  }
}

void check_vertex_count(std::uint64_t count, const std::string& source) {
  if (count > kMaxVertices) {
    fail(source, "the mesh would have " + num(count) + " vertices, more than the " + num(kMaxVertices) +
                     " a 32-bit index can address");
  }
}

Vec3 parse_vertex_coordinates(std::span<const std::string_view> tokens, const std::string& source, std::size_t line) {
  Vec3 p;
  for (int k = 0; k < 3; ++k) {
    const std::string_view t = tokens[static_cast<std::size_t>(k)];
    const ParsedDouble d = parse_double(t);
    if (d.status == NumberStatus::not_finite) {
      fail(source, "line " + num(line) + ": vertex coordinate " + quote(t) + " is not finite");
    }
    if (d.status != NumberStatus::ok) {
      fail(source, "line " + num(line) + ": expected a number (vertex coordinate), found " + quote(t));
    }
    p[k] = d.value;
  }
  return p;
}

}  // namespace fingerforge::detail
