#pragma once
// The part model (SPEC §1): a file loaded, converted to mm, oriented, validated and
// moved to the object frame O (origin at the centre of mass, +z towards the gripper).
#include <filesystem>
#include <optional>
#include <string>

#include "fingerforge/core/types.hpp"
#include "fingerforge/core/warnings.hpp"
#include "fingerforge/part/mass_properties.hpp"
#include "fingerforge/part/mesh.hpp"
#include "fingerforge/part/readers.hpp"
#include "fingerforge/part/validation.hpp"

namespace fingerforge {

enum class LengthUnit { mm, cm, m, in };

[[nodiscard]] double mm_per_unit(LengthUnit u);
[[nodiscard]] const char* unit_name(LengthUnit u);
// "mm", "cm", "m", "in"; InputError naming `field` otherwise.
[[nodiscard]] LengthUnit parse_unit(const std::string& text, const std::string& field = "units");

// Which file axis becomes +z (SPEC §1): a fixed active rotation U per axis.
enum class UpAxis { pos_x, neg_x, pos_y, neg_y, pos_z, neg_z };
[[nodiscard]] UpAxis parse_up_axis(const std::string& text, const std::string& field = "up");
[[nodiscard]] const char* up_axis_name(UpAxis a);
[[nodiscard]] Mat3 up_rotation(UpAxis a);
// R = Rz(rz)·Ry(ry)·Rx(rx), degrees (extrinsic X, then Y, then Z).
[[nodiscard]] Mat3 rotation_from_degrees(const Vec3& rxyz_deg);

struct LoadOptions {
  LengthUnit units = LengthUnit::mm;        // for formats without units (STL, OBJ, PLY, OFF)
  bool units_given = false;                 // the caller named the units explicitly
  double scale = 1.0;                       // a plain factor after the units, before up/rotation
                                            // (normalised meshes); finite and > 0
  UpAxis up = UpAxis::pos_z;
  Vec3 rotate_deg = Vec3::Zero();
  std::optional<Vec3> com_file;             // COM in the file's frame and units
  ReadOptions read;                         // CAD tessellation
  CleanOptions clean;
};

struct Part {
  std::filesystem::path source;
  FileFormat format = FileFormat::stl;
  bool is_point_cloud = false;
  TriangleMesh mesh_O;                 // frame O, mm
  PointCloud cloud_O;                  // frame O, mm, outward normals (point clouds)
  double mm_per_file_unit = 1.0;       // the units' factor (scale not included)
  LengthUnit units = LengthUnit::mm;   // the units applied (file's own for CAD)
  bool units_from_file = false;        // the file declared its units (CAD, 3MF): `units` is mm
  double scale = 1.0;                  // the caller's factor after the units
  Mat3 R_OF = Mat3::Identity();        // rotation R·U from file axes to O axes
  Vec3 com_file_mm = Vec3::Zero();     // COM in the file's axes, mm (after units and scale, before up/rotation)
  bool com_given = false;
  MassProperties mass;                 // volume (mm³), com = 0 in O, inertia per density in O
  Box3 bbox_O;
  double z_top = 0.0;                  // largest z in O (mm)
  std::size_t bodies = 1;
  ValidationReport validation;
  Warnings warnings;
};

// The largest coordinate magnitude a part may have once converted to mm (10^6 km): far
// beyond any part, and small enough that validation and the mass properties stay finite.
inline constexpr double kMaxCoordinateMm = 1e12;

// Loads, validates and frames a part. Throws InputError for an unusable file (naming the
// file and the problem), including an open or inconsistently wound mesh without a
// caller-given COM, a point cloud without one, and a coordinate (or given COM) beyond
// ±kMaxCoordinateMm in mm.
[[nodiscard]] Part load_part(const std::filesystem::path& path, const LoadOptions& options);

// The same pipeline on geometry already in memory (tests, generated parts).
[[nodiscard]] Part make_part(RawGeometry raw, const std::filesystem::path& source, FileFormat format,
                             const LoadOptions& options);

// Plausible parts are kMinPlausibleMm to kMaxPlausibleMm across (largest extent in mm, after
// units and scale); outside that range make_part warns (code "units") and names the unit
// that would bring the part closest to 100 mm across, if one does.
inline constexpr double kMinPlausibleMm = 1.5;
inline constexpr double kMaxPlausibleMm = 5000.0;

// A hint for an error that says the part is too small for something, e.g. a contact plane
// `needed_height_mm` below its top when the part is less tall than that: when reading the
// file in another unit would make the part taller than `needed_height_mm` and plausibly
// sized, a sentence naming that unit and the height it would give ("if the file is in
// metres, set units: m (the part would be 15 mm tall)"); for a file that declares its own
// units, the scale that would do the same. "" when no unit would.
[[nodiscard]] std::string likely_unit_hint(const Part& part, double needed_height_mm);

}  // namespace fingerforge
