// Format dispatch, whole-file reads and the binary STL writer.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/io.hpp"
#include "fingerforge/part/cad_import.hpp"
#include "fingerforge/part/readers.hpp"

namespace fingerforge {

namespace fs = std::filesystem;

const char* format_name(FileFormat f) {
  switch (f) {
    case FileFormat::stl: return "STL";
    case FileFormat::obj: return "OBJ";
    case FileFormat::ply: return "PLY";
    case FileFormat::off: return "OFF";
    case FileFormat::threemf: return "3MF";
    case FileFormat::step: return "STEP";
    case FileFormat::iges: return "IGES";
  }
  return "?";
}

FileFormat format_from_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".stl") return FileFormat::stl;
  if (ext == ".obj") return FileFormat::obj;
  if (ext == ".ply") return FileFormat::ply;
  if (ext == ".off") return FileFormat::off;
  if (ext == ".3mf") return FileFormat::threemf;
  if (ext == ".step" || ext == ".stp") return FileFormat::step;
  if (ext == ".iges" || ext == ".igs") return FileFormat::iges;
  throw InputError(path.string() + ": unknown file type '" + path.extension().string() +
                   "'; expected one of .stl .obj .ply .off .3mf .step .stp .iges .igs");
}

std::string read_file_bytes(const fs::path& path) { return read_file(path, "a part file"); }

static void check_readable_file(const fs::path& path) { require_regular_file(path, "a part file", false); }

void validate_tessellation(const ReadOptions& tess) {
  if (!(std::isfinite(tess.chordal_deflection_mm) && tess.chordal_deflection_mm > 0)) {
    throw InputError("chordal_deflection_mm: expected a positive number of mm, got " +
                     std::to_string(tess.chordal_deflection_mm));
  }
  if (!(std::isfinite(tess.angular_deflection_rad) && tess.angular_deflection_rad > 0)) {
    throw InputError("angular_deflection_rad: expected a positive angle, got " +
                     std::to_string(tess.angular_deflection_rad));
  }
}

RawGeometry read_geometry(const fs::path& path, const ReadOptions& options) {
  const FileFormat format = format_from_extension(path);
  const std::string source = path.string();
  switch (format) {
    case FileFormat::stl: return parse_stl(read_file_bytes(path), source);
    case FileFormat::obj: return parse_obj(read_file_bytes(path), source);
    case FileFormat::ply: return parse_ply(read_file_bytes(path), source);
    case FileFormat::off: return parse_off(read_file_bytes(path), source);
    case FileFormat::threemf: check_readable_file(path); return read_3mf(path);
    case FileFormat::step: check_readable_file(path); return read_step(path, options);
    case FileFormat::iges: check_readable_file(path); return read_iges(path, options);
  }
  throw InputError(source + ": unsupported format");
}

static void put_f32(std::string& out, double v) {
  const float f = static_cast<float>(v);
  char b[4];
  std::memcpy(b, &f, 4);  // x86_64 and aarch64 are little-endian, as STL is
  out.append(b, 4);
}

void write_stl_binary(const TriangleMesh& mesh, const fs::path& path, std::string_view header) {
  std::string out;
  out.reserve(84 + 50 * mesh.triangles.size());
  std::array<char, 80> h{};
  std::memcpy(h.data(), header.data(), std::min<std::size_t>(header.size(), 80));
  out.append(h.data(), 80);
  const auto n = static_cast<std::uint32_t>(mesh.triangles.size());
  char nb[4];
  std::memcpy(nb, &n, 4);
  out.append(nb, 4);
  for (const Triangle& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    Vec3 nrm = (b - a).cross(c - a);
    const double len = nrm.norm();
    if (len > 0) nrm /= len;
    for (int k = 0; k < 3; ++k) put_f32(out, nrm[k]);
    for (const Vec3* p : {&a, &b, &c}) {
      for (int k = 0; k < 3; ++k) put_f32(out, (*p)[k]);
    }
    out.append(2, '\0');
  }
  write_file(path, out);
}

}  // namespace fingerforge
