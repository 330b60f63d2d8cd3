// The mesh readers (STL, OBJ, PLY, OFF, 3MF): exact geometry of hand-made files in
// every format and variant, every rejection with its message, and the third-party
// corpus against the triangle counts and extents its MANIFEST states.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fingerforge/core/error.hpp"
#include "fingerforge/part/readers.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using test::box_mesh;
using test::TempDir;
using test::write_text;

// ---------------------------------------------------------------------------------
// Helpers.

// The InputError message of `f`, or "" (with a test failure) when it does not throw one.
// What a reader test states of a mesh it read: the counts, then chosen vertices and
// triangles by index (checked only when the counts are right).
void expect_mesh(const TriangleMesh& m, std::size_t vertices, std::size_t triangles,
                 std::initializer_list<std::pair<std::size_t, Vec3>> at,
                 std::initializer_list<std::pair<std::size_t, Triangle>> faces) {
  EXPECT_EQ(m.vertices.size(), vertices);
  EXPECT_EQ(m.triangles.size(), triangles);
  if (m.vertices.size() != vertices || m.triangles.size() != triangles) return;
  for (const auto& [i, v] : at) EXPECT_EQ(m.vertices[i], v) << "vertex " << i;
  for (const auto& [i, t] : faces) EXPECT_EQ(m.triangles[i], t) << "triangle " << i;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-InputError: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "did not throw";
  return "";
}

#define EXPECT_ERROR(expr, substring)                                                  \
  do {                                                                                 \
    const std::string msg_ = error_of([&] { (void)(expr); });                          \
    EXPECT_NE(msg_.find(substring), std::string::npos) << "message: " << msg_;         \
  } while (false)

// Triangle soups compared corner by corner, exactly.
void expect_same_geometry(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = a.vertices.at(a.triangles[i][static_cast<std::size_t>(k)]);
      const Vec3& q = b.vertices.at(b.triangles[i][static_cast<std::size_t>(k)]);
      EXPECT_EQ(p, q) << "triangle " << i << " corner " << k;
    }
  }
}

void append_bytes(std::string& out, const void* p, std::size_t n, bool big_endian = false) {
  const auto* b = static_cast<const char*>(p);
  if (big_endian == (std::endian::native == std::endian::big)) {
    out.append(b, n);
  } else {
    for (std::size_t i = n; i-- > 0;) out.push_back(b[i]);
  }
}
template <class T>
void put(std::string& out, T v, bool big_endian = false) {
  append_bytes(out, &v, sizeof v, big_endian);
}

// Binary STL in memory; `normal` is stored for every facet (it is not used).
std::string binary_stl(const TriangleMesh& m, const std::string& header, float normal = 0.0f) {
  std::string out = header.substr(0, 80);
  out.resize(80, ' ');
  put<std::uint32_t>(out, static_cast<std::uint32_t>(m.triangles.size()));
  for (const Triangle& t : m.triangles) {
    for (int k = 0; k < 3; ++k) put<float>(out, normal);
    for (const std::uint32_t v : t) {
      for (int k = 0; k < 3; ++k) put<float>(out, static_cast<float>(m.vertices[v][k]));
    }
    put<std::uint16_t>(out, 0);
  }
  return out;
}

