#pragma once
// Parsers for the mesh and point-cloud formats fingerforge reads (SPEC §1). STL, OBJ,
// PLY and OFF are read by our own small readers, which parse from memory so that they
// can be fuzzed; 3MF goes through lib3mf; STEP and IGES through OpenCASCADE
// (fingerforge/part/cad_import.hpp). Every reader throws InputError naming the source
// and the problem; none of them trusts counts or normals stored in the file.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "fingerforge/core/warnings.hpp"
#include "fingerforge/part/mesh.hpp"

namespace fingerforge {

enum class FileFormat { stl, obj, ply, off, threemf, step, iges };

[[nodiscard]] const char* format_name(FileFormat f);

// The format implied by a file name's extension (case-insensitive); InputError for an
// unknown extension, naming the file and the supported extensions.
[[nodiscard]] FileFormat format_from_extension(const std::filesystem::path& path);

// What a reader returns: geometry in the file's own coordinates and units.
struct RawGeometry {
  TriangleMesh mesh;           // triangles (polygons are fan-triangulated)
  PointCloud cloud;            // filled instead of mesh for a point cloud
  bool is_point_cloud = false;
  bool units_in_mm = false;    // true when the file carried its own units and the
                               // reader converted to mm (STEP, IGES, 3MF)
  std::size_t bodies = 1;      // solids / objects in the file (assemblies become one part)
  Warnings warnings;
};

// Parse a buffer. `source` names the data in error messages (usually the file path).
[[nodiscard]] RawGeometry parse_stl(std::string_view data, const std::string& source);
[[nodiscard]] RawGeometry parse_obj(std::string_view data, const std::string& source);
[[nodiscard]] RawGeometry parse_ply(std::string_view data, const std::string& source);
[[nodiscard]] RawGeometry parse_off(std::string_view data, const std::string& source);

// A part file's bytes: core's read_file(path, "a part file"), InputError for a missing
// file, a directory, or an unreadable file, naming the path.
[[nodiscard]] std::string read_file_bytes(const std::filesystem::path& path);

// 3MF through lib3mf; units from the file's unit attribute, converted to mm.
[[nodiscard]] RawGeometry read_3mf(const std::filesystem::path& path);

// Any supported file, by extension. CAD formats use the tessellation settings given.
struct ReadOptions {
  double chordal_deflection_mm = 0.05;  // SPEC §1
  double angular_deflection_rad = 0.1;  // SPEC §1
  // OpenCASCADE meshes a STEP or IGES part's faces in parallel, on the caller's TBB arena
  // (issue 16); false meshes them one after the other. The triangles are the same either
  // way, bit for bit (tests/cad/cad_import_test.cpp, CadMeshing): a check, not a setting.
  bool parallel_meshing = true;
};
// InputError unless both deflections are finite and positive, naming the field.
void validate_tessellation(const ReadOptions& options);

[[nodiscard]] RawGeometry read_geometry(const std::filesystem::path& path, const ReadOptions& options = {});

// Binary STL of a mesh (facet normals computed from the winding). Deterministic bytes.
void write_stl_binary(const TriangleMesh& mesh, const std::filesystem::path& path,
                      std::string_view header = "fingerforge");

// 3MF of a mesh through lib3mf: one mesh object called `name`, one build item, unit
// millimetre. Deterministic bytes (the UUIDs are derived from the content). InputError
// naming the path when it cannot be written.
void write_3mf(const TriangleMesh& mesh, const std::filesystem::path& path, const std::string& name);

}  // namespace fingerforge
