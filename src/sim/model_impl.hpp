#pragma once
// The MuJoCo side of SimModel, shared by model.cpp and trial.cpp.
#include <mujoco/mujoco.h>

#include <array>
#include <memory>

#include "fingerforge/sim/model.hpp"

namespace fingerforge::sim {

struct SimModel::Impl {
  std::unique_ptr<mjModel, void (*)(mjModel*)> m{nullptr, mj_deleteModel};
  int part_body = -1, hand_body = -1, target_mocap = -1;
  int part_qpos = -1, hand_qpos = -1;
  std::array<int, 2> finger_qpos{}, finger_dof{}, finger_actuator{}, plate_geom{}, finger_body{};
};

}  // namespace fingerforge::sim
