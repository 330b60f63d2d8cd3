// STL, ASCII and binary (SPEC §1: no units; stored facet normals are not trusted and
// are not even parsed, since some exporters write "nan" there for degenerate facets).
// Every facet gets three new vertices; welding is validation's job.
#include <cmath>
#include <cstdint>

#include "fingerforge/core/text.hpp"
#include "fingerforge/part/readers.hpp"
#include "part/reader_util.hpp"

namespace fingerforge {

namespace {

using detail::fail;
using detail::num;
using detail::quote;

constexpr std::size_t kHeaderBytes = 84;  // 80-byte header + uint32 triangle count
constexpr std::size_t kTriangleBytes = 50;

std::string_view skip_space(std::string_view s) {
  while (!s.empty() && detail::is_space(s.front())) s.remove_prefix(1);
  return s;
}

bool starts_with_solid(std::string_view data) {
  const std::string_view s = skip_space(data);
  return s.size() >= 5 && detail::iequals(s.substr(0, 5), "solid") && (s.size() == 5 || detail::is_space(s[5]));
}

// Some exporters pad a finished ASCII file with NUL bytes or end it with a DOS Ctrl-Z.
bool only_padding(std::string_view rest) {
  for (const char c : rest) {
    if (!detail::is_space(c) && c != '\0' && c != '\x1a') return false;
  }
  return true;
}

// ASCII STL is text: control bytes other than whitespace mean binary data.
bool looks_binary(std::string_view data) {
  for (const char ch : data) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 && !detail::is_space(static_cast<char>(c))) return true;
  }
  return false;
}

// The little-endian uint32 at offset 80; the caller has checked that 84 bytes exist.
std::uint32_t triangle_count_field(std::string_view data) {
  std::uint32_t n = 0;
  for (int i = 3; i >= 0; --i) n = (n << 8) | static_cast<unsigned char>(data[80 + static_cast<std::size_t>(i)]);
  return n;
}

void finish(RawGeometry& g, const std::string& source) {
  if (g.mesh.triangles.empty()) fail(source, "no triangles: the STL holds no facets");
}

RawGeometry parse_binary(std::string_view data, const std::string& source, bool solid_prefix) {
  const std::string note = solid_prefix ? " (its header begins with 'solid' but the data is not ASCII STL)" : "";
  if (data.size() < kHeaderBytes) {
    fail(source, "truncated: " + plural(data.size(), "byte") + " is shorter than the 84-byte binary header" + note);
  }
  const std::uint64_t n = triangle_count_field(data);
  const std::uint64_t expected = kHeaderBytes + kTriangleBytes * n;
  if (expected > data.size()) {
    fail(source, "truncated binary STL: header says " + plural(n, "triangle") + " (needs " + num(expected) +
                     " bytes) but the file has " + num(data.size()) + " bytes" + note);
  }
  if (expected < data.size()) {
    fail(source, "binary STL triangle count " + num(n) + " disagrees with the file size " + num(data.size()) +
                     " bytes (expected " + num(expected) + ")" + note);
  }
  detail::check_vertex_count(3 * n, source);
  RawGeometry g;
  g.mesh.vertices.reserve(3 * n);
  g.mesh.triangles.reserve(n);
  detail::ByteCursor cur(data, source, kHeaderBytes);
  for (std::uint64_t i = 0; i < n; ++i) {
    cur.skip(12, "a facet normal");
    const auto base = static_cast<std::uint32_t>(3 * i);
    for (int v = 0; v < 3; ++v) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        const float f = cur.read_le<float>("a vertex coordinate");
        if (!std::isfinite(f)) {
          fail(source, "triangle " + num(i) + " (counting from 0): a vertex coordinate is not finite (" +
                           (std::isnan(f) ? "nan" : "inf") + ")");
        }
        p[k] = f;
      }
      g.mesh.vertices.push_back(p);
    }
    cur.skip(2, "the attribute byte count");
    g.mesh.triangles.push_back({base, base + 1, base + 2});
  }
  finish(g, source);
  return g;
}

class AsciiParser {
 public:
  AsciiParser(std::string_view data, const std::string& source) : tok_(data), source_(source) {}