std::string ascii_stl(const TriangleMesh& m, const std::string& name = "box") {
  std::ostringstream s;
  s.precision(17);
  s << "solid " << name << "\n";
  for (const Triangle& t : m.triangles) {
    s << "  facet normal 0 0 1\n    outer loop\n";
    for (const std::uint32_t v : t) {
      s << "      vertex " << m.vertices[v].x() << " " << m.vertices[v].y() << " " << m.vertices[v].z() << "\n";
    }
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid " << name << "\n";
  return s.str();
}

// ---------------------------------------------------------------------------------
// STL

TEST(ReaderStl, AsciiAndBinaryOfTheSameBoxGiveIdenticalGeometry) {
  const TriangleMesh box = box_mesh(30, 20, 7.5, Vec3(-4, 11, 2.5));
  const RawGeometry a = parse_stl(ascii_stl(box), "box.stl");
  const RawGeometry b = parse_stl(binary_stl(box, "fingerforge test"), "box.stl");
  for (const RawGeometry* g : {&a, &b}) {
    EXPECT_FALSE(g->is_point_cloud);
    EXPECT_FALSE(g->units_in_mm);
    EXPECT_EQ(g->mesh.triangles.size(), 12u);
    EXPECT_EQ(g->mesh.vertices.size(), 36u);  // three new vertices per facet, not welded
    expect_same_geometry(g->mesh, box);
  }
  expect_same_geometry(a.mesh, b.mesh);
  EXPECT_EQ(a.mesh.vertices[0], Vec3(-4, 11, 2.5));
  EXPECT_EQ(a.mesh.triangles[1], (Triangle{3, 4, 5}));
}

TEST(ReaderStl, BinaryWhoseHeaderStartsWithSolid) {
  const TriangleMesh box = box_mesh(1, 2, 3);
  const RawGeometry g = parse_stl(binary_stl(box, "solid box exported by a CAD tool"), "s.stl");
  EXPECT_EQ(g.mesh.triangles.size(), 12u);
  expect_same_geometry(g.mesh, box);
  // Also with leading whitespace before 'solid'.
  const RawGeometry h = parse_stl(binary_stl(box, "   solid"), "s.stl");
  expect_same_geometry(h.mesh, box);
}

TEST(ReaderStl, StoredNormalsAreIgnored) {
  const TriangleMesh box = box_mesh(1, 1, 1);
  const RawGeometry b = parse_stl(binary_stl(box, "x", std::numeric_limits<float>::quiet_NaN()), "n.stl");
  expect_same_geometry(b.mesh, box);
  std::string ascii = ascii_stl(box);
  for (std::size_t p = ascii.find("normal 0 0 1"); p != std::string::npos; p = ascii.find("normal 0 0 1", p)) {
    ascii.replace(p, 12, "normal nan inf -9");
  }
  expect_same_geometry(parse_stl(ascii, "n.stl").mesh, box);
}

TEST(ReaderStl, AsciiVariants) {
  // Several solids, upper-case keywords, CRLF line ends, '+' signs and exponents, a
  // facet without 'normal', and no 'endsolid' at the end of the file.
  const std::string text =
      "  solid first part\r\n"
      "FACET NORMAL 0 0 -1\r\n OUTER LOOP\r\n  VERTEX +1.5e+1 0 0\r\n  VERTEX 0 2E0 0\r\n  VERTEX 0 0 -3.25\r\n"
      " ENDLOOP\r\nENDFACET\r\nendsolid first part\r\n"
      "solid\nfacet\nouter loop\nvertex 1 1 1\nvertex 2 2 2\nvertex 3 3 .5\nendloop\nendfacet\n";
  const RawGeometry g = parse_stl(text, "v.stl");
  expect_mesh(g.mesh, 6, 2, {{0, Vec3(15, 0, 0)}, {1, Vec3(0, 2, 0)}, {2, Vec3(0, 0, -3.25)}, {5, Vec3(3, 3, 0.5)}},
              {{1, Triangle{3, 4, 5}}});
  // NUL padding or a DOS Ctrl-Z after the last 'endsolid' is tolerated.
  const std::string padded = ascii_stl(box_mesh(1, 1, 1)) + std::string(7, '\0') + "\x1a";
  EXPECT_EQ(parse_stl(padded, "p.stl").mesh.triangles.size(), 12u);
  EXPECT_ERROR(parse_stl(ascii_stl(box_mesh(1, 1, 1)) + "\x1a junk", "p.stl"), "p.stl: ");
}

TEST(ReaderStl, TruncatedBinary) {
  std::string data = binary_stl(box_mesh(1, 1, 1), "x");
  data.resize(84 + 50 * 5 + 7);
  EXPECT_ERROR(parse_stl(data, "t.stl"),
               "t.stl: truncated binary STL: header says 12 triangles (needs 684 bytes) but the file has 341 bytes");
  EXPECT_ERROR(parse_stl(std::string(40, '\x01'), "short.stl"),
               "short.stl: truncated: 40 bytes is shorter than the 84-byte binary header");
}

TEST(ReaderStl, CountDisagreesWithSize) {
  std::string data = binary_stl(box_mesh(1, 1, 1), "x");
  data += std::string(10, '\0');
  EXPECT_ERROR(parse_stl(data, "c.stl"),
               "c.stl: binary STL triangle count 12 disagrees with the file size 694 bytes (expected 684)");
  // The same with a header that begins with "solid": still reported as binary.
  std::string solid = binary_stl(box_mesh(1, 1, 1), "solid thing");
  solid += std::string(10, '\0');
  EXPECT_ERROR(parse_stl(solid, "c.stl"), "binary STL triangle count 12 disagrees with the file size 694 bytes");
}

TEST(ReaderStl, NonFiniteCoordinates) {
  TriangleMesh box = box_mesh(1, 1, 1);
  box.vertices[5].y() = std::numeric_limits<double>::quiet_NaN();  // first used by triangle 2
  EXPECT_ERROR(parse_stl(binary_stl(box, "x"), "nan.stl"),
               "nan.stl: triangle 2 (counting from 0): a vertex coordinate is not finite (nan)");
  box = box_mesh(1, 1, 1);
  box.vertices[7].z() = std::numeric_limits<double>::infinity();
  EXPECT_ERROR(parse_stl(binary_stl(box, "x"), "inf.stl"), "a vertex coordinate is not finite (inf)");

  std::string ascii = ascii_stl(box_mesh(1, 1, 1));
  ascii.replace(ascii.find("vertex 1"), 8, "vertex nan");
  EXPECT_ERROR(parse_stl(ascii, "a.stl"), "triangle 0 (counting from 0): a vertex coordinate is not finite ('nan')");
  EXPECT_ERROR(parse_stl("solid\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex -inf 0 0\n", "b.stl"),
               "b.stl: line 5: triangle 0 (counting from 0): a vertex coordinate is not finite ('-inf')");
  EXPECT_ERROR(parse_stl("solid\nfacet\nouter loop\nvertex 0 0 1e999\n", "big.stl"), "is not finite ('1e999')");
}

TEST(ReaderStl, EmptyAndNoTriangles) {
  EXPECT_ERROR(parse_stl("", "e.stl"), "e.stl: the file is empty");
  EXPECT_ERROR(parse_stl("solid empty\nendsolid empty\n", "n.stl"), "n.stl: no triangles");
  EXPECT_ERROR(parse_stl(binary_stl(TriangleMesh{}, "x"), "z.stl"), "z.stl: no triangles");
}

TEST(ReaderStl, TruncatedOrMalformedAsciiFacet) {
  EXPECT_ERROR(parse_stl("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n", "t.stl"),
               "t.stl: truncated facet: the file ends after line 5 inside facet 0 (counting from 0), "
               "where 'vertex' was expected");
  EXPECT_ERROR(parse_stl("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n", "t.stl"),
               "t.stl: line 6: facet 0 has 2 vertices, expected 3");
  EXPECT_ERROR(parse_stl("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                         "vertex 1 1 0\nendloop\nendfacet\n",
                         "t.stl"),
               "line 7: facet 0 has more than 3 vertices");
  EXPECT_ERROR(parse_stl("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 zero 0\n", "t.stl"),
               "t.stl: line 4: expected a number (vertex coordinate), found 'zero'");
  EXPECT_ERROR(parse_stl("solid a\nhello\n", "t.stl"), "t.stl: line 2: expected 'facet' or 'endsolid', found 'hello'");
  EXPECT_ERROR(parse_stl("solid a\nendsolid a\ngarbage\n", "t.stl"),
               "line 3: expected 'solid' (another solid) or the end of the file, found 'garbage'");
  EXPECT_ERROR(parse_stl("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                         "endloop\n",
                         "t.stl"),
               "truncated facet");
}

// ---------------------------------------------------------------------------------
// OBJ

TEST(ReaderObj, VerticesFacesNegativeIndicesAndQuads) {
  const std::string text =
      "# exported by hand\r\n"
      "mtllib missing.mtl\r\n"
      "o part\r\n"
      "v 0 0 0\r\n"
      "v 2 0 0\r\n"
      "v 2 3 0\r\n"
      "v 0 3 0 1.0\r\n"  // optional w
      "vt 0 0\r\nvt 1 0\r\nvt 1 1\r\nvt 0 1\r\n"
      "vn 0 0 1\r\n"
      "vp 0.5\r\n"
      "g top\r\nusemtl steel\r\ns off\r\n"
      "\r\n"
      "f 1/1/1 2/2/1 3/3/1 4/4/1\r\n"  // a quad, i/t/n
      "v +5 -1.5e0 4\r\n"
      "f -4//1 -3//1 -1//1   # negative indices, i//n, a trailing comment\r\n"
      "f 3/3 4/4 5/1\r\n"  // i/t
      "f 1 3 5\r\n"
      "l 1 2\r\np 3\r\n";
  const RawGeometry g = parse_obj(text, "q.obj");
  EXPECT_TRUE(g.warnings.empty());
  ASSERT_EQ(g.mesh.vertices.size(), 5u);
  EXPECT_EQ(g.mesh.vertices[3], Vec3(0, 3, 0));
  EXPECT_EQ(g.mesh.vertices[4], Vec3(5, -1.5, 4));
  const std::vector<Triangle> expected{{0, 1, 2}, {0, 2, 3}, {1, 2, 4}, {2, 3, 4}, {0, 2, 4}};
  EXPECT_EQ(g.mesh.triangles, expected);
}

TEST(ReaderObj, PentagonIsFanTriangulatedAndUnknownStatementsWarn) {
  const RawGeometry g =
      parse_obj("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\ncstype bspline\nf 1 2 3 4 5\n", "p.obj");
  const std::vector<Triangle> expected{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}};
  EXPECT_EQ(g.mesh.triangles, expected);
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_EQ(g.warnings[0].code, "obj_ignored_statements");
  EXPECT_NE(g.warnings[0].message.find("'cstype'"), std::string::npos);
}

