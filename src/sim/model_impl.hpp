#pragma once
// The MuJoCo side of SimModel, shared by model.cpp and trial.cpp.
#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <vector>

#include "fingerforge/core/types.hpp"
#include "fingerforge/sim/model.hpp"

namespace fingerforge::sim {

// A box, axis-aligned in its body's frame (m): centre and half-extents.
struct BodyBox {
  Vec3 centre = Vec3::Zero();
  Vec3 half = Vec3::Zero();
};

// What the trials' pair pruning needs of a model (docs/validation.md "Pair pruning"). MuJoCo 2.2
// has no midphase: every finger geom is tested against every band piece whose bounding sphere
// it reaches, and a mesh pair costs a libccd MPR run even when nothing touches. Each trial
// lists, on its own copy of the model, only the pairs whose boxes are within `reach` of each
// other, and re-decides once a finger may have moved `reach` relative to the part.
struct PairPruning {
  bool usable = false;                 // false: MuJoCo's pairs as compiled
  std::vector<int> pieces;             // the band pieces' geom ids
  std::vector<BodyBox> piece_boxes;    // their vertices' boxes in the part's body frame
  std::array<std::vector<int>, 2> finger_geoms;       // each finger's geoms (tips, plate)
  std::array<std::vector<BodyBox>, 2> finger_boxes;   // their boxes in the finger's body frame
  struct Pair {
    int index = -1;        // in the compiled model's pairs
    int geom1 = -1, geom2 = -1;  // as MuJoCo's own pairing orders them (the piece or table first)
  };
  Pair table_pair;                          // the table and the part's hull
  std::array<std::vector<Pair>, 2> pairs;   // finger f's: piece i with its geom k at i·(its geoms) + k
  std::array<double, 2> finger_radius{};  // the farthest box corner from the finger body's origin (m)
};

struct SimModel::Impl {
  std::unique_ptr<mjModel, void (*)(mjModel*)> m{nullptr, mj_deleteModel};
  int part_body = -1, hand_body = -1, target_mocap = -1;
  int part_qpos = -1, hand_qpos = -1;
  std::array<int, 2> finger_qpos{}, finger_dof{}, finger_actuator{}, plate_geom{}, finger_body{};
  std::array<std::vector<int>, 2> tip_geoms;  // finger f's tips' geoms ("tip<f>_<t>"), in its tip order
  PairPruning pruning;
};

}  // namespace fingerforge::sim
