// The Q_r stream against SPEC §9's test vectors, bit for bit.
#include <gtest/gtest.h>

#include "fingerforge/core/random_stream.hpp"

namespace fingerforge {
namespace {

TEST(RandomStream, FnvOfHousing) { EXPECT_EQ(fnv1a64("housing"), 0x56785ce109cf091cull); }

struct Vector {
  const char* part;
  double theta, y_o;
  double draws[3][2];
};

const Vector kVectors[] = {
    {"housing", 0.5, -3,
     {{7.299354366420356e-03, -6.792702976331747e-01},
      {2.459381394012430e-02, 8.431914410841985e-01},
      {5.224574424520972e-02, 2.947125750275212e-03}}},
    {"cover", 6.2, 10,
     {{-5.986248316097698e-03, 1.133664745000964e+00},
      {1.568422654758848e-02, 8.446459243096573e-02},
      {-1.128851125919229e-01, 5.192089958802151e-01}}},
};

TEST(RandomStream, SpecTestVectors) {
  for (const Vector& v : kVectors) {
    const std::uint64_t key = pose_key(1, fnv1a64(v.part), v.theta, v.y_o);
    for (int j = 0; j < 3; ++j) {
      const PoseDraw d = pose_draw(key, j, 0.05, 0.5);
      // SPEC prints 16 significant digits: agreement to the last printed digit.
      EXPECT_NEAR(d.d_theta, v.draws[j][0], 1e-15 * std::abs(v.draws[j][0]) + 1e-18) << v.part << " j=" << j;
      EXPECT_NEAR(d.d_y, v.draws[j][1], 1e-15 * std::abs(v.draws[j][1]) + 1e-18) << v.part << " j=" << j;
    }
  }
}

TEST(RandomStream, KeyDependsOnEveryInput) {
  const std::uint64_t k = pose_key(0, fnv1a64("a"), 0.1, 1.0);
  EXPECT_NE(k, pose_key(1, fnv1a64("a"), 0.1, 1.0));
  EXPECT_NE(k, pose_key(0, fnv1a64("b"), 0.1, 1.0));
  EXPECT_NE(k, pose_key(0, fnv1a64("a"), 0.2, 1.0));
  EXPECT_NE(k, pose_key(0, fnv1a64("a"), 0.1, -1.0));
  // Quantised to 1e-6: a θ computed as 0.1·3 or 0.3 keys the same pose.
  EXPECT_EQ(pose_key(0, 7, 0.1 * 3, 2.0), pose_key(0, 7, 0.3, 2.0));
}

TEST(RandomStream, DrawsAreStandardNormalOnAverage) {
  const std::uint64_t key = pose_key(0, fnv1a64("x"), 0, 0);
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int j = 0; j < n; ++j) {
    const PoseDraw d = pose_draw(key, j, 1.0, 1.0);
    sum += d.d_theta + d.d_y;
    sum2 += d.d_theta * d.d_theta + d.d_y * d.d_y;
  }
  EXPECT_NEAR(sum / (2 * n), 0.0, 0.03);
  EXPECT_NEAR(sum2 / (2 * n), 1.0, 0.03);
}

}  // namespace
}  // namespace fingerforge