TEST(ReaderObj, Errors) {
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_ERROR(parse_obj(v3 + "f 1 2 4\n", "r.obj"),
               "r.obj: line 4: vertex index 4 is out of range (3 vertices defined so far)");
  EXPECT_ERROR(parse_obj(v3 + "f -1 -2 -4\n", "r.obj"), "r.obj: line 4: vertex index -4 is out of range");
  EXPECT_ERROR(parse_obj(v3 + "f 0 1 2\n", "r.obj"), "line 4: vertex index 0 is invalid (OBJ indices start at 1)");
  EXPECT_ERROR(parse_obj(v3 + "f 1 2\n", "r.obj"), "line 4: a face needs at least 3 vertices, found 2");
  EXPECT_ERROR(parse_obj(v3 + "f 1 x/1 3\n", "r.obj"), "line 4: expected a vertex index in face corner 'x/1'");
  EXPECT_ERROR(parse_obj("v 0 0 0\nv 1 nan 0\n", "n.obj"), "n.obj: line 2: vertex coordinate 'nan' is not finite");
  EXPECT_ERROR(parse_obj("v 0 0 0\n\nv 1 0 -inf\n", "n.obj"), "n.obj: line 3: vertex coordinate '-inf' is not finite");
  EXPECT_ERROR(parse_obj("v 0 0 one\n", "n.obj"), "line 1: expected a number (vertex coordinate), found 'one'");
  EXPECT_ERROR(parse_obj("v 0 0\n", "n.obj"), "line 1: a vertex needs 3 coordinates ('v x y z'), found 2");
  EXPECT_ERROR(parse_obj("", "e.obj"), "e.obj: the file is empty");
  EXPECT_ERROR(parse_obj(v3 + "vn 0 0 1\n", "nf.obj"), "nf.obj: no triangles: the OBJ has 3 vertices but no faces");
}

// ---------------------------------------------------------------------------------
// PLY: a small writer for the three encodings, so that the same content can be
// written as ascii, little- and big-endian.

struct PlyProp {
  std::string type;        // item type for a list
  std::string name;
  std::string count_type;  // non-empty: a list property
};
struct PlyElement {
  std::string name;
  std::vector<PlyProp> props;
  std::vector<std::vector<std::vector<double>>> rows;  // row → property → values (1 for a scalar)
};

void put_typed(std::string& out, const std::string& type, double v, bool be) {
  if (type == "char" || type == "int8") put<std::int8_t>(out, static_cast<std::int8_t>(v), be);
  else if (type == "uchar" || type == "uint8") put<std::uint8_t>(out, static_cast<std::uint8_t>(v), be);
  else if (type == "short" || type == "int16") put<std::int16_t>(out, static_cast<std::int16_t>(v), be);
  else if (type == "ushort" || type == "uint16") put<std::uint16_t>(out, static_cast<std::uint16_t>(v), be);
  else if (type == "int" || type == "int32") put<std::int32_t>(out, static_cast<std::int32_t>(v), be);
  else if (type == "uint" || type == "uint32") put<std::uint32_t>(out, static_cast<std::uint32_t>(v), be);
  else if (type == "float" || type == "float32") put<float>(out, static_cast<float>(v), be);
  else if (type == "double" || type == "float64") put<double>(out, v, be);
  else ADD_FAILURE() << "test PLY writer: unknown type " << type;
}

std::string ply_header(const std::string& format, const std::vector<PlyElement>& elements) {
  std::ostringstream h;
  h << "ply\nformat " << format << " 1.0\ncomment written by readers_test\n";
  for (const PlyElement& e : elements) {
    h << "element " << e.name << " " << e.rows.size() << "\n";
    for (const PlyProp& p : e.props) {
      if (p.count_type.empty()) {
        h << "property " << p.type << " " << p.name << "\n";
      } else {
        h << "property list " << p.count_type << " " << p.type << " " << p.name << "\n";
      }
    }
  }
  h << "end_header\n";
  return h.str();
}

std::string make_ply(const std::string& format, const std::vector<PlyElement>& elements) {
  std::string out = ply_header(format, elements);
  const bool ascii = format == "ascii";
  const bool be = format == "binary_big_endian";
  for (const PlyElement& e : elements) {
    for (const auto& row : e.rows) {
      std::ostringstream line;
      line.precision(17);
      for (std::size_t i = 0; i < e.props.size(); ++i) {
        const PlyProp& p = e.props[i];
        const std::vector<double>& values = row.at(i);
        if (!p.count_type.empty()) {
          if (ascii) line << values.size() << " ";
          else put_typed(out, p.count_type, static_cast<double>(values.size()), be);
        }
        for (const double v : values) {
          if (ascii) line << v << " ";
          else put_typed(out, p.type, v, be);
        }
      }
      if (ascii) out += line.str() + "\n";
    }
  }
  return out;
}

// A 2×3×4 box as 8 vertices and 6 quads, with extra vertex and face properties and
// two unknown elements (one with a list property) around the faces.
std::vector<PlyElement> box_ply_elements() {
  PlyElement vertex{"vertex",
                    {{"float", "x", ""}, {"double", "y", ""}, {"short", "z", ""}, {"uchar", "red", ""},
                     {"float", "confidence", ""}, {"int", "tags", "uchar"}},
                    {}};
  for (int i = 0; i < 8; ++i) {
    vertex.rows.push_back({{(i & 1) ? 2.0 : 0.0}, {(i & 2) ? 3.0 : 0.0}, {(i & 4) ? 4.0 : 0.0}, {200.0}, {0.25},
                           std::vector<double>(static_cast<std::size_t>(i % 3), 7.0)});
  }
  PlyElement material{"material", {{"float", "coeffs", "ushort"}, {"uint8", "id", ""}}, {}};
  material.rows.push_back({{0.5, 1.5, 2.5}, {1}});
  material.rows.push_back({{}, {2}});
  PlyElement face{"face", {{"int8", "flags", ""}, {"uint", "vertex_indices", "uchar"}, {"float", "quality", ""}}, {}};
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    face.rows.push_back({{-1}, {double(q[0]), double(q[1]), double(q[2]), double(q[3])}, {0.5}});
  }
  PlyElement edge{"edge", {{"int", "vertex1", ""}, {"int", "vertex2", ""}, {"float", "crease", "int"}}, {}};
  edge.rows.push_back({{0}, {1}, {1.0, 2.0}});
  return {vertex, material, face, edge};
}

