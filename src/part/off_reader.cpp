// Geomview OFF, ASCII: "[ST][C][N]OFF", counts "nv nf [ne]", one vertex per line
// (x y z, then the variant's normal / colour / texture columns, which are skipped), one
// face per line ("k i1 … ik", then an optional colour). '#' starts a comment anywhere.
// Polygons are fan-triangulated. Counts are checked against the bytes that follow the
// header before anything is allocated.
#include <cstdint>

#include "fingerforge/core/text.hpp"
#include "fingerforge/part/readers.hpp"
#include "part/reader_util.hpp"

namespace fingerforge {

namespace {

using detail::fail;
using detail::num;
using detail::quote;

// Smallest text a vertex line ("0 0 0\n") and a face line ("3 0 1 2\n") can take.
constexpr std::uint64_t kMinVertexBytes = 6;
constexpr std::uint64_t kMinFaceBytes = 8;

struct Variant {
  bool normals = false;
  bool colours = false;
  bool texture = false;
};

// The header keyword: optional ST, C, N prefixes, in that order, then "OFF".
bool parse_keyword(std::string_view kw, Variant& v, const std::string& source) {
  if (kw.size() < 3 || kw.substr(kw.size() - 3) != "OFF") return false;
  std::string_view p = kw.substr(0, kw.size() - 3);
  if (p.starts_with("ST")) {
    v.texture = true;
    p.remove_prefix(2);
  }
  if (p.starts_with("C")) {
    v.colours = true;
    p.remove_prefix(1);
  }
  if (p.starts_with("N")) {
    v.normals = true;
    p.remove_prefix(1);
  }
  if (p.starts_with("4") || p.starts_with("n")) {
    fail(source, "header " + quote(kw) + ": 4-dimensional and n-dimensional OFF are not supported");
  }
  return p.empty();
}

class OffParser {
 public:
  OffParser(std::string_view data, const std::string& source) : lines_(data), source_(source) {}

  RawGeometry run() {
    if (!next_line()) fail(source_, "no OFF header: the file holds only comments and blank lines");
    Variant variant;
    if (!parse_keyword(tok_[0], variant, source_)) {
      fail(source_,
           "line " + num(ln_) + ": not an OFF file: expected 'OFF' (or COFF, NOFF, CNOFF), found " + quote(tok_[0]));
    }
    if (tok_.size() > 1 && tok_[1] == "BINARY") fail(source_, "line " + num(ln_) + ": binary OFF is not supported");
    std::size_t first = 1;  // counts may follow the keyword on the same line
    if (tok_.size() == 1) {
      if (!next_line()) fail(source_, "the file ends after the OFF keyword; expected the counts 'nv nf ne'");
      first = 0;
    }
    const std::size_t counts_line = ln_;
    const std::size_t given = tok_.size() - first;
    if (given < 2 || given > 3) {
      fail(source_, "line " + num(ln_) + ": expected the counts 'nv nf ne', found " + plural(given, "value"));
    }
    std::uint64_t nv = 0;
    std::uint64_t nf = 0;
    std::uint64_t ne = 0;
    if (!detail::parse_uint64(tok_[first], nv) || !detail::parse_uint64(tok_[first + 1], nf) ||
        (given == 3 && !detail::parse_uint64(tok_[first + 2], ne))) {
      fail(source_, "line " + num(ln_) + ": expected the counts 'nv nf ne' as non-negative integers");
    }
    const std::uint64_t left = lines_.remaining();
    if (nv > left || nf > left || nv * kMinVertexBytes + nf * kMinFaceBytes > left + 1) {
      fail(source_, "line " + num(counts_line) + ": header says " + plural(nv, "vertex", "vertices") + " and " +
                        plural(nf, "face") + ", which need at least " + plural(nv * kMinVertexBytes + nf * kMinFaceBytes - 1, "byte") +
                        ", but only " + plural(left, "byte") + (left == 1 ? " follows" : " follow"));
    }
    detail::check_vertex_count(nv, source_);
    const std::size_t columns = 3 + (variant.normals ? 3 : 0) + (variant.colours ? 3 : 0) + (variant.texture ? 2 : 0);

    RawGeometry g;
    g.mesh.vertices.reserve(nv);
    g.mesh.triangles.reserve(nf);
    for (std::uint64_t i = 0; i < nv; ++i) {
      if (!next_line()) ended("vertex", "vertices", i, nv, counts_line);
      if (tok_.size() < columns) {
        fail(source_, "line " + num(ln_) + ": vertex " + num(i) + " has " + plural(tok_.size(), "value") + ", expected " +
                          num(columns) + " for this OFF variant");
      }
      g.mesh.vertices.push_back(detail::parse_vertex_coordinates(std::span(tok_).first(3), source_, ln_));
    }
    std::vector<std::uint32_t> polygon;
    for (std::uint64_t i = 0; i < nf; ++i) {
      if (!next_line()) ended("face", "faces", i, nf, counts_line);
      std::uint64_t k = 0;
      if (!detail::parse_uint64(tok_[0], k)) {
        fail(source_,
             "line " + num(ln_) + ": expected the corner count of face " + num(i) + ", found " + quote(tok_[0]));
      }
      if (k < 3)
        fail(source_, "line " + num(ln_) + ": face " + num(i) + " has " + plural(k, "corner") + ", at least 3 needed");
      if (k > tok_.size() - 1) {
        fail(source_, "line " + num(ln_) + ": face " + num(i) + " says " + plural(k, "corner") + " but the line has " +
                          plural(tok_.size() - 1, "value"));
      }
      polygon.clear();
      for (std::size_t j = 1; j <= k; ++j) {
        std::uint64_t idx = 0;
        if (!detail::parse_uint64(tok_[j], idx)) {
          fail(source_, "line " + num(ln_) + ": expected a vertex index, found " + quote(tok_[j]));
        }
        if (idx >= nv) {
          fail(source_, "line " + num(ln_) + ": vertex index " + num(idx) + " of face " + num(i) +
                            " is out of range (the file has " + plural(nv, "vertex", "vertices") + ", indices 0 to " +
                            (nv == 0 ? std::string("none") : num(nv - 1)) + ")");
        }
        polygon.push_back(static_cast<std::uint32_t>(idx));
      }
      detail::add_fan(g.mesh.triangles, polygon);  // any colour after the indices is skipped
    }
    if (g.mesh.triangles.empty()) fail(source_, "no triangles: the OFF header says 0 faces");
    return g;
  }

 private:
  // The next line that is not blank once comments are removed, split into tok_.
  bool next_line() {
    std::string_view line;
    while (lines_.next(line)) {
      detail::split_tokens(detail::strip_comment(line, '#'), tok_);
      if (!tok_.empty()) {
        ln_ = lines_.line_number();
        return true;
      }
    }
    return false;
  }

  [[noreturn]] void ended(const char* one, const char* many, std::uint64_t read, std::uint64_t expected,
                          std::size_t counts_line) {
    fail(source_, "the file ends after " + num(read) + " of the " + plural(expected, one, many) + " its header (line " +
                      num(counts_line) + ") announces");
  }

  detail::LineReader lines_;
  const std::string& source_;
  std::vector<std::string_view> tok_;
  std::size_t ln_ = 0;
};

}  // namespace

RawGeometry parse_off(std::string_view data, const std::string& source) {
  return detail::parse_file(data, source, [&] { return OffParser(data, source).run(); });
}

}  // namespace fingerforge
