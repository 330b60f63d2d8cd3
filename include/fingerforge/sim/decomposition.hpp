#pragma once
// The part's collision geometry for the simulator (issue 8 item 2, docs/validation.md).
// MuJoCo 2.2 collides a mesh through its convex hull, which would fill every concave side
// contour a grasp depends on. So over the band of heights the fingers can touch, the part
// is cut into horizontal slabs, each slab's cross-section is split into convex polygons
// (CGAL's approx_convex_partition_2 on each outer loop, holes filled: a finger closing from
// outside never reaches an enclosed hole), and each polygon is extruded over its slab into
// a convex prism. Below the band the part's convex hull serves (only the table touches it).
//
// Frame O (SPEC §1), mm.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/core/types.hpp"
#include "fingerforge/part/mesh.hpp"

namespace fingerforge {
struct Section;
}

namespace fingerforge::sim {

using Polygon2 = std::vector<Vec2>;  // (x, y) in O, mm; closed implicitly (last → first)

// The closed loops of a cross-section, chained from its segments (which share their end
// points bitwise, docs/design.md). Outer loops run counter-clockwise (the part on the
// left), holes clockwise. A chain that does not close (a defect of the mesh) is counted
// and left out.
struct SectionLoops {
  std::vector<Polygon2> outer;
  std::vector<Polygon2> holes;
  std::size_t open_chains = 0;
};
[[nodiscard]] SectionLoops section_loops(const Section& section);

// Signed area (mm²): positive for counter-clockwise.
[[nodiscard]] double signed_area(const Polygon2& polygon);

// Convex pieces of a simple counter-clockwise polygon, by CGAL's approx_convex_partition_2
// (Hertel–Mehlhorn: at most four times the fewest pieces). Duplicate and collinear (within
// 1e-7 mm) vertices are dropped first, and reflex vertices less than `dent_tolerance` deep
// are filled (repeatedly; the polygon grows by at most that much): a tessellated wall cut
// between its vertex rows zigzags by up to the chordal deflection, and every dent would
// cost a piece. A polygon that is not simple gives its convex hull as one piece and sets
// `*fell_back` (when given).
[[nodiscard]] std::vector<Polygon2> convex_partition(const Polygon2& ccw_polygon, double dent_tolerance = 0.0,
                                                     bool* fell_back = nullptr);

// Documented settings (docs/validation.md "Collision geometry").
struct DecompositionSettings {
  double max_slab = 2.0;   // mm: no slab thicker (sloped walls become steps this tall at most)
  double min_slab = 0.25;  // mm: mesh vertex levels closer than this share a slab
  int max_slabs = 48;      // per part, after merging equal neighbours
  double dent_tolerance = 0.01;  // mm: reflex vertices shallower than this are filled
  // InputError "<field>.<key>: …" naming the value.
  void validate(const std::string& field) const;
};

struct ConvexPrism {
  Polygon2 polygon;      // convex, counter-clockwise
  double z0 = 0.0;       // mm, O
  double z1 = 0.0;
};

struct Decomposition {
  double z_lo = 0.0, z_hi = 0.0;        // the band, mm in O
  std::vector<double> slab_bounds;      // ascending, from z_lo to z_hi (after merging equal slabs)
  std::vector<ConvexPrism> prisms;      // the band's pieces
  std::size_t fallback_hulls = 0;       // loops that were not simple and became their hull
  std::size_t open_chains = 0;          // section chains that did not close
  std::size_t dropped_slivers = 0;      // pieces too thin for MuJoCo's mesh compiler
};

// One slab over the heights [z0, z1] that takes the section at z_section, whatever the mesh's
// vertex levels between: the tips' slab (make_sim_part), so that the tips meet the contact
// plane's section (SPEC §3's contacts) as one set of prisms, with no slab boundary within the
// band margin of a tip's flat end.
struct ContactSlab {
  double z0 = 0.0, z1 = 0.0;  // mm, O; z0 < z1, inside the band
  double z_section = 0.0;     // mm, O; in [z0, z1]
};

// Slab boundaries: z_lo, z_hi and every mesh vertex level between them (levels closer than
// min_slab merged), slabs thicker than max_slab split evenly. Each slab takes the section
// at its middle height; neighbouring slabs with the same convex pieces are merged.
// With `contact`: its bounds are slab boundaries, no vertex level inside it (or within
// min_slab of it) is, and its one slab, never split, takes the section at its z_section.
// InputError when the band is empty or yields more than max_slabs slabs, or `contact` is not
// inside the band.
[[nodiscard]] Decomposition decompose_band(const TriangleMesh& mesh_O, double z_lo, double z_hi,
                                           const DecompositionSettings& settings = {},
                                           const std::optional<ContactSlab>& contact = std::nullopt);

// The part's hull for the table, thinned: the vertex farthest along each of `directions`
// directions (a Fibonacci sphere, plus ±x, ±y, ±z), in first-found order. Their hull lies
// inside the part's hull and within about R·(1 − cos(2/√directions)) of it (R: the part's
// radius), and MuJoCo's plane–mesh test visits every vertex of a mesh at every step.
[[nodiscard]] std::vector<Vec3> support_points(const std::vector<Vec3>& points, int directions = 256);

}  // namespace fingerforge::sim