TEST(ReaderPly, AsciiLittleAndBigEndianGiveIdenticalGeometry) {
  const auto elements = box_ply_elements();
  std::vector<RawGeometry> got;
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    got.push_back(parse_ply(make_ply(format, elements), "box.ply"));
    const RawGeometry& g = got.back();
    EXPECT_FALSE(g.is_point_cloud);
    expect_mesh(g.mesh, 8, 12, {}, {{0, Triangle{0, 2, 3}}, {1, Triangle{0, 3, 1}}, {11, Triangle{1, 7, 5}}});
    ASSERT_EQ(g.mesh.vertices.size(), 8u);
    for (int i = 0; i < 8; ++i) {
      EXPECT_EQ(g.mesh.vertices[static_cast<std::size_t>(i)], Vec3((i & 1) ? 2 : 0, (i & 2) ? 3 : 0, (i & 4) ? 4 : 0));
    }
  }
  EXPECT_EQ(got[0].mesh.triangles, got[1].mesh.triangles);
  EXPECT_EQ(got[0].mesh.vertices, got[1].mesh.vertices);
  EXPECT_EQ(got[0].mesh.triangles, got[2].mesh.triangles);
  EXPECT_EQ(got[0].mesh.vertices, got[2].mesh.vertices);
}

TEST(ReaderPly, EveryScalarTypeAndAliasAndVertexIndex) {
  const char* types[] = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double",
                         "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  for (const char* t : types) {
    SCOPED_TRACE(t);
    PlyElement vertex{"vertex",
                      {{t, "x", ""}, {t, "y", ""}, {t, "z", ""}},
                      {{{1}, {2}, {3}}, {{4}, {5}, {6}}, {{7}, {8}, {9}}}};
    PlyElement face{"face", {{"ushort", "vertex_index", "int"}}, {{{2, 1, 0}}}};
    for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
      const RawGeometry g = parse_ply(make_ply(format, {vertex, face}), "t.ply");
      ASSERT_EQ(g.mesh.vertices.size(), 3u);
      EXPECT_EQ(g.mesh.vertices[2], Vec3(7, 8, 9));
      EXPECT_EQ(g.mesh.triangles, (std::vector<Triangle>{{2, 1, 0}}));
    }
  }
}

TEST(ReaderPly, CrlfHeader) {
  std::string data = make_ply("ascii", box_ply_elements());
  for (std::size_t p = 0; (p = data.find('\n', p)) != std::string::npos; p += 2) data.replace(p, 1, "\r\n");
  const RawGeometry g = parse_ply(data, "crlf.ply");
  EXPECT_EQ(g.mesh.triangles.size(), 12u);
}

TEST(ReaderPly, PointCloudWithNormals) {
  PlyElement vertex{"vertex",
                    {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}, {"float", "nx", ""},
                     {"float", "ny", ""}, {"float", "nz", ""}, {"uchar", "alpha", ""}},
                    {{{1}, {2}, {3}, {0}, {0}, {1}, {255}}, {{-1}, {0.5}, {0}, {1}, {0}, {0}, {0}}}};
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    for (const bool empty_face_element : {false, true}) {
      std::vector<PlyElement> elements{vertex};
      if (empty_face_element) elements.push_back({"face", {{"int", "vertex_indices", "uchar"}}, {}});
      const RawGeometry g = parse_ply(make_ply(format, elements), "cloud.ply");
      EXPECT_TRUE(g.is_point_cloud);
      EXPECT_TRUE(g.mesh.empty());
      ASSERT_EQ(g.cloud.points.size(), 2u);
      ASSERT_EQ(g.cloud.normals.size(), 2u);
      EXPECT_EQ(g.cloud.points[1], Vec3(-1, 0.5, 0));
      EXPECT_EQ(g.cloud.normals[0], Vec3(0, 0, 1));
      EXPECT_EQ(g.cloud.normals[1], Vec3(1, 0, 0));
    }
  }
}

TEST(ReaderPly, NoFacesAndNoNormals) {
  PlyElement vertex{"vertex", {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}, {"float", "nx", ""}},
                    {{{1}, {2}, {3}, {0}}}};
  EXPECT_ERROR(parse_ply(make_ply("ascii", {vertex}), "p.ply"),
               "p.ply: PLY has no faces and no normals: neither a mesh nor an oriented point cloud");
}

TEST(ReaderPly, HeaderCountLargerThanTheFile) {
  // 10^12 vertices claimed in a file of about 200 bytes: an error, not an allocation.
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    std::string data = std::string("ply\nformat ") + format +
                       " 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    data += std::string(200 - data.size(), '1');
    EXPECT_ERROR(parse_ply(data, "huge.ply"), "huge.ply: header line 3 says 1000000000000 'vertex' elements");
    EXPECT_ERROR(parse_ply(data, "huge.ply"), "bytes of data follow");
  }
  // Within the 32-bit limit but still far more than the data: the face element.
  PlyElement vertex{"vertex", {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}}, {{{0}, {0}, {0}}}};
  std::string data = make_ply("binary_little_endian", {vertex});
  data.replace(data.find("end_header"), 10,
               "element face 4000000000\nproperty list uchar int vertex_indices\nend_header");
  data += std::string(50, '\0');
  EXPECT_ERROR(parse_ply(data, "f.ply"),
               "says 4000000000 'face' elements, which need at least 13 bytes each, but only 50");
  // More vertices than a 32-bit index can address.
  EXPECT_ERROR(parse_ply("ply\nformat ascii 1.0\nelement vertex 4294967296\nproperty float x\nproperty float y\n"
                         "property float z\nend_header\n",
                         "v.ply"),
               "header line 3 says 4294967296 'vertex' elements, which need at least 6 bytes each, but only 0 bytes");
}

