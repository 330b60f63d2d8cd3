// Wavefront OBJ: vertex positions and polygonal faces. Texture coordinates, normals
// (SPEC §1: stored normals are not trusted), groups, materials and the rest are skipped;
// a missing .mtl therefore does not matter. Polygons are fan-triangulated.
#include <algorithm>
#include <cstdint>
#include <set>

#include "fingerforge/core/text.hpp"
#include "fingerforge/part/readers.hpp"
#include "part/reader_util.hpp"

namespace fingerforge {

namespace {

using detail::fail;
using detail::num;
using detail::quote;

// Statements that carry nothing fingerforge uses; skipped without a warning.
bool is_ignored_statement(std::string_view kw) {
  static constexpr std::string_view kIgnored[] = {"vt", "vn", "vp", "g", "o", "s", "usemtl", "mtllib", "l", "p"};
  return std::find(std::begin(kIgnored), std::end(kIgnored), kw) != std::end(kIgnored);
}

}  // namespace

RawGeometry parse_obj(std::string_view data, const std::string& source) {
  return detail::guarded(source, data.size(), [&]() -> RawGeometry {
    if (data.empty()) fail(source, "the file is empty");
    RawGeometry g;
    std::vector<std::string_view> tokens;
    std::vector<std::uint32_t> polygon;
    std::set<std::string, std::less<>> unknown;  // other statements, reported once each
    detail::LineReader lines(data);
    std::string_view line;
    while (lines.next(line)) {
      const std::size_t ln = lines.line_number();
      detail::split_tokens(detail::strip_comment(line, '#'), tokens);
      if (tokens.empty()) continue;
      const std::string_view kw = tokens[0];
      if (kw == "v") {
        if (tokens.size() < 4) {
          fail(source,
               "line " + num(ln) + ": a vertex needs 3 coordinates ('v x y z'), found " + num(tokens.size() - 1));
        }
        const Vec3 p = detail::parse_vertex_coordinates(std::span(tokens).subspan(1, 3), source, ln);
        detail::check_vertex_count(g.mesh.vertices.size() + 1, source);
        g.mesh.vertices.push_back(p);  // an optional w (or vertex colour) is ignored
      } else if (kw == "f") {
        if (tokens.size() < 4) {
          fail(source, "line " + num(ln) + ": a face needs at least 3 vertices, found " + num(tokens.size() - 1));
        }
        const auto nv = static_cast<std::int64_t>(g.mesh.vertices.size());
        polygon.clear();
        for (std::size_t i = 1; i < tokens.size(); ++i) {
          // "i", "i/t", "i//n" or "i/t/n": only the position index matters.
          const std::string_view ref = tokens[i].substr(0, tokens[i].find('/'));
          std::int64_t idx = 0;
          if (!detail::parse_int64(ref, idx)) {
            fail(source, "line " + num(ln) + ": expected a vertex index in face corner " + quote(tokens[i]));
          }
          if (idx == 0) fail(source, "line " + num(ln) + ": vertex index 0 is invalid (OBJ indices start at 1)");
          // Negative indices count back from the last vertex defined so far.
          const std::int64_t resolved = idx > 0 ? idx - 1 : nv + idx;
          if (resolved < 0 || resolved >= nv) {
            fail(source, "line " + num(ln) + ": vertex index " + std::to_string(idx) + " is out of range (" +
                             plural(static_cast<std::uint64_t>(nv), "vertex", "vertices") + " defined so far)");
          }
          polygon.push_back(static_cast<std::uint32_t>(resolved));
        }
        detail::add_fan(g.mesh.triangles, polygon);
      } else if (!is_ignored_statement(kw) && unknown.size() < 16) {
        unknown.emplace(detail::quote(kw, 24));
      }
    }
    if (g.mesh.triangles.empty()) {
      fail(source, "no triangles: the OBJ has " + plural(g.mesh.vertices.size(), "vertex", "vertices") + " but no faces ('f' lines)");
    }
    if (!unknown.empty()) {
      std::string list;
      for (const std::string& s : unknown) list += (list.empty() ? "" : ", ") + s;
      g.warnings.push_back({"obj_ignored_statements",
                            source + ": ignored OBJ statements " + list + " (only 'v' and 'f' describe the mesh)"});
    }
    return g;
  });
}

}  // namespace fingerforge
