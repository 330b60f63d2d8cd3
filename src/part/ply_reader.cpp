// PLY (Stanford polygon format): ascii, binary_little_endian and binary_big_endian.
// Any list of elements is accepted: "vertex" gives x, y, z (any scalar type) and, when
// present, nx, ny, nz; "face" gives polygons through its vertex_indices (or
// vertex_index) list, fan-triangulated; every other element and property is skipped.
// Without faces, vertices with normals are an oriented point cloud (SPEC §1).
// Element counts are checked against the bytes left before anything is allocated.
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

#include "fingerforge/core/text.hpp"
#include "fingerforge/part/readers.hpp"
#include "part/reader_util.hpp"

namespace fingerforge {

namespace {

using detail::fail;
using detail::num;
using detail::quote;

enum class Scalar { i8, u8, i16, u16, i32, u32, f32, f64 };

std::optional<Scalar> scalar_from_name(std::string_view n) {
  if (n == "char" || n == "int8") return Scalar::i8;
  if (n == "uchar" || n == "uint8") return Scalar::u8;
  if (n == "short" || n == "int16") return Scalar::i16;
  if (n == "ushort" || n == "uint16") return Scalar::u16;
  if (n == "int" || n == "int32") return Scalar::i32;
  if (n == "uint" || n == "uint32") return Scalar::u32;
  if (n == "float" || n == "float32") return Scalar::f32;
  if (n == "double" || n == "float64") return Scalar::f64;
  return std::nullopt;
}

std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::i8:
    case Scalar::u8: return 1;
    case Scalar::i16:
    case Scalar::u16: return 2;
    case Scalar::i32:
    case Scalar::u32:
    case Scalar::f32: return 4;
    case Scalar::f64: return 8;
  }
  return 1;
}

bool is_integer(Scalar s) { return s != Scalar::f32 && s != Scalar::f64; }

enum class Format { ascii, binary_le, binary_be };

// What a vertex property is used for.
enum class Role { none, x, y, z, nx, ny, nz, indices };

struct Property {
  std::string name;
  Scalar type = Scalar::f32;
  bool is_list = false;
  Scalar count_type = Scalar::u8;
  Role role = Role::none;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::size_t header_line = 0;
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;  // first byte after "end_header\n"
  std::size_t body_first_line = 1;
};

Header parse_header(std::string_view data, const std::string& source) {
  Header h;
  std::size_t pos = 0;
  std::size_t ln = 0;
  bool have_format = false;
  std::vector<std::string_view> tok;
  // Header lines end with '\n' (a '\r' before it is dropped): binary data follows the
  // last one directly, so a lone '\r' cannot count as a line end here.
  for (;;) {
    if (pos >= data.size())
      fail(source, "missing 'end_header': the header is not terminated (" + plural(ln, "line") + " read)");
    const std::size_t nl = data.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? data.size() : nl;
    std::string_view line = data.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = nl == std::string_view::npos ? data.size() : nl + 1;
    ++ln;
    if (ln == 1) {
      if (detail::trim(line) != "ply")
        fail(source, "not a PLY file: the first line is " + quote(line) + ", expected 'ply'");
      continue;
    }
    detail::split_tokens(line, tok);
    if (tok.empty()) continue;
    const std::string_view kw = tok[0];
    if (kw == "comment" || kw == "obj_info") continue;
    if (kw == "end_header") break;
    if (kw == "format") {
      if (tok.size() < 2) fail(source, "header line " + num(ln) + ": 'format' needs a format name");
      if (tok[1] == "ascii") {
        h.format = Format::ascii;
      } else if (tok[1] == "binary_little_endian") {
        h.format = Format::binary_le;
      } else if (tok[1] == "binary_big_endian") {
        h.format = Format::binary_be;
      } else {
        fail(source, "header line " + num(ln) + ": unknown PLY format " + quote(tok[1]) +
                         "; expected ascii, binary_little_endian or binary_big_endian");
      }
      have_format = true;
    } else if (kw == "element") {
      std::uint64_t count = 0;
      if (tok.size() != 3 || !detail::parse_uint64(tok[2], count)) {
        fail(source, "header line " + num(ln) + ": expected 'element <name> <count>', found " + quote(line));
      }
      h.elements.push_back({std::string(tok[1]), count, ln, {}});
    } else if (kw == "property") {
      if (h.elements.empty()) fail(source, "header line " + num(ln) + ": 'property' before any 'element'");
      Property p;
      if (tok.size() >= 2 && tok[1] == "list") {
        if (tok.size() != 5) {
          fail(source, "header line " + num(ln) + ": expected 'property list <count type> <item type> <name>', found " +
                           quote(line));
        }
        const auto ct = scalar_from_name(tok[2]);
        const auto it = scalar_from_name(tok[3]);
        if (!ct || !it) {
          fail(source, "header line " + num(ln) + ": unknown property type " + quote(!ct ? tok[2] : tok[3]));
        }
        if (!is_integer(*ct)) fail(source, "header line " + num(ln) + ": a list count type must be an integer type");
        p.is_list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = std::string(tok[4]);
      } else {
        if (tok.size() != 3)
          fail(source, "header line " + num(ln) + ": expected 'property <type> <name>', found " + quote(line));
        const auto t = scalar_from_name(tok[1]);
        if (!t) fail(source, "header line " + num(ln) + ": unknown property type " + quote(tok[1]));
        p.type = *t;
        p.name = std::string(tok[2]);
      }
      h.elements.back().properties.push_back(std::move(p));
    } else {
      fail(source, "header line " + num(ln) + ": unexpected " + quote(line) + " (missing 'end_header'?)");
    }
  }
  if (!have_format) fail(source, "the PLY header has no 'format' line");
  h.data_offset = pos;
  h.body_first_line = ln + 1;
  return h;
}

