// Issue 13 defect 3: the finger plate must not pass through the part. SPEC §11.2's finger
// collision under `method: physical`, against hand-derived cases; `paper` keeps check 3.
#include <gtest/gtest.h>

#include <cmath>

#include "fingerforge/design/search.hpp"
#include "support/support.hpp"
#include "design/design_fixtures.hpp"

namespace fingerforge {
namespace {

TriangleMesh merged(std::vector<TriangleMesh> meshes) {
  TriangleMesh m;
  for (const TriangleMesh& x : meshes) {
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), x.vertices.begin(), x.vertices.end());
    for (Triangle t : x.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return m;
}

// A 20 × 10 × 20 mm body with two ears beside it: boxes at |y| ∈ [8, 14] that reach 10 mm
// further along +x than the body. Symmetric about y = 0, so the COM's y is 0.
TriangleMesh eared_part() {
  return merged({test::box_mesh(20, 10, 20, Vec3(-10, -5, 0)), test::box_mesh(30, 6, 20, Vec3(-10, 8, 0)),
                 test::box_mesh(30, 6, 20, Vec3(-10, -14, 0))});
}

PreparedPart prepared(const TriangleMesh& mesh, const Job& job) { return test::prepared_mesh("eared", mesh, job); }

Job one_pose_job(Method method, double theta) {
  Job job;
  job.method = method;
  job.finger.d_f = {5};
  job.grasp_space.theta = {theta, theta, 0.1};
  job.grasp_space.y_o = {0, 0, 1};
  return job;
}

// The whole outcome of the job's one pose (a search result keeps only the check of a rejected
// pose; its depths go to the store), and the search agrees on the check.
PoseOutcome only_outcome(const PreparedPart& p, const Job& job) {
  const PoseOutcome o = test::first_pose_outcome(p, job);
  const SearchResult r = run_search({p}, job);
  EXPECT_EQ(r.outcomes.check(0, 0, 0), o.check);
  return o;
}

// At θ = 0 finger 2 (+x) closes on the body's face between the ears. The paper's check looks
// only at the strip between its tips, which the ears are not in: feasible. Its plate, 44 mm
// long, reaches over the ears, which stand 10 mm proud of the face: h_2 = 10 mm > h_t = 3.
TEST(FingerCollision, Defect3_PlateThroughThePartIsRejectedUnderPhysicalOnly) {
  const TriangleMesh mesh = eared_part();
  {
    const Job job = one_pose_job(Method::paper, 0.0);
    const PoseOutcome o = only_outcome(prepared(mesh, job), job);
    EXPECT_EQ(o.check, Check::feasible);
    EXPECT_NEAR(o.h, 0.0, 1e-12);
    EXPECT_EQ(o.finger, 0);
  }
  {
    const Job job = one_pose_job(Method::physical, 0.0);
    const PoseOutcome o = only_outcome(prepared(mesh, job), job);
    EXPECT_EQ(o.check, Check::finger_collision);
    EXPECT_EQ(o.finger, 2);
    EXPECT_NEAR(o.h, 10.0, 1e-9);
  }
  // Turned by π the ears face finger 1, whose plate then collides (h_1 = 10 mm).
  {
    const Job job = one_pose_job(Method::physical, M_PI);
    const PoseOutcome o = only_outcome(prepared(mesh, job), job);
    EXPECT_EQ(o.check, Check::finger_collision);
    EXPECT_EQ(o.finger, 1);
    EXPECT_NEAR(o.h, 10.0, 1e-9);
  }
}

// A plate shorter than the gap between the ears clears them (base_length 14 mm: the plate
// reaches |y| ≤ 7 < 8), and so does a deeper tip (h_t 10 mm, with the slack of SPEC §4).
TEST(FingerCollision, ShortPlateOrDeepTipsClearTheEars) {
  const TriangleMesh mesh = eared_part();
  Job job = one_pose_job(Method::physical, 0.0);
  job.finger.shape.base_length = 14;
  PoseOutcome o = only_outcome(prepared(mesh, job), job);
  EXPECT_EQ(o.check, Check::feasible);
  EXPECT_NEAR(o.h, 0.0, 1e-9);
  job = one_pose_job(Method::physical, 0.0);
  job.finger.tip_depth = 10;
  o = only_outcome(prepared(mesh, job), job);
  EXPECT_EQ(o.check, Check::feasible);
  EXPECT_NEAR(o.h, 10.0, 1e-9);
}

// The plates reach from the tips' bottom edge (z_c − tip_height/2) up: ears that end below
// it are not in the region. The part is 20 mm tall, δ = 5 so z_c = 15 in the file, and the
// tips' bottom is at 13; ears 12 mm tall stay clear, ears 14 mm tall collide.
TEST(FingerCollision, EarsBelowTheTipsBottomEdgeAreClear) {
  for (const double ear : {12.0, 14.0}) {
    const TriangleMesh mesh = merged({test::box_mesh(20, 10, 20, Vec3(-10, -5, 0)),
                                      test::box_mesh(30, 6, ear, Vec3(-10, 8, 0)),
                                      test::box_mesh(30, 6, ear, Vec3(-10, -14, 0))});
    const Job job = one_pose_job(Method::physical, 0.0);
    const PoseOutcome o = only_outcome(prepared(mesh, job), job);
    EXPECT_EQ(o.check, ear < 13 ? Check::feasible : Check::finger_collision) << ear;
  }
}

// Under physical the stroke check is on by default with the Franka Hand's 0 … 80 mm: a
// 100 mm wide box cannot be gripped across its width; under paper it can.
TEST(FingerCollision, PhysicalChecksTheFrankaStrokeByDefault) {
  const TriangleMesh box = test::box_mesh(100, 30, 20);
  for (const Method m : {Method::paper, Method::physical}) {
    const Job job = one_pose_job(m, 0.0);
    const PoseOutcome o = only_outcome(prepared(box, job), job);
    EXPECT_EQ(o.check, m == Method::paper ? Check::feasible : Check::stroke) << method_name(m);
  }
  Job wide = one_pose_job(Method::physical, 0.0);
  wide.gripper.opening_max = 120;
  EXPECT_EQ(only_outcome(prepared(box, wide), wide).check, Check::feasible);
}

// The decisive reason (issue 13, usability): a part ruled out by the finger collision is
// named by that check, not by the contact check that rejects most of its poses.
TEST(FingerCollision, WhyInfeasibleNamesTheDecisiveCheck) {
  const TriangleMesh mesh = eared_part();
  Job job;
  job.finger.d_f = {5};
  job.grasp_space.theta = {0, 0, 0.1};
  // 17 offsets: at the 8 with |y_o| < 2.5 the tips are on the body and the ears collide;
  // at the 9 others a line misses the part (the gaps at 5 < |y| < 8).
  job.grasp_space.y_o = {-6.8, 1.2, 0.5};
  const SearchResult r = run_search({prepared(mesh, job)}, job);
  ASSERT_FALSE(r.chosen);
  const std::string& why = r.summaries.at(0).why_infeasible;
  EXPECT_NE(why.find("has no feasible grasp: finger_collision rejects all 8 poses that pass the checks before it "
                     "(of 17)"),
            std::string::npos)
      << why;
  EXPECT_GT(r.summaries[0].parts[0].rejected[static_cast<int>(Check::no_contact)],
            r.summaries[0].parts[0].rejected[static_cast<int>(Check::finger_collision)]);
}

}  // namespace
}  // namespace fingerforge
