#pragma once
// The finger-collision check of SPEC §11.2: how far the part stands out towards a finger
// inside the region that finger's plate sweeps while it closes.
//
// A finger's region R is every point whose lateral offset l = p·y_g lies in a band
// [l_lo, l_hi] and whose height lies in [z_lo, z_hi], at any distance along x_g. The sup of
// s = p·x_g (or of −s) over the part in R is exact: each triangle of the mesh is clipped to
// the height band once (the planes are horizontal, so that does not depend on θ), and per
// query the clipped polygon is clipped to the lateral band; a linear function's extreme
// over a convex polygon is at one of its vertices. The lateral planes are vertical, so the
// lateral clip acts on the polygons' (x, y) alone. For a point cloud the points of the
// height band stand for the part.
#include <cstdint>
#include <vector>

#include "fingerforge/core/types.hpp"
#include "fingerforge/part/mesh.hpp"

namespace fingerforge {

// The part's extent along x_g inside a lateral band; `any` is false when no point of the
// part lies in the region.
struct SweepExtent {
  bool any = false;
  double min_s = 0.0;  // mm, the part's farthest point towards finger 1 (−x_g)
  double max_s = 0.0;  // mm, the part's farthest point towards finger 2 (+x_g)
};

// The part clipped to the height band [z_lo, z_hi], built once per part. Immutable.
class SweepIndex {
 public:
  SweepIndex() = default;
  SweepIndex(const TriangleMesh& mesh_O, double z_lo, double z_hi);
  SweepIndex(const PointCloud& cloud_O, double z_lo, double z_hi);

  [[nodiscard]] bool empty() const { return polygons_.empty(); }
  [[nodiscard]] std::size_t polygons() const { return polygons_.size(); }

 private:
  friend class OrientedSweep;
  friend SweepExtent sweep_extent_reference(const SweepIndex&, double, double, double);
  friend SweepExtent sweep_extent(const SweepIndex&, double, double, double);
  struct Polygon {
    std::uint32_t first = 0, count = 0;  // into xy_: 1 vertex for a cloud point, 3 … 5 for a clipped triangle
    Vec2 centre = Vec2::Zero();          // of the vertices' box, and its half-diagonal:
    double radius = 0.0;                 // bounds every vertex's lateral offset about the centre's
  };
  // A bounding-volume hierarchy over the polygons for sweep_extent's single queries: each node's
  // circle (centre and radius of its box) holds every vertex below it, so that a node whose
  // lateral range misses the band, or whose range along x_g cannot beat the extremes found so
  // far, is skipped whole (branch and bound; the extremes are a min and a max, so the result
  // is bitwise that of clipping every polygon).
  struct Node {
    Vec2 centre = Vec2::Zero();
    double radius = 0.0;
    std::uint32_t first = 0;  // leaf: first index into order_; inner: left child (right = left + 1)
    std::uint32_t count = 0;  // leaf: number of polygons; inner: 0
  };
  void build_tree();
  std::vector<Vec2> xy_;  // (x, y) in O, mm
  std::vector<Polygon> polygons_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;  // polygon indices, leaves contiguous
};

// The index seen along one θ (x_g = (cos θ, sin θ, 0), y_g = (−sin θ, cos θ, 0)): build once
// per θ, then query every lateral band of that θ.
class OrientedSweep {
 public:
  OrientedSweep(const SweepIndex& index, double theta);
  // The extent over the region with lateral offset in the closed band [l_lo, l_hi].
  [[nodiscard]] SweepExtent extent(double l_lo, double l_hi) const;

 private:
  const SweepIndex* index_;
  double c_, s_;
  std::vector<double> l_, x_;  // per vertex: lateral offset and position along x_g
};

// One query at an arbitrary θ (a perturbed pose of Q_r, SPEC §11.4): bitwise
// OrientedSweep(index, theta).extent(l_lo, l_hi), turning only the polygons the band may meet.
[[nodiscard]] SweepExtent sweep_extent(const SweepIndex& index, double theta, double l_lo, double l_hi);

// The same extent by clipping every polygon with no precomputed rotation or bound: the
// slow reference for tests.
[[nodiscard]] SweepExtent sweep_extent_reference(const SweepIndex& index, double theta, double l_lo, double l_hi);

}  // namespace fingerforge
