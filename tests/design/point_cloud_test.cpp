// Point-cloud parts (SPEC §3): contacts within r_pc of the tip line, and the same answers
// as the mesh of the same box where the geometry makes them the same.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fingerforge/contact/point_band.hpp"
#include "fingerforge/design/search.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

// The bitwise agreement of the sorted and the scanned band queries is the contact module's
// typed suite (tests/contact/oriented_query_test.cpp).

TEST(PointCloud, BoxCloudGraspsLikeTheBoxMesh) {
  Job job;
  job.method = Method::paper;  // SPEC §§1–9
  job.finger.d_f = {22};
  job.grasp_space.depth = 2;
  PartSpec spec;
  spec.name = "box";
  spec.file = "box.ply";
  spec.mass_g = 50;
  spec.load.com_file = Vec3(0, 0, 0);
  RawGeometry cloud;
  cloud.is_point_cloud = true;
  cloud.cloud = test::box_walls(60, 40, 20, 0.25);
  const PreparedPart pc = prepare_part(spec, make_part(cloud, spec.file, FileFormat::ply, spec.load), job);
  RawGeometry mesh;
  mesh.mesh = test::extrude_polygon(test::rectangle_polygon(60, 40), -10, 10);
  PartSpec ms = spec;
  ms.file = "box.stl";
  ms.load.com_file.reset();
  const PreparedPart pm = prepare_part(ms, make_part(mesh, ms.file, FileFormat::stl, ms.load), job);
  const SearchResult rc = run_search({pc}, job);
  const SearchResult rm = run_search({pm}, job);
  // At θ = 0 both tips are on the +x wall when |y_o| + 11 ≤ 20: 19 poses, for both.
  std::size_t cloud_at_zero = 0, mesh_at_zero = 0;
  for (std::size_t yi = 0; yi < rc.grid.y_o.size(); ++yi) {
    cloud_at_zero += rc.outcomes.at(0, 0, yi).feasible() ? 1 : 0;
    mesh_at_zero += rm.outcomes.at(0, 0, yi).feasible() ? 1 : 0;
  }
  EXPECT_EQ(mesh_at_zero, 19u);
  EXPECT_EQ(cloud_at_zero, 19u);
  // The same contacts (the walls are sampled on the lines' planes) and measures.
  const PoseOutcome& a = rc.outcomes.at(0, 0, 10);  // θ = 0, y_o = 0
  const PoseOutcome& b = rm.outcomes.at(0, 0, 10);
  ASSERT_TRUE(a.feasible());
  ASSERT_TRUE(b.feasible());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.s[i], b.s[i], 1e-9);
  EXPECT_NEAR(a.m.q_fc, b.m.q_fc, 1e-9);
  EXPECT_NEAR(a.m.q_com, b.m.q_com, 1e-9);
  const auto c = pose_contacts(pc, GraspPose{0.0, 0.0}, with_three_contacts(FingerShape{}, 22), a);
  EXPECT_EQ(c[0].n_O, Vec3(1, 0, 0));
  EXPECT_EQ(c[1].n_O, Vec3(-1, 0, 0));
}

}  // namespace
}  // namespace fingerforge