// What is being read, for an error message: pieces joined only when one is needed, so
// that reading a value costs no allocation.
struct What {
  std::array<std::string_view, 5> parts{};
  std::uint64_t index = UINT64_MAX;  // appended when set
  [[nodiscard]] std::string str() const {
    std::string s;
    for (const std::string_view p : parts) s += p;
    if (index != UINT64_MAX) s += " " + num(index);
    return s;
  }
};

// Reads the body in one of the three encodings. Values come back as double: every PLY
// scalar type (up to 32-bit integers) converts exactly.
class BinaryBody {
 public:
  BinaryBody(std::string_view data, const std::string& source, std::size_t offset, bool big_endian)
      : cur_(data, source, offset), big_(big_endian) {}

  double scalar(Scalar s, const What& what) {
    ensure(scalar_size(s), what);
    switch (s) {
      case Scalar::i8: return cur_.read<std::int8_t>(big_, {});
      case Scalar::u8: return cur_.read<std::uint8_t>(big_, {});
      case Scalar::i16: return cur_.read<std::int16_t>(big_, {});
      case Scalar::u16: return cur_.read<std::uint16_t>(big_, {});
      case Scalar::i32: return cur_.read<std::int32_t>(big_, {});
      case Scalar::u32: return cur_.read<std::uint32_t>(big_, {});
      case Scalar::f32: return cur_.read<float>(big_, {});
      case Scalar::f64: return cur_.read<double>(big_, {});
    }
    return 0.0;
  }
  void skip_scalar(Scalar s, const What& what) {
    ensure(scalar_size(s), what);
    cur_.skip(scalar_size(s), {});
  }
  // n < 2^32 (list_count) and items are at most 8 bytes, so n·size cannot overflow.
  void skip_list_items(Scalar s, std::uint64_t n, const What& what) {
    const auto bytes = static_cast<std::size_t>(n * scalar_size(s));
    ensure(bytes, what);
    cur_.skip(bytes, {});
  }
  [[nodiscard]] std::size_t remaining() const { return cur_.remaining(); }
  [[nodiscard]] std::string where() const { return "at byte offset " + num(cur_.offset()); }
  // Smallest number of bytes an element can take: lists may be empty, except a face's
  // index list, which needs 3 corners.
  static std::uint64_t min_bytes(const Element& e) {
    std::uint64_t n = 0;
    for (const Property& p : e.properties) {
      n += scalar_size(p.is_list ? p.count_type : p.type);
      if (p.role == Role::indices) n += 3 * scalar_size(p.type);
    }
    return n;
  }
  static constexpr std::uint64_t kSlack = 0;

 private:
  void ensure(std::size_t n, const What& what) const {
    if (!cur_.has(n)) cur_.need(n, what.str());
  }

  detail::ByteCursor cur_;
  bool big_;
};

class AsciiBody {
 public:
  AsciiBody(std::string_view data, const std::string& source, std::size_t offset, std::size_t first_line)
      : tok_(data.substr(offset), first_line), source_(source) {}

