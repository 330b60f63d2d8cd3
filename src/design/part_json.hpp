#pragma once
// What design writes of a part in two places: result.json's "parts" and the store's part
// record (issue 14: one list of the part's numbers).
#include <nlohmann/json.hpp>

#include "fingerforge/core/types.hpp"
#include "fingerforge/design/search.hpp"

namespace fingerforge::design_detail {

inline nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

// name, file, mass, friction, volume, com (file frame), z_top, z_c, bbox (frame O) and v_std.
inline nlohmann::json part_numbers_json(const PreparedPart& p) {
  const Part& part = p.part;
  const auto& sg = p.model->standard_grasp();
  return {{"name", p.spec.name},
          {"file", p.spec.file.string()},
          {"mass", p.spec.mass_g},
          {"friction", p.spec.friction},
          {"volume", part.mass.volume},
          {"com", vec_json(part.com_file_mm)},
          {"z_top", part.z_top},
          {"z_c", p.z_c},
          {"bbox",
           {{"min", vec_json(part.bbox_O.min)}, {"max", vec_json(part.bbox_O.max)}, {"extents", vec_json(part.bbox_O.extents())}}},
          {"v_std", sg ? nlohmann::json(sg->v_std) : nlohmann::json(nullptr)}};
}

}  // namespace fingerforge::design_detail
