// The part's convex pieces (issue 8 item 2): loops, partition, slabs, and a concave part whose
// contact MuJoCo puts in the wrong place with the hull alone and in the right one with the pieces.
#include "fingerforge/sim/decomposition.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fingerforge/contact/section.hpp"
#include "fingerforge/sim/trial.hpp"
#include "sim/sim_fixtures.hpp"

namespace fingerforge::sim {
namespace {

using test::box_mesh;
using test::extrude_polygon;

bool is_convex_ccw(const Polygon2& p) {
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const Vec2 a = p[(i + 1) % n] - p[i], b = p[(i + 2) % n] - p[(i + 1) % n];
    if (a.x() * b.y() - a.y() * b.x() < -1e-12) return false;
  }
  return signed_area(p) > 0;
}

TEST(SimDecomposition, BoxSectionIsOneCounterClockwiseLoop) {
  const Section s = cross_section(box_mesh(40, 30, 20), 7.5);
  const SectionLoops loops = section_loops(s);
  ASSERT_EQ(loops.outer.size(), 1u);
  EXPECT_TRUE(loops.holes.empty());
  EXPECT_EQ(loops.open_chains, 0u);
  EXPECT_NEAR(signed_area(loops.outer[0]), 1200.0, 1e-9);
  const auto pieces = convex_partition(loops.outer[0]);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].size(), 4u);  // collinear crossings of the face diagonals dropped
}

TEST(SimDecomposition, LShapeSplitsIntoConvexPiecesOfTheSameArea) {
  const Polygon2 l{{0, 0}, {30, 0}, {30, 10}, {10, 10}, {10, 30}, {0, 30}};
  const auto pieces = convex_partition(l);
  ASSERT_GE(pieces.size(), 2u);
  double area = 0;
  for (const Polygon2& p : pieces) {
    EXPECT_TRUE(is_convex_ccw(p));
    area += signed_area(p);
  }
  EXPECT_NEAR(area, 500.0, 1e-9);
}

TEST(SimDecomposition, HolesAreFoundAndFilled) {
  // A 40 × 40 plate with a 10 × 10 hole through it: the section has one outer loop and one
  // hole; the pieces cover the outer loop (a finger closing from outside never reaches the hole).
  TriangleMesh outer = box_mesh(40, 40, 10);
  TriangleMesh hole = test::inverted(box_mesh(10, 10, 12, Vec3(15, 15, -1)));
  // Two shells: the outer box and an inverted inner box (the hole's walls face inwards).
  const std::uint32_t off = static_cast<std::uint32_t>(outer.vertices.size());
  for (const Vec3& v : hole.vertices) outer.vertices.push_back(v);
  for (Triangle t : hole.triangles) outer.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  const SectionLoops loops = section_loops(cross_section(outer, 5.0));
  ASSERT_EQ(loops.outer.size(), 1u);
  ASSERT_EQ(loops.holes.size(), 1u);
  EXPECT_NEAR(signed_area(loops.holes[0]), -100.0, 1e-9);
  const Decomposition d = decompose_band(outer, 2.0, 10.0);
  double area = 0;
  for (const ConvexPrism& p : d.prisms) area += signed_area(p.polygon);
  EXPECT_NEAR(area, 1600.0, 1e-9);
}

TEST(SimDecomposition, SlabsFollowTheMeshLevelsAndMergeEqualSections) {
  // A 40 × 30 block 10 mm tall with a 20 × 10 boss 4 mm tall on top: two slabs over [6, 14].
  TriangleMesh m = box_mesh(40, 30, 10);
  const TriangleMesh boss = box_mesh(20, 10, 4, Vec3(10, 10, 10));
  const std::uint32_t off = static_cast<std::uint32_t>(m.vertices.size());
  for (const Vec3& v : boss.vertices) m.vertices.push_back(v);
  for (Triangle t : boss.triangles) m.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  const Decomposition d = decompose_band(m, 6.0, 14.0);
  ASSERT_EQ(d.slab_bounds.size(), 3u);
  EXPECT_DOUBLE_EQ(d.slab_bounds[0], 6.0);
  EXPECT_DOUBLE_EQ(d.slab_bounds[1], 10.0);
  EXPECT_DOUBLE_EQ(d.slab_bounds[2], 14.0);
  ASSERT_EQ(d.prisms.size(), 2u);
  EXPECT_NEAR(signed_area(d.prisms[0].polygon), 1200.0, 1e-9);
  EXPECT_NEAR(signed_area(d.prisms[1].polygon), 200.0, 1e-9);
}