TEST(ReaderPly, HeaderErrors) {
  EXPECT_ERROR(parse_ply("ply\nformat binary_middle_endian 1.0\nend_header\n", "f.ply"),
               "f.ply: header line 2: unknown PLY format 'binary_middle_endian'; expected ascii, "
               "binary_little_endian or binary_big_endian");
  EXPECT_ERROR(parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "m.ply"),
               "m.ply: missing 'end_header'");
  EXPECT_ERROR(parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_headr\n0\n", "m.ply"),
               "header line 5: unexpected 'end_headr' (missing 'end_header'?)");
  EXPECT_ERROR(parse_ply("PLY\nformat ascii 1.0\nend_header\n", "n.ply"), "n.ply: not a PLY file");
  EXPECT_ERROR(parse_ply("", "e.ply"), "e.ply: the file is empty");
  EXPECT_ERROR(parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty int64 x\nend_header\n", "t.ply"),
               "header line 4: unknown property type 'int64'");
  EXPECT_ERROR(parse_ply("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "t.ply"),
               "header line 3: 'property' before any 'element'");
  EXPECT_ERROR(parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n"
                         "1 2\n",
                         "t.ply"),
               "the vertex element has no scalar property 'z'");
  EXPECT_ERROR(parse_ply("ply\nelement vertex 0\nend_header\n", "t.ply"), "the PLY header has no 'format' line");
  EXPECT_ERROR(parse_ply("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                         "3 0 1 2\n",
                         "t.ply"),
               "the PLY header has no 'vertex' element");
  EXPECT_ERROR(parse_ply("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                         "property float z\nelement face 1\nproperty list float int vertex_indices\nend_header\n",
                         "t.ply"),
               "a list count type must be an integer type");
  EXPECT_ERROR(parse_ply("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                         "property float z\nelement face 1\nproperty int vertex_indices\nend_header\n0 0 0\n",
                         "t.ply"),
               "the face element has no list property 'vertex_indices' (or 'vertex_index')");
}

TEST(ReaderPly, BodyErrors) {
  PlyElement vertex{"vertex", {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}},
                    {{{0}, {0}, {0}}, {{1}, {0}, {0}}, {{0}, {1}, {0}}}};
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    PlyElement face{"face", {{"int", "vertex_indices", "uchar"}}, {{{0, 1, 3}}}};
    EXPECT_ERROR(parse_ply(make_ply(format, {vertex, face}), "i.ply"),
                 "vertex index 3.000000 is out of range (the file has 3 vertices)");
    face.rows = {{{0, -1, 2}}};
    EXPECT_ERROR(parse_ply(make_ply(format, {vertex, face}), "i.ply"), "vertex index -1.000000 is out of range");
    face.rows = {{{0, 1}}, {{0, 1, 2, 0, 1, 2}}};  // a long second face passes the size check
    EXPECT_ERROR(parse_ply(make_ply(format, {vertex, face}), "i.ply"), "face 0 (counting from 0)");
    EXPECT_ERROR(parse_ply(make_ply(format, {vertex, face}), "i.ply"), "has 2 corners, at least 3 needed");

    PlyElement bad = vertex;
    bad.rows[1][2][0] = std::numeric_limits<double>::quiet_NaN();
    face.rows = {{{0, 1, 2}}};
    EXPECT_ERROR(parse_ply(make_ply(format, {bad, face}), "nan.ply"),
                 "nan.ply: vertex 1 (counting from 0)");
    EXPECT_ERROR(parse_ply(make_ply(format, {bad, face}), "nan.ply"), "'z' is not finite (nan)");
    bad.rows[1][2][0] = -std::numeric_limits<double>::infinity();
    EXPECT_ERROR(parse_ply(make_ply(format, {bad, face}), "inf.ply"), "'z' is not finite (inf)");
  }
  // Truncated data: a list that runs past the end (long enough for the count check).
  PlyElement face{"face", {{"int", "vertex_indices", "uchar"}}, {{{0, 1, 2, 0, 1, 2}}}};
  std::string data = make_ply("binary_little_endian", {vertex, face});
  data.resize(data.size() - 5);
  EXPECT_ERROR(parse_ply(data, "t.ply"), "t.ply: truncated: a vertex index of face 0 needs 4 bytes at byte offset");
  EXPECT_ERROR(parse_ply(data, "t.ply"), "but only 3 remain (the file has " + std::to_string(data.size()) + " bytes)");
  PlyElement short_face{"face", {{"int", "vertex_indices", "uchar"}}, {{{0, 1, 2}}}};
  std::string text = make_ply("ascii", {vertex, short_face});
  text.resize(text.size() - 6);  // "3 0 1 2 \n" → "3 0 "
  EXPECT_ERROR(parse_ply(text, "t.ply"), "t.ply: header line 8 says 1 'face' element, which needs at least 8 bytes");
  text = make_ply("ascii", {vertex, face});
  text.resize(text.size() - 4);
  EXPECT_ERROR(parse_ply(text, "t.ply"),
               "t.ply: truncated: the file ends after line 14 where a vertex index of face 0 was expected");
  text = make_ply("ascii", {vertex, short_face});
  text.replace(text.rfind("3 0 1 2"), 7, "3 0 one 2");
  EXPECT_ERROR(parse_ply(text, "t.ply"), "expected a number (a vertex index of face 0), found 'one'");
}

// ---------------------------------------------------------------------------------
// OFF

TEST(ReaderOff, CommentsAndPolygons) {
  const std::string text =
      "# a 2x3x4 box as quads, with comments everywhere\n"
      "OFF\n"
      "\n"
      "# counts next\n"
      "8 6 12   # edges are ignored\n"
      "0 0 0\n2 0 0\n0 3 0\n2 3 0\n"
      "0 0 4 # a comment after a vertex\n"
      "2 0 4\n0 3 4\n2 3 4\n"
      "4 0 2 3 1\n"
      "4 4 5 7 6   255 0 0\n"  // a face colour
      "4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n"
      "# last one\r\n"
      "4 1 3 7 5\r\n";
  const RawGeometry g = parse_off(text, "box.off");
  expect_mesh(g.mesh, 8, 12, {{7, Vec3(2, 3, 4)}, {4, Vec3(0, 0, 4)}},
              {{0, Triangle{0, 2, 3}}, {1, Triangle{0, 3, 1}}, {11, Triangle{1, 7, 5}}});
  // A pentagon and a triangle, counts on the keyword line.
  const RawGeometry p = parse_off("OFF 5 2 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n5 0 1 2 3 4\n3 4 3 2\n", "p.off");
  const std::vector<Triangle> expected{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {4, 3, 2}};
  EXPECT_EQ(p.mesh.triangles, expected);
}

