// The finger shape and the grasp pose (issue 14): SPEC §2's frame and three contacts, SPEC §7's
// pose order, hand-derived.
#include "fingerforge/core/finger_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/grasp_pose.hpp"

namespace fingerforge {
namespace {

TEST(FingerShape, BuilderLaysOutSpecsThreeContacts) {
  FingerSettings job;
  job.tip_depth = 2.5;
  job.shape.base_height = 50.0;
  job.shape.mount = "flat";
  const FingerShape s = finger_shape(job, 11.0);
  EXPECT_EQ(s.d_f, 11.0);
  EXPECT_EQ(s.tip_depth, 2.5);
  EXPECT_EQ(s.mount, FingerMount::flat);
  EXPECT_DOUBLE_EQ(s.datum_height(), 48.0);  // 50 − 4/2
  ASSERT_EQ(s.finger_tips(1).size(), 1u);
  ASSERT_EQ(s.finger_tips(2).size(), 2u);
  EXPECT_EQ(s.finger_tips(1)[0].offset, 0.0);   // CP1 on the gripping axis
  EXPECT_EQ(s.finger_tips(2)[0].offset, 5.5);   // CP2 at +d_f/2
  EXPECT_EQ(s.finger_tips(2)[1].offset, -5.5);  // CP3 at −d_f/2
  for (const auto& row : s.tips) {
    for (const Tip& t : row) EXPECT_EQ(t.depth, 2.5);
  }
  // Finger 2's frame F has y_F = −y_g: CP2 at y_F = −5.5, CP3 at +5.5.
  EXPECT_EQ(s.tip_offsets_F(1), std::vector<double>{0.0});
  EXPECT_EQ(s.tip_offsets_F(2), (std::vector<double>{-5.5, 5.5}));
  job.shape.mount = "gecko";
  EXPECT_THROW((void)finger_shape(job, 11.0), InputError);
}

TEST(FingerShape, DefaultIsTheDefaultJobsLargestDesign) {
  const FingerShape a;
  const FingerShape b = finger_shape(FingerSettings{}, 33.0);
  EXPECT_EQ(a.tip_offsets_F(2), b.tip_offsets_F(2));
  EXPECT_EQ(a.max_d_f(), FingerShapeSettings{}.max_d_f());
  EXPECT_EQ(a.min_d_f(), FingerShapeSettings{}.min_d_f());
}

// SPEC §2: x_g = (cos θ, sin θ, 0), y_g = (−sin θ, cos θ, 0); a tip at u has the line
// (y_o + u)·y_g + z_c·z + s·x_g.
TEST(GraspPose, FrameAndTipLines) {
  const GraspPose quarter{M_PI / 2, 3.0};
  EXPECT_NEAR(quarter.x_g().x(), 0.0, 1e-15);
  EXPECT_NEAR(quarter.x_g().y(), 1.0, 1e-15);
  EXPECT_NEAR(quarter.y_g().x(), -1.0, 1e-15);
  EXPECT_NEAR(quarter.y_g().y(), 0.0, 1e-15);
  EXPECT_EQ(quarter.x_g().z(), 0.0);
  const FingerShape s = with_three_contacts(FingerShape{}, 10.0);
  EXPECT_EQ(quarter.lateral(s.finger_tips(2)[0]), 8.0);   // 3 + 5
  EXPECT_EQ(quarter.lateral(s.finger_tips(2)[1]), -2.0);  // 3 − 5
  // CP2 at s = 4 on the plane z_c = 7: 8·(−1, 0, 0) + (0, 0, 7) + 4·(0, 1, 0).
  const Vec3 p = quarter.point_at(quarter.lateral(s.finger_tips(2)[0]), 7.0, 4.0);
  EXPECT_NEAR(p.x(), -8.0, 1e-12);
  EXPECT_NEAR(p.y(), 4.0, 1e-12);
  EXPECT_EQ(p.z(), 7.0);
  // θ = 0: the gripper frame is O's.
  const GraspPose zero{0.0, -2.0};
  EXPECT_EQ(zero.x_g(), Vec3(1, 0, 0));
  EXPECT_EQ(zero.point_at(zero.lateral(Tip{0.0, 3.0}), 1.0, 5.0), Vec3(5.0, -2.0, 1.0));
}

// SPEC §7: ties go to smaller |y_o|, then smaller θ, then smaller signed y_o.
TEST(GraspPose, TieBreakOrder) {
  EXPECT_TRUE(precedes({3.0, 1.0}, {0.0, -2.0}));   // |1| < |−2| whatever θ
  EXPECT_FALSE(precedes({0.0, -2.0}, {3.0, 1.0}));
  EXPECT_TRUE(precedes({0.1, 2.0}, {0.2, -2.0}));   // same |y_o|: smaller θ
  EXPECT_FALSE(precedes({0.2, -2.0}, {0.1, 2.0}));
  EXPECT_TRUE(precedes({0.1, -2.0}, {0.1, 2.0}));   // same |y_o| and θ: smaller signed y_o
  EXPECT_FALSE(precedes({0.1, 2.0}, {0.1, -2.0}));
  EXPECT_FALSE(precedes({0.1, 2.0}, {0.1, 2.0}));   // a strict order
}

}  // namespace
}  // namespace fingerforge
