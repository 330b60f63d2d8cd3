#pragma once
// The mesh-reader targets (stl, obj, ply, off): the bytes go through the reader and, when it
// accepts them, through the rest of load_part (make_part: units, orientation, validation and
// repair, mass properties, frame O) twice: as given, and with a caller's COM (which accepts
// open meshes and point clouds), units m and a rotation. Whatever comes out must be usable.
#include <cmath>
#include <string>

#include "fingerforge/part/part.hpp"
#include "fuzz_target.hpp"

namespace fingerforge::fuzz {

inline void check_part(const Part& part) {
  const auto finite = [](const auto& m) { return m.allFinite(); };
  for (const Vec3& p : part.mesh_O.vertices) {
    if (!finite(p)) violation("a vertex of the part is not finite");
  }
  for (const Triangle& t : part.mesh_O.triangles) {
    for (const std::uint32_t i : t) {
      if (i >= part.mesh_O.vertices.size()) violation("a triangle index is out of range");
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) violation("a degenerate triangle survived validation");
  }
  for (const Vec3& p : part.cloud_O.points) {
    if (!finite(p)) violation("a point of the cloud is not finite");
  }
  for (const Vec3& n : part.cloud_O.normals) {
    if (!finite(n) || (n.norm() != 0 && std::abs(n.norm() - 1) > 1e-9)) violation("a cloud normal is not a unit vector or zero");
  }
  if (!part.is_point_cloud && part.mesh_O.triangles.empty()) violation("a mesh part without triangles");
  if (!std::isfinite(part.mass.volume) || !finite(part.mass.inertia_per_density) || !finite(part.com_file_mm) ||
      !std::isfinite(part.z_top)) {
    violation("the part's mass properties or frame are not finite");
  }
  if (!part.com_given && !(part.mass.volume > 0)) violation("a part with a computed COM and no volume");
}

template <class Parse>
void run_reader(std::string_view data, const std::string& source, FileFormat format, Parse parse) {
  const std::string prefix = source + ": ";
  result_or_input_error(prefix, [&] {
    const RawGeometry raw = parse(data, source);
    result_or_input_error(prefix, [&] { check_part(make_part(raw, source, format, LoadOptions{})); });
    LoadOptions framed;
    framed.units = LengthUnit::m;
    framed.units_given = true;
    framed.up = UpAxis::neg_y;
    framed.rotate_deg = Vec3(30.0, -45.0, 10.0);
    framed.com_file = Vec3(0.5, -1.0, 2.0);
    result_or_input_error(prefix, [&] { check_part(make_part(raw, source, format, framed)); });
  });
}

}  // namespace fingerforge::fuzz
