#pragma once
// Numeric types used across fingerforge: double precision, fixed-size Eigen, aliased once.
// Units everywhere: length mm, mass g, force N, torque N·mm, angle rad (SPEC §1).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products, rotations

namespace fingerforge {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Wrench = Eigen::Matrix<double, 6, 1>;
using GraspMatrix = Eigen::Matrix<double, 6, 9>;  // SPEC §5

// A point contact in the object frame O: position p_O (mm) and inward unit normal n_O.
struct Contact {
  Vec3 p_O = Vec3::Zero();
  Vec3 n_O = Vec3::Zero();
};

}  // namespace fingerforge
