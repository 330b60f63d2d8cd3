#pragma once
// Mass properties of a closed, consistently wound triangle mesh for uniform density, by
// the divergence theorem (SPEC §1: a volume integral, not the vertex mean).
#include "fingerforge/core/types.hpp"
#include "fingerforge/part/mesh.hpp"

namespace fingerforge {

struct MassProperties {
  double volume = 0.0;               // mm³ (signed: negative when the mesh is inverted)
  Vec3 com = Vec3::Zero();           // centre of the volume, in the mesh's frame (mm)
  Mat3 inertia_per_density = Mat3::Zero();  // about the COM, mesh axes: mm⁵ (× density g/mm³ → g·mm²)
};

// Exact for any closed oriented mesh (every edge used as often in each direction). The
// integrals are taken about the box centre so that parts far from the origin keep their
// precision. A volume within round-off of zero (|6V| ≤ 1e-12 × the sum of the tetrahedra's
// |6V|: the faces cancel) is 0, with the box centre as com and zero inertia.
[[nodiscard]] MassProperties mass_properties(const TriangleMesh& mesh);

}  // namespace fingerforge