TEST(SimDecomposition, SupportPointsKeepTheBoxCorners) {
  const TriangleMesh m = box_mesh(40, 30, 20);
  const std::vector<Vec3> pts = support_points(m.vertices, 64);
  EXPECT_EQ(pts.size(), 8u);
}

// A 40 × 30 × 20 block whose +x face is a shallow V, 4 mm deep at y = 15: finger 2's tips,
// at y = 15 ± 7.5, touch the V's two faces at x = 38, 2 mm inside the block's hull (x = 40).
// The prongs stand 2 mm proud of the tips, less than h_t = 3 mm, so the base plate stays clear.
TEST(SimDecomposition, ConcaveSideIsTouchedWhereThePartIsNotWhereItsHullIs) {
  const Polygon2 outline{{0, 0}, {40, 0}, {36, 15}, {40, 30}, {0, 30}};
  const FingerShape f = with_three_contacts(FingerShape{}, 15.0);
  const SimPart part = test::sim_part_of("vee", extrude_polygon(outline, 0, 20), 100, 0.6, 15.0, f);
  ASSERT_GE(part.collision.prisms.size(), 2u);
  for (const ConvexPrism& p : part.collision.prisms) EXPECT_TRUE(is_convex_ccw(p.polygon));

  // The same part with its hull (the 40 × 30 block) as its only piece: what MuJoCo 2.2 would
  // collide the mesh as. In O, the block is shifted by the COM.
  const Vec3 com = mass_properties(extrude_polygon(outline, 0, 20)).com;
  SimPart hull_only = part;
  Polygon2 block{{0, 0}, {40, 0}, {40, 30}, {0, 30}};
  for (Vec2& v : block) v -= com.head<2>();
  hull_only.collision.prisms = {{block, part.collision.z_lo, part.collision.z_hi}};

  TrialSettings ts;
  ts.cycles = 1;
  ts.load = 0;
  const GraspPose pose{0.0, 0.0};
  PhysicsSettings grip_20;  // the figures below are at 20 N per finger
  grip_20.grip_force = 20.0;
  const Jaw jaw = jaw_of(SimModel(part, f, grip_20), pose, ts.clearance);
  ASSERT_TRUE(jaw.contacts);
  EXPECT_NEAR(jaw.s2, jaw.s3, 1e-9);
  const double hull_face = 40.0 - com.x();  // x = 40 in O
  EXPECT_NEAR(hull_face - jaw.s2, 2.0, 1e-6);

  const TrialResult pieces = run_trial(SimModel(part, f, grip_20), pose, Vec3::Zero(), ts);
  const TrialResult hull = run_trial(SimModel(hull_only, f, grip_20), pose, Vec3::Zero(), ts);
  std::printf("finger 2 apex: pieces %.4f, hull %.4f, contact s2 %.4f, hull face %.4f (mm)\n", pieces.apex_s[1],
              hull.apex_s[1], jaw.s2, hull_face);
  EXPECT_NEAR(pieces.apex_s[1], jaw.s2, 0.15);        // on the V, within MuJoCo's contact softness
  EXPECT_NEAR(pieces.apex_s[0], jaw.s1, 0.15);        // finger 1 on the flat back face
  EXPECT_NEAR(hull.apex_s[1], hull_face, 0.15);       // the hull stops the tips 2 mm early
  EXPECT_GT(hull.apex_s[1] - jaw.s2, 1.8);
  EXPECT_TRUE(pieces.success) << pieces.failed_phase;
}

}  // namespace
}  // namespace fingerforge::sim