TEST(ReaderOff, ColourAndNormalVariants) {
  const std::string faces = "3 0 1 2\n";
  const RawGeometry c =
      parse_off("COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n" + faces, "c.off");
  const RawGeometry n = parse_off("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n" + faces, "n.off");
  const RawGeometry cn = parse_off(
      "CNOFF\n3 1 0\n0 0 0 0 0 1 .1 .2 .3 1\n1 0 0 0 0 1 .1 .2 .3 1\n0 1 0 0 0 1 .1 .2 .3 1\n" + faces, "cn.off");
  for (const RawGeometry* g : {&c, &n, &cn}) {
    ASSERT_EQ(g->mesh.vertices.size(), 3u);
    EXPECT_EQ(g->mesh.vertices[1], Vec3(1, 0, 0));
    EXPECT_EQ(g->mesh.vertices[2], Vec3(0, 1, 0));
    EXPECT_EQ(g->mesh.triangles, (std::vector<Triangle>{{0, 1, 2}}));
  }
  EXPECT_ERROR(parse_off("NOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n" + faces, "n.off"),
               "n.off: line 3: vertex 0 has 3 values, expected 6 for this OFF variant");
}

TEST(ReaderOff, Errors) {
  const std::string v3 = "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_ERROR(parse_off("OFF\n3 1 0\n" + v3 + "3 0 1 3\n", "r.off"),
               "r.off: line 6: vertex index 3 of face 0 is out of range (the file has 3 vertices, indices 0 to 2)");
  EXPECT_ERROR(parse_off("OFF\n3 1 0\n" + v3 + "3 0 -1 2\n", "r.off"), "line 6: expected a vertex index, found '-1'");
  EXPECT_ERROR(parse_off("OFF\n3 1 0\n" + v3 + "4 0 1 2\n", "r.off"),
               "line 6: face 0 says 4 corners but the line has 3 values");
  EXPECT_ERROR(parse_off("OFF\n3 1 0\n" + v3 + "2 0 1\n# padding\n", "r.off"),
               "line 6: face 0 has 2 corners, at least 3 needed");
  EXPECT_ERROR(parse_off("OFF\n3 1 0\n" + v3 + "2 0 1\n", "r.off"),
               "r.off: line 2: header says 3 vertices and 1 face, which need at least 25 bytes, "
               "but only 24 bytes follow");
  EXPECT_ERROR(parse_off("OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "n.off"),
               "n.off: line 4: vertex coordinate 'nan' is not finite");
  EXPECT_ERROR(parse_off("OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "n.off"),
               "vertex coordinate 'inf' is not finite");
  EXPECT_ERROR(parse_off("OFF\n1000000000000 2 0\n" + v3, "h.off"),
               "h.off: line 2: header says 1000000000000 vertices and 2 faces");
  EXPECT_ERROR(parse_off("OFF\n100000 200000 0\n" + v3 + "3 0 1 2\n", "h.off"),
               "h.off: line 2: header says 100000 vertices and 200000 faces, which need at least 2199999 bytes, but "
               "only 26 bytes follow");
  // Counts that fit the byte size but more lines than the file has.
  EXPECT_ERROR(parse_off("OFF\n3 2 0\n" + v3 + "3 0 1 2\n#" + std::string(40, '.') + "\n", "s.off"),
               "s.off: the file ends after 1 of the 2 faces its header (line 2) announces");
  EXPECT_ERROR(parse_off("PLY\n3 1 0\n", "k.off"), "k.off: line 1: not an OFF file: expected 'OFF'");
  EXPECT_ERROR(parse_off("OFF BINARY\n", "b.off"), "binary OFF is not supported");
  EXPECT_ERROR(parse_off("4OFF\n3 1 0\n", "d.off"), "4-dimensional and n-dimensional OFF are not supported");
  EXPECT_ERROR(parse_off("OFF\n3\n", "c.off"), "line 2: expected the counts 'nv nf ne', found 1 value");
  EXPECT_ERROR(parse_off("OFF\n3 -1 0\n", "c.off"), "expected the counts 'nv nf ne' as non-negative integers");
  EXPECT_ERROR(parse_off("OFF\n3 0 0\n" + v3, "z.off"), "z.off: no triangles");
  EXPECT_ERROR(parse_off("", "e.off"), "e.off: the file is empty");
  EXPECT_ERROR(parse_off("# nothing\n\n", "e.off"), "no OFF header");
}

// ---------------------------------------------------------------------------------
// 3MF

TEST(Reader3mf, RoundTripThroughWrite3mf) {
  TempDir dir("ff-3mf");
  const TriangleMesh box = box_mesh(30, 20, 7.5, Vec3(-4, 11, 2.5));
  write_3mf(box, dir / "box.3mf", "box");
  const RawGeometry g = read_3mf(dir / "box.3mf");
  EXPECT_TRUE(g.units_in_mm);
  EXPECT_EQ(g.bodies, 1u);
  EXPECT_FALSE(g.is_point_cloud);
  EXPECT_EQ(g.mesh.vertices, box.vertices);  // these values are exact in float
  EXPECT_EQ(g.mesh.triangles, box.triangles);
  // read_geometry dispatches .3mf here too.
  EXPECT_EQ(read_geometry(dir / "box.3mf").mesh.triangles.size(), 12u);
}

TEST(Reader3mf, WriteIsDeterministic) {
  TempDir dir("ff-3mf");
  const TriangleMesh box = box_mesh(1, 2, 3);
  write_3mf(box, dir / "a.3mf", "part");
  write_3mf(box, dir / "b.3mf", "part");
  const std::string a = read_file_bytes(dir / "a.3mf");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, read_file_bytes(dir / "b.3mf"));
  write_3mf(box, dir / "c.3mf", "other name");
  EXPECT_NE(a, read_file_bytes(dir / "c.3mf"));
}

