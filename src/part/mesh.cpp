#include "fingerforge/part/mesh.hpp"

namespace fingerforge {

Box3 bounding_box(const std::vector<Vec3>& points) {
  Box3 b;
  if (points.empty()) return b;
  b.min = b.max = points.front();
  for (const Vec3& p : points) {
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
  }
  return b;
}

}  // namespace fingerforge
