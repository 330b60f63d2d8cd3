// The part's convex pieces (issue 8 item 2): loops, partition, slabs, and a concave part whose
// contact MuJoCo puts in the wrong place with the hull alone and in the right one with the pieces.
#include "fingerforge/sim/decomposition.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fingerforge/contact/section.hpp"
#include "fingerforge/core/error.hpp"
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

// A 40 × 30 × 20 box whose walls lean in by 1e-3 mm per mm and carry a vertex row every
// 0.27 mm, as a scanned part's: every cut between two rows is a different section, so without
// the tips' slab the band [12, 20] is cut at nearly every row. With it, [12, 18] is one slab
// (no boundary inside), and its pieces are the section at 15 mm exactly (area (40 − 0.03)·
// (30 − 0.03) = 1199.1009 mm², not the section at the slab's middle, 15.0 mm too here, so the
// section height is moved to 13).
TEST(SimDecomposition, TipsSlabIsOneSlabOfTheContactPlanesSectionWhateverTheVertexRows) {
  const TriangleMesh m = test::layered_box_mesh(40, 30, test::scan_like_levels(20), 1e-3);
  const Decomposition rows = decompose_band(m, 12.0, 20.0);
  EXPECT_GE(rows.slab_bounds.size(), 20u) << "slabs at the rows, 0.27 mm apart";
  const Decomposition d = decompose_band(m, 12.0, 20.0, {}, ContactSlab{12.0, 18.0, 13.0});
  ASSERT_GE(d.slab_bounds.size(), 3u);
  EXPECT_DOUBLE_EQ(d.slab_bounds[0], 12.0);
  EXPECT_DOUBLE_EQ(d.slab_bounds[1], 18.0);
  for (std::size_t i = 2; i < d.slab_bounds.size(); ++i) {
    EXPECT_GT(d.slab_bounds[i], 18.0 + DecompositionSettings{}.min_slab) << i;
  }
  double area = 0;
  for (const ConvexPrism& p : d.prisms) {
    if (p.z0 == 12.0) {
      EXPECT_DOUBLE_EQ(p.z1, 18.0);
      area += signed_area(p.polygon);
    }
  }
  const double in = 13.0 * 1e-3;
  EXPECT_NEAR(area, (40 - 2 * in) * (30 - 2 * in), 1e-6);
  // A slab outside the band, or its section outside the slab, is refused by name.
  EXPECT_THROW((void)decompose_band(m, 12.0, 20.0, {}, ContactSlab{11.0, 18.0, 13.0}), InputError);
  EXPECT_THROW((void)decompose_band(m, 12.0, 20.0, {}, ContactSlab{12.0, 18.0, 19.0}), InputError);
}

// make_sim_part's tips' slab: from band_margin below the tips' bottom to band_margin above
// their top, the section at z_c; CollisionSettings::tip_slab false restores the rows.
TEST(SimDecomposition, SimPartsTipsSlabSpansTheTipsAndTheMargins) {
  const FingerShape f = with_three_contacts(FingerShape{}, 15.0);
  const TriangleMesh m = test::layered_box_mesh(40, 30, test::scan_like_levels(20), 1e-3);
  const SimPart part = test::sim_part_of("rows", m, 100, 0.6, 10.0, f);
  const double bottom = part.z_c - f.tip_height / 2 - 1.0, top = part.z_c + f.tip_height / 2 + 1.0;
  ASSERT_GE(part.collision.slab_bounds.size(), 3u);
  EXPECT_NEAR(part.collision.slab_bounds[0], bottom, 1e-9);
  EXPECT_NEAR(part.collision.slab_bounds[1], top, 1e-9);
  CollisionSettings rows;
  rows.tip_slab = false;
  const SimPart old = test::sim_part_of("rows", m, 100, 0.6, 10.0, f, rows);
  int inside = 0;
  for (double b : old.collision.slab_bounds) inside += b > bottom + 1e-9 && b < top - 1e-9;
  EXPECT_GE(inside, 10) << "without the tips' slab the rows cut the tips' heights";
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