// A 3MF package written by hand (stored zip entries), independent of lib3mf's writer.
std::uint32_t crc32(const std::string& s) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : s) {
    c ^= static_cast<unsigned char>(ch);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

std::string stored_zip(const std::vector<std::pair<std::string, std::string>>& files) {
  std::string out;
  std::string central;
  for (const auto& [name, data] : files) {
    const auto offset = static_cast<std::uint32_t>(out.size());
    const std::uint32_t crc = crc32(data);
    const auto size = static_cast<std::uint32_t>(data.size());
    const auto name_len = static_cast<std::uint16_t>(name.size());
    put<std::uint32_t>(out, 0x04034b50u);
    put<std::uint16_t>(out, 20);
    put<std::uint16_t>(out, 0);
    put<std::uint16_t>(out, 0);  // stored
    put<std::uint16_t>(out, 0);
    put<std::uint16_t>(out, 0x21);  // 1980-01-01
    put<std::uint32_t>(out, crc);
    put<std::uint32_t>(out, size);
    put<std::uint32_t>(out, size);
    put<std::uint16_t>(out, name_len);
    put<std::uint16_t>(out, 0);
    out += name + data;
    put<std::uint32_t>(central, 0x02014b50u);
    put<std::uint16_t>(central, 20);
    put<std::uint16_t>(central, 20);
    put<std::uint16_t>(central, 0);
    put<std::uint16_t>(central, 0);
    put<std::uint16_t>(central, 0);
    put<std::uint16_t>(central, 0x21);
    put<std::uint32_t>(central, crc);
    put<std::uint32_t>(central, size);
    put<std::uint32_t>(central, size);
    put<std::uint16_t>(central, name_len);
    put<std::uint16_t>(central, 0);
    put<std::uint16_t>(central, 0);
    put<std::uint16_t>(central, 0);
    put<std::uint16_t>(central, 0);
    put<std::uint32_t>(central, 0);
    put<std::uint32_t>(central, offset);
    central += name;
  }
  const auto central_offset = static_cast<std::uint32_t>(out.size());
  out += central;
  put<std::uint32_t>(out, 0x06054b50u);
  put<std::uint16_t>(out, 0);
  put<std::uint16_t>(out, 0);
  put<std::uint16_t>(out, static_cast<std::uint16_t>(files.size()));
  put<std::uint16_t>(out, static_cast<std::uint16_t>(files.size()));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(central.size()));
  put<std::uint32_t>(out, central_offset);
  put<std::uint16_t>(out, 0);
  return out;
}

std::string package_3mf(const std::string& model_xml) {
  const std::string types =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<Types xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\">"
      "<Default Extension=\"rels\" ContentType=\"application/vnd.openxmlformats-package.relationships+xml\"/>"
      "<Default Extension=\"model\" ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/></Types>";
  const std::string rels =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<Relationships xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\">"
      "<Relationship Target=\"/3D/3dmodel.model\" Id=\"rel0\" "
      "Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/></Relationships>";
  return stored_zip({{"[Content_Types].xml", types}, {"_rels/.rels", rels}, {"3D/3dmodel.model", model_xml}});
}

TEST(Reader3mf, UnitsComponentsAndTransforms) {
  // Object 1: one triangle. Object 2: object 1 twice, shifted by +10 in x, and as is.
  // Build: object 2 turned by 90° about z and moved by (0, 0, 5); object 1 as is.
  // Unit centimetre: every coordinate times 10 in mm.
  const std::string model =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<model unit=\"centimeter\" xml:lang=\"en-US\" "
      "xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\">"
      "<resources>"
      "<object id=\"1\" type=\"model\"><mesh><vertices>"
      "<vertex x=\"1\" y=\"0\" z=\"0\"/><vertex x=\"0\" y=\"2\" z=\"0\"/><vertex x=\"0\" y=\"0\" z=\"3\"/>"
      "</vertices><triangles><triangle v1=\"0\" v2=\"1\" v3=\"2\"/></triangles></mesh></object>"
      "<object id=\"2\" type=\"model\"><components>"
      "<component objectid=\"1\" transform=\"1 0 0 0 1 0 0 0 1 10 0 0\"/>"
      "<component objectid=\"1\"/>"
      "</components></object>"
      "</resources><build>"
      "<item objectid=\"2\" transform=\"0 1 0 -1 0 0 0 0 1 0 0 5\"/>"
      "<item objectid=\"1\"/>"
      "</build></model>";
  TempDir dir("ff-3mf");
  write_text(dir / "asm.3mf", package_3mf(model));
  const RawGeometry g = read_3mf(dir / "asm.3mf");
  EXPECT_TRUE(g.units_in_mm);
  EXPECT_EQ(g.bodies, 3u);
  ASSERT_EQ(g.mesh.vertices.size(), 9u);
  ASSERT_EQ(g.mesh.triangles.size(), 3u);
  // 3MF row-vector convention: (x, y, z) → (−y, x, z + 5) for the build item.
  const auto R = [](const Vec3& p) { return Vec3(-p.y(), p.x(), p.z() + 5); };
  const Vec3 a(1, 0, 0), b(0, 2, 0), c(0, 0, 3), shift(10, 0, 0);
  const std::vector<Vec3> expected{10 * R(a + shift), 10 * R(b + shift), 10 * R(c + shift), 10 * R(a), 10 * R(b),
                                   10 * R(c),         10 * a,            10 * b,            10 * c};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_LT((g.mesh.vertices[i] - expected[i]).norm(), 1e-9) << i << ": " << g.mesh.vertices[i].transpose();
  }
  EXPECT_EQ(g.mesh.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(g.mesh.triangles[2], (Triangle{6, 7, 8}));
  EXPECT_TRUE(g.warnings.empty());  // converting a declared unit is not a warning
}

TEST(Reader3mf, UnreadableFileNamesTheFileAndLib3mfsError) {
  TempDir dir("ff-3mf");
  write_text(dir / "junk.3mf", "this is not a zip archive");
  const std::string path = (dir / "junk.3mf").string();
  EXPECT_ERROR(read_3mf(dir / "junk.3mf"), path + ": lib3mf failed to read the file: Could not read ZIP file");
  EXPECT_ERROR(read_3mf(dir / "missing.3mf"), "missing.3mf: lib3mf failed to read the file");
  // A valid package whose model has an empty build.
  write_text(dir / "empty.3mf",
             package_3mf("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<model unit=\"millimeter\" "
                         "xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\"><resources/>"
                         "<build/></model>"));
  EXPECT_ERROR(read_3mf(dir / "empty.3mf"), "empty.3mf: no triangles");
}

// ---------------------------------------------------------------------------------
// Shared helpers and dispatch

