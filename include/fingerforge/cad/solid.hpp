#pragma once
// What the cad module measures of every exact solid it builds (the demo parts, the fingers).
#include <cstddef>

#include "fingerforge/core/types.hpp"
#include "fingerforge/part/mesh.hpp"

namespace fingerforge {

struct SolidInfo {
  bool valid = false;          // BRepCheck_Analyzer found no defect
  std::size_t solids = 0;      // 1 for a demo part or a buildable finger
  std::size_t faces = 0;
  double volume_mm3 = 0.0;     // BRepGProp
  Vec3 com_mm = Vec3::Zero();  // BRepGProp, the solid's own frame
  Box3 bbox_mm;                // tight box of the exact geometry
};

}  // namespace fingerforge