  double scalar(Scalar, const What& what) {
    const std::string_view t = tok_.next();
    if (t.empty()) {
      fail(source_,
           "truncated: the file ends after line " + num(tok_.line()) + " where " + what.str() + " was expected");
    }
    const detail::ParsedDouble d = detail::parse_double(t);
    if (d.status == detail::NumberStatus::not_a_number) {
      fail(source_, "line " + num(tok_.line()) + ": expected a number (" + what.str() + "), found " + quote(t));
    }
    return d.value;  // nan or inf when not finite: the caller decides
  }
  void skip_scalar(Scalar s, const What& what) { (void)scalar(s, what); }
  void skip_list_items(Scalar s, std::uint64_t n, const What& what) {
    // Each item is a token of at least one byte, so this ends within the data.
    for (std::uint64_t i = 0; i < n; ++i) skip_scalar(s, what);
  }
  [[nodiscard]] std::size_t remaining() const { return tok_.remaining(); }
  [[nodiscard]] std::string where() const { return "at line " + num(tok_.line()); }
  // A value is a token plus a separator (except perhaps the very last one, hence
  // kSlack); a face's index list has at least 3 items after its length.
  static std::uint64_t min_bytes(const Element& e) {
    std::uint64_t n = 0;
    for (const Property& p : e.properties) n += p.role == Role::indices ? 8 : 2;
    return n;
  }
  static constexpr std::uint64_t kSlack = 1;

 private:
  detail::TokenReader tok_;
  const std::string& source_;
};

class PlyParser {
 public:
  PlyParser(std::string_view data, const std::string& source) : data_(data), source_(source) {}

  RawGeometry run() {
    Header h = parse_header(data_, source_);
    assign_roles(h);
    if (h.format == Format::ascii) {
      AsciiBody body(data_, source_, h.data_offset, h.body_first_line);
      read_body(h, body);
    } else {
      BinaryBody body(data_, source_, h.data_offset, h.format == Format::binary_be);
      read_body(h, body);
    }
    return finish();
  }

