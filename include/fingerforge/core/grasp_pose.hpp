#pragma once
// A top grasp g = (θ, y_o) and its gripper frame (SPEC §2, Fig. 3): x_g = (cos θ, sin θ, 0),
// y_g = (−sin θ, cos θ, 0), z_g = z; the gripping axis is y_o·y_g + z_c·z + s·x_g. A tip at
// lateral offset u has the line L_u(s) = (y_o + u)·y_g + z_c·z + s·x_g (SPEC §3).
#include <cmath>

#include "fingerforge/core/finger_shape.hpp"
#include "fingerforge/core/types.hpp"

namespace fingerforge {

struct GraspPose {
  double theta = 0.0;  // rad
  double y_o = 0.0;    // mm

  [[nodiscard]] Vec3 x_g() const { return Vec3(std::cos(theta), std::sin(theta), 0.0); }
  [[nodiscard]] Vec3 y_g() const { return Vec3(-std::sin(theta), std::cos(theta), 0.0); }
  // The lateral offset of a tip's line from O's origin along y_g: y_o + u.
  [[nodiscard]] double lateral(const Tip& tip) const { return y_o + tip.offset; }
  // The point at s along x_g on the line of a tip at lateral offset `lateral` (see lateral()),
  // in the contact plane z_c (frame O, mm).
  [[nodiscard]] Vec3 point_at(double lateral, double z_c, double s) const {
    return lateral * y_g() + Vec3(0, 0, z_c) + s * x_g();
  }
};

// SPEC §7's order of two poses whose measures tie: smaller |y_o|, then smaller θ, then smaller
// signed y_o. True when `a` goes first. (The ranking by Q_net, Q_fc or ε comes before it.)
[[nodiscard]] inline bool precedes(const GraspPose& a, const GraspPose& b) {
  if (std::abs(a.y_o) != std::abs(b.y_o)) return std::abs(a.y_o) < std::abs(b.y_o);
  if (a.theta != b.theta) return a.theta < b.theta;
  return a.y_o < b.y_o;
}

}  // namespace fingerforge