  RawGeometry run() {
    std::string_view t = tok_.next();
    if (!detail::iequals(t, "solid")) expected("'solid'", t);
    for (;;) {
      tok_.skip_rest_of_line();  // the solid's name
      for (;;) {
        t = tok_.next();
        if (t.empty()) return done();  // a missing 'endsolid' at the end is tolerated
        if (detail::iequals(t, "endsolid")) break;
        if (!detail::iequals(t, "facet")) expected("'facet' or 'endsolid'", t);
        facet();
      }
      tok_.skip_rest_of_line();  // the name after 'endsolid'
      if (only_padding(tok_.rest())) return done();
      t = tok_.next();
      if (t.empty()) return done();
      if (!detail::iequals(t, "solid")) expected("'solid' (another solid) or the end of the file", t);
    }
  }

 private:
  [[noreturn]] void expected(const std::string& what, std::string_view found) {
    if (found.empty()) {
      fail(source_, "truncated facet: the file ends after line " + num(tok_.line()) + " inside facet " +
                        num(g_.mesh.triangles.size()) + " (counting from 0), where " + what + " was expected");
    }
    fail(source_, "line " + num(tok_.line()) + ": expected " + what + ", found " + quote(found));
  }

  void keyword(std::string_view kw) {
    const std::string_view t = tok_.next();
    if (!detail::iequals(t, kw)) expected("'" + std::string(kw) + "'", t);
  }

  void facet() {
    std::string_view t = tok_.next();
    if (detail::iequals(t, "normal")) {
      for (int k = 0; k < 3; ++k) {
        if (tok_.next().empty()) expected("a facet normal component", {});
      }
      t = tok_.next();
    }
    if (!detail::iequals(t, "outer")) expected("'outer'", t);
    keyword("loop");
    const auto index = g_.mesh.triangles.size();
    detail::check_vertex_count(3 * (static_cast<std::uint64_t>(index) + 1), source_);
    const auto base = static_cast<std::uint32_t>(3 * index);
    for (int v = 0; v < 3; ++v) {
      t = tok_.next();
      if (detail::iequals(t, "endloop")) {
        fail(source_, "line " + num(tok_.line()) + ": facet " + num(index) + " has " +
                          plural(static_cast<unsigned>(v), "vertex", "vertices") + ", expected 3");
      }
      if (!detail::iequals(t, "vertex")) expected("'vertex'", t);
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        t = tok_.next();
        if (t.empty()) expected("a vertex coordinate", t);
        const detail::ParsedDouble d = detail::parse_double(t);
        if (d.status == detail::NumberStatus::not_finite) {
          fail(source_, "line " + num(tok_.line()) + ": triangle " + num(index) +
                            " (counting from 0): a vertex coordinate is not finite (" + quote(t) + ")");
        }
        if (d.status != detail::NumberStatus::ok) expected("a number (vertex coordinate)", t);
        p[k] = d.value;
      }
      g_.mesh.vertices.push_back(p);
    }
    t = tok_.next();
    if (detail::iequals(t, "vertex")) {
      fail(source_, "line " + num(tok_.line()) + ": facet " + num(index) + " has more than 3 vertices");
    }
    if (!detail::iequals(t, "endloop")) expected("'endloop'", t);
    keyword("endfacet");
    g_.mesh.triangles.push_back({base, base + 1, base + 2});
  }

  RawGeometry done() {
    finish(g_, source_);
    return std::move(g_);
  }

  detail::TokenReader tok_;
  const std::string& source_;
  RawGeometry g_;
};

}  // namespace

RawGeometry parse_stl(std::string_view data, const std::string& source) {
  return detail::guarded(source, data.size(), [&]() -> RawGeometry {
    if (data.empty()) fail(source, "the file is empty");
    // Binary headers often begin with "solid" too, so an exact binary size decides first.
    if (data.size() >= kHeaderBytes &&
        kHeaderBytes + kTriangleBytes * static_cast<std::uint64_t>(triangle_count_field(data)) == data.size()) {
      return parse_binary(data, source, false);
    }
    if (!starts_with_solid(data)) return parse_binary(data, source, false);
    try {
      return AsciiParser(data, source).run();
    } catch (const InputError&) {
      // A binary file whose header begins with "solid" but whose size is wrong: say
      // what is wrong with it as binary, not as text.
      if (looks_binary(data)) return parse_binary(data, source, true);
      throw;
    }
  });
}

}  // namespace fingerforge