 private:
  void assign_roles(Header& h) {
    for (Element& e : h.elements) {
      if (e.name == "vertex") {
        if (vertex_ != nullptr) fail(source_, "header line " + num(e.header_line) + ": a second 'vertex' element");
        vertex_ = &e;
        static constexpr std::array<std::pair<std::string_view, Role>, 6> kRoles{
            {{"x", Role::x}, {"y", Role::y}, {"z", Role::z}, {"nx", Role::nx}, {"ny", Role::ny}, {"nz", Role::nz}}};
        for (Property& p : e.properties) {
          for (const auto& [name, role] : kRoles) {
            if (p.name == name && !p.is_list) p.role = role;
          }
        }
        for (const char* axis : {"x", "y", "z"}) {
          bool found = false;
          for (const Property& p : e.properties) found = found || (p.role != Role::none && p.name == axis);
          if (!found) {
            fail(source_,
                 "header line " + num(e.header_line) + ": the vertex element has no scalar property '" + axis + "'");
          }
        }
        unsigned normal_parts = 0;  // bit mask of nx, ny, nz
        for (const Property& p : e.properties) {
          if (p.role == Role::nx) normal_parts |= 1u;
          if (p.role == Role::ny) normal_parts |= 2u;
          if (p.role == Role::nz) normal_parts |= 4u;
        }
        has_normals_ = normal_parts == 7u;
        nv_ = e.count;
      } else if (e.name == "face") {
        if (face_ != nullptr) fail(source_, "header line " + num(e.header_line) + ": a second 'face' element");
        face_ = &e;
        for (Property& p : e.properties) {
          if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
            p.role = Role::indices;
            break;
          }
        }
        bool found = false;
        for (const Property& p : e.properties) found = found || p.role == Role::indices;
        if (!found && e.count > 0) {
          fail(source_, "header line " + num(e.header_line) +
                            ": the face element has no list property 'vertex_indices' (or 'vertex_index')");
        }
      }
    }
    if (vertex_ == nullptr) fail(source_, "the PLY header has no 'vertex' element");
  }

  template <class Body>
  void read_body(const Header& h, Body& body) {
    for (const Element& e : h.elements) {
      if (e.properties.empty() || e.count == 0) continue;  // nothing stored
      const std::uint64_t min = Body::min_bytes(e);
      if (min > 0 && e.count > (body.remaining() + Body::kSlack) / min) {
        fail(source_, "header line " + num(e.header_line) + " says " + num(e.count) + " '" + e.name + "' " +
                          (e.count == 1 ? "element, which needs" : "elements, which need") + " at least " +
                          plural(min, "byte") + " each, but only " + plural(body.remaining(), "byte") +
                          " of data " + (body.remaining() == 1 ? "follows " : "follow ") + body.where());
      }
      if (&e == vertex_) {
        detail::check_vertex_count(e.count, source_);
        g_.mesh.vertices.reserve(e.count);
        if (has_normals_) normals_.reserve(e.count);
      } else if (&e == face_) {
        g_.mesh.triangles.reserve(e.count);
      }
      for (std::uint64_t i = 0; i < e.count; ++i) {
        if (&e == vertex_) {
          read_vertex(e, i, body);
        } else if (&e == face_) {
          read_face(e, i, body);
        } else {
          skip_element(e, body);
        }
      }
    }
  }

  template <class Body>
  void skip_element(const Element& e, Body& body) {
    for (const Property& p : e.properties) {
      if (p.is_list) {
        const std::uint64_t n = list_count(p, body, e.name);
        body.skip_list_items(p.type, n, What{{"list '", p.name, "' of element '", e.name, "'"}});
      } else {
        body.skip_scalar(p.type, What{{"property '", p.name, "' of element '", e.name, "'"}});
      }
    }
  }

  template <class Body>
  std::uint64_t list_count(const Property& p, Body& body, const std::string& element) {
    const double c = body.scalar(p.count_type, What{{"the length of list '", p.name, "'"}});
    if (!(c >= 0) || c != std::floor(c) || c > 4294967295.0) {
      fail(source_, "element '" + element + "' " + body.where() + ": list '" + p.name + "' has an invalid length " +
                        std::to_string(c));
    }
    return static_cast<std::uint64_t>(c);
  }

  template <class Body>
  void read_vertex(const Element& e, std::uint64_t i, Body& body) {
    Vec3 p = Vec3::Zero();
    Vec3 n = Vec3::Zero();
    for (const Property& prop : e.properties) {
      if (prop.is_list) {
        body.skip_list_items(prop.type, list_count(prop, body, e.name), What{{"list '", prop.name, "' of a vertex"}});
        continue;
      }
      if (prop.role == Role::none) {
        body.skip_scalar(prop.type, What{{"vertex property '", prop.name, "'"}});
        continue;
      }
      const double v = body.scalar(prop.type, What{{"vertex property '", prop.name, "'"}});
      if (!std::isfinite(v)) {
        fail(source_, "vertex " + num(i) + " (counting from 0) " + body.where() + ": '" + prop.name +
                          "' is not finite (" + (std::isnan(v) ? "nan" : "inf") + ")");
      }
      switch (prop.role) {
        case Role::x: p.x() = v; break;
        case Role::y: p.y() = v; break;
        case Role::z: p.z() = v; break;
        case Role::nx: n.x() = v; break;
        case Role::ny: n.y() = v; break;
        case Role::nz: n.z() = v; break;
        default: break;
      }
    }
    g_.mesh.vertices.push_back(p);
    if (has_normals_) normals_.push_back(n);
  }

  template <class Body>
  void read_face(const Element& e, std::uint64_t i, Body& body) {
    for (const Property& prop : e.properties) {
      if (prop.role != Role::indices) {
        if (prop.is_list) {
          body.skip_list_items(prop.type, list_count(prop, body, e.name), What{{"list '", prop.name, "' of a face"}});
        } else {
          body.skip_scalar(prop.type, What{{"face property '", prop.name, "'"}});
        }
        continue;
      }
      const std::uint64_t k = list_count(prop, body, e.name);
      if (k < 3)
        fail(source_, "face " + num(i) + " (counting from 0) " + body.where() + " has " + plural(k, "corner") +
                          ", at least 3 needed");
      polygon_.clear();
      for (std::uint64_t j = 0; j < k; ++j) {
        const double v = body.scalar(prop.type, What{{"a vertex index of face"}, i});
        if (!(v >= 0) || v != std::floor(v) || v >= static_cast<double>(nv_)) {
          fail(source_, "face " + num(i) + " (counting from 0) " + body.where() + ": vertex index " +
                            std::to_string(v) + " is out of range (the file has " + plural(nv_, "vertex", "vertices") + ")");
        }
        polygon_.push_back(static_cast<std::uint32_t>(v));
      }
      detail::add_fan(g_.mesh.triangles, polygon_);
    }
  }

  RawGeometry finish() {
    if (!g_.mesh.triangles.empty()) return std::move(g_);
    if (!has_normals_) {
      fail(source_, "PLY has no faces and no normals: neither a mesh nor an oriented point cloud");
    }
    if (g_.mesh.vertices.empty()) fail(source_, "the PLY point cloud has no points");
    RawGeometry out;
    out.is_point_cloud = true;
    out.cloud.points = std::move(g_.mesh.vertices);
    out.cloud.normals = std::move(normals_);
    out.warnings = std::move(g_.warnings);
    return out;
  }

  std::string_view data_;
  const std::string& source_;
  const Element* vertex_ = nullptr;
  const Element* face_ = nullptr;
  bool has_normals_ = false;
  std::uint64_t nv_ = 0;
  RawGeometry g_;
  std::vector<Vec3> normals_;
  std::vector<std::uint32_t> polygon_;
};

}  // namespace

RawGeometry parse_ply(std::string_view data, const std::string& source) {
  return detail::parse_file(data, source, [&] { return PlyParser(data, source).run(); });
}

}  // namespace fingerforge