TEST(ReaderDispatch, ReadGeometryByExtension) {
  TempDir dir("ff-read");
  const TriangleMesh box = box_mesh(1, 2, 3);
  write_text(dir / "b.STL", binary_stl(box, "x"));
  write_text(dir / "b.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write_text(dir / "b.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  write_text(dir / "b.ply", make_ply("binary_little_endian", box_ply_elements()));
  EXPECT_EQ(read_geometry(dir / "b.STL").mesh.triangles.size(), 12u);
  EXPECT_EQ(read_geometry(dir / "b.obj").mesh.triangles.size(), 1u);
  EXPECT_EQ(read_geometry(dir / "b.off").mesh.triangles.size(), 1u);
  EXPECT_EQ(read_geometry(dir / "b.ply").mesh.triangles.size(), 12u);
  write_text(dir / "empty.stl", "");
  EXPECT_ERROR(read_geometry(dir / "empty.stl"), "empty.stl: the file is empty");
}

// Every reader rejects garbage with an InputError and nothing else: a small,
// deterministic stand-in for the libFuzzer runs (mutations of valid files).
TEST(ReaderRobustness, MutatedInputsOnlyEverThrowInputError) {
  std::vector<std::pair<std::string, std::function<RawGeometry(std::string_view)>>> seeds;
  const auto stl = [](std::string_view d) { return parse_stl(d, "m.stl"); };
  const auto obj = [](std::string_view d) { return parse_obj(d, "m.obj"); };
  const auto ply = [](std::string_view d) { return parse_ply(d, "m.ply"); };
  const auto off = [](std::string_view d) { return parse_off(d, "m.off"); };
  const TriangleMesh box = box_mesh(1, 2, 3);
  seeds.emplace_back(binary_stl(box, "solid x"), stl);
  seeds.emplace_back(ascii_stl(box), stl);
  seeds.emplace_back("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nf 1 2 3 4\nf -1 -2 -3\n", obj);
  for (const char* f : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    seeds.emplace_back(make_ply(f, box_ply_elements()), ply);
  }
  seeds.emplace_back("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 1\n3 0 1 2\n4 0 1 3 2\n", off);
  std::uint64_t state = 12345;
  const auto rnd = [&] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  int accepted = 0;
  int rejected = 0;
  for (const auto& [seed, parse] : seeds) {
    for (int trial = 0; trial < 400; ++trial) {
      std::string d = seed;
      const int edits = 1 + static_cast<int>(rnd() % 4);
      for (int e = 0; e < edits && !d.empty(); ++e) {
        const std::size_t at = rnd() % d.size();
        switch (rnd() % 5) {
          case 0: d[at] = static_cast<char>(rnd()); break;
          case 1: d.resize(at); break;
          case 2: d.insert(at, 1, "0123456789-+.e \nnaif/#"[rnd() % 22]); break;
          case 3: d.erase(at, 1); break;
          default: d[at] = static_cast<char>(0xFF); break;
        }
      }
      try {
        (void)parse(d);
        ++accepted;
      } catch (const InputError&) {
        ++rejected;
      }  // anything else escapes and fails the test
    }
  }
  EXPECT_GT(rejected, 0);
  EXPECT_GT(accepted, 0);
}

// ---------------------------------------------------------------------------------
// The third-party corpus (../shared/data/objects): triangle counts and box extents as
// its MANIFEST.md states them (extents to the precision printed there, at least 1e-3).

struct CorpusEntry {
  const char* path;
  std::size_t triangles;
  std::array<double, 3> extents;
  int decimals;  // digits after the point in the MANIFEST's extents
};

TEST(ReaderCorpus, TriangleCountsAndExtentsMatchTheManifest) {
  auto dir = test::corpus_dir();
  // Run outside ctest (no FINGERFORGE_SHARED_DIR): the default CMake uses, ../shared.
  if (!dir && std::getenv("FINGERFORGE_SHARED_DIR") == nullptr) {
    const fs::path fallback = fs::path(__FILE__).parent_path() / "../../../shared/data/objects";
    if (fs::is_directory(fallback)) dir = fs::canonical(fallback);
  }
  if (!dir) GTEST_SKIP() << "the shared corpus (FINGERFORGE_SHARED_DIR/data/objects) is not present";
  const CorpusEntry entries[] = {
      {"debian-occt-misc/TR12J_OCC64K.stl", 67498, {506, 500.5, 320.5}, 1},
      {"debian-occt-misc/sh1.stl", 3290, {67.5, 74.98, 75}, 2},
      {"debian-occt-misc/sh2.stl", 7196, {103.5, 39.9, 80}, 1},
      {"debian-occt-misc/video_part.stl", 9694, {500, 120, 72.91}, 2},
      {"debian-occt-misc/motor.stl", 13506, {209, 95, 188.9}, 1},
      {"nist-ariac/ariac2021_assembly_pump_collision.stl", 2076, {0.1262, 0.1262, 0.1262}, 4},
      {"debian-cgal-data/pinion.off", 1300, {1.66, 1.69, 1.77}, 2},
      {"debian-cgal-data/joint.off", 446, {0.75, 1, 0.954}, 3},
      {"debian-cgal-data/fandisk.off", 12946, {0.921, 0.511, 1}, 3},
      {"ycb-kwonathan-ycb_urdfs/025_mug.stl", 16384, {0.117, 0.09313, 0.0813}, 5},
      {"ycb-kwonathan-ycb_urdfs/035_power_drill.stl", 16384, {0.1842, 0.1875, 0.05729}, 5},
      {"ycb-kwonathan-ycb_urdfs/036_wood_block.stl", 16384, {0.1039, 0.1035, 0.206}, 4},
      {"ycb-kwonathan-ycb_urdfs/073-a_lego_duplo.ply", 16384, {0.06412, 0.03252, 0.02393}, 5},
      {"ycb-eleramp-pybullet-object-models/YcbTomatoSoupCan.obj", 15728, {0.06785, 0.06775, 0.102}, 5},
  };
  std::map<std::string, const CorpusEntry*> expected;
  for (const CorpusEntry& e : entries) expected[e.path] = &e;
  std::size_t checked = 0;
  for (const auto& f : fs::recursive_directory_iterator(*dir)) {
    if (!f.is_regular_file()) continue;
    std::string ext = f.path().extension().string();
    for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".off") continue;
    const std::string rel = fs::relative(f.path(), *dir).generic_string();
    SCOPED_TRACE(rel);
    RawGeometry g;
    ASSERT_NO_THROW(g = read_geometry(f.path()));
    EXPECT_FALSE(g.is_point_cloud);
    EXPECT_FALSE(g.units_in_mm);
    const auto it = expected.find(rel);
    if (it == expected.end()) {
      EXPECT_GT(g.mesh.triangles.size(), 0u) << "not in the table of expectations";
      continue;
    }
    const CorpusEntry& e = *it->second;
    EXPECT_EQ(g.mesh.triangles.size(), e.triangles);
    const Vec3 ext3 = bounding_box(g.mesh.vertices).extents();
    for (int k = 0; k < 3; ++k) {
      const double want = e.extents[static_cast<std::size_t>(k)];
      const double tol = std::max(1e-3 * want, 0.5 * std::pow(10.0, -e.decimals)) * (1 + 1e-9);
      EXPECT_NEAR(ext3[k], want, tol) << "extent " << k;
    }
    ++checked;
  }
  EXPECT_EQ(checked, std::size(entries)) << "some files named in the MANIFEST are missing";
}

}  // namespace
}  // namespace fingerforge
