#include "part_json.hpp"

namespace fingerforge::cli {

static nlohmann::json vec(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json part_to_json(const Part& p, double density) {
  nlohmann::json j;
  j["file"] = p.source.string();
  j["format"] = format_name(p.format);
  j["units"] = unit_name(p.units);
  if (p.scale != 1.0) j["scale"] = p.scale;  // only when given: unscaled output as before
  j["bodies"] = p.bodies;
  j["point_cloud"] = p.is_point_cloud;
  const Vec3 e = p.bbox_O.extents();
  j["bbox"] = {{"min", vec(p.bbox_O.min)}, {"max", vec(p.bbox_O.max)}, {"extents", vec(e)}};
  j["z_top"] = p.z_top;
  j["com"] = vec(p.com_file_mm);
  j["com_given"] = p.com_given;
  if (p.is_point_cloud) {
    j["points"] = p.cloud_O.points.size();
  } else {
    j["volume"] = p.mass.volume;
    j["triangles"] = p.mesh_O.triangles.size();
    j["vertices"] = p.mesh_O.vertices.size();
    const auto& v = p.validation;
    j["validation"] = {{"input_triangles", v.input_triangles}, {"input_vertices", v.input_vertices},
                       {"merged_vertices", v.merged_vertices}, {"degenerate_faces", v.degenerate_faces},
                       {"duplicate_faces", v.duplicate_faces}, {"boundary_edges", v.boundary_edges},
                       {"nonmanifold_edges", v.nonmanifold_edges}, {"inconsistent_edges", v.inconsistent_edges},
                       {"unbalanced_edges", v.unbalanced_edges}, {"shells", v.shells},
                       {"inverted_fixed", v.inverted_fixed}, {"weld_tolerance_mm", v.weld_tolerance_mm}};
    const Mat3& I = p.mass.inertia_per_density;
    nlohmann::json rows = nlohmann::json::array();
    const double scale = density > 0 ? density / 1000.0 : 1.0;
    for (int r = 0; r < 3; ++r) rows.push_back({I(r, 0) * scale, I(r, 1) * scale, I(r, 2) * scale});
    if (density > 0) {
      j["density_g_per_cm3"] = density;
      j["mass_g"] = p.mass.volume * density / 1000.0;
      j["inertia_g_mm2"] = rows;
    } else {
      j["inertia_per_density_mm5"] = rows;
    }
  }
  nlohmann::json w = nlohmann::json::array();
  for (const Warning& x : p.warnings) w.push_back({{"code", x.code}, {"message", x.message}});
  j["warnings"] = w;
  return j;
}

}  // namespace fingerforge::cli
