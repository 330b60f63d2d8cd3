#pragma once
// Where the trials of a validation or of `design --verify` run (issue 19, docs/scaling.md): on
// this process's threads (run_here, the default), or through another TrialExecutor — the
// cluster module's sends each trial to a free thread of another MPI rank, which builds the
// model itself from the model's inputs. One trial (or one grip-force search, whose trials
// depend on each other) is the unit: a trial takes a second, so the units are many and small
// enough to keep every thread busy, and a slow one idles no other.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "fingerforge/core/finger_shape.hpp"
#include "fingerforge/core/grasp_pose.hpp"
#include "fingerforge/part/mesh.hpp"
#include "fingerforge/sim/grip_force.hpp"
#include "fingerforge/sim/model.hpp"
#include "fingerforge/sim/trial.hpp"

namespace fingerforge::sim {

// make_sim_part's inputs: all a process needs to build the part's simulator view, and with
// the physics the model, bit for bit as the process that describes it does.
struct SimPartInputs {
  std::string name;
  TriangleMesh mesh_O;
  double mass_g = 0.0;
  double friction = 0.6;
  Mat3 inertia_per_density = Mat3::Zero();  // mm⁵
  double volume_mm3 = 0.0;
  double z_c = 0.0;
  FingerShape fingers;
  CollisionSettings collision;
};
[[nodiscard]] SimPart make_sim_part(const SimPartInputs& in);

// One model that tasks run on: its inputs and physics (for a process that builds it), and
// here, built from them: `part` = make_sim_part(inputs), `model` = SimModel(*part,
// inputs.fingers, physics). run_here needs `part` and, for trials, `model`.
struct TrialModel {
  SimPartInputs inputs;
  PhysicsSettings physics;
  const SimPart* part = nullptr;
  const SimModel* model = nullptr;
};

// One unit: a trial, or (grip_search) least_holding_force with these arguments on the model's
// part, fingers and physics.
struct TrialTask {
  std::size_t model = 0;  // into the models
  GraspPose pose;
  Vec3 load_point_O = Vec3::Zero();
  TrialSettings trial;
  bool grip_search = false;
  ThresholdSearch search;
  std::vector<ThresholdTry> known, known_rest;
};

struct TrialOutcome {
  TrialResult trial;     // a trial's
  GripForceResult grip;  // a grip search's
  double seconds = 0.0;  // its wall time, where it ran
};

// Runs a task on its model (the model's part and model must be set).
[[nodiscard]] TrialOutcome run_task(const TrialModel& model, const TrialTask& task);

class TrialExecutor {
 public:
  // Called once per task as its outcome comes in: (task index, outcome).
  using Finished = std::function<void(std::size_t, const TrialOutcome&)>;
  virtual ~TrialExecutor() = default;
  // Every task's outcome, in the tasks' order. `finished` once per task as its outcome comes
  // in (from any thread, one at a time or not; may be empty). Errors (InputError for a model MuJoCo refuses)
  // propagate; the outcomes `finished` was given before are kept by the caller's choice.
  [[nodiscard]] virtual std::vector<TrialOutcome> run(const std::vector<TrialModel>& models,
                                                      const std::vector<TrialTask>& tasks,
                                                      const Finished& finished) = 0;
};

// On this process's threads (0: all cores), each task on a thread as one frees.
[[nodiscard]] std::vector<TrialOutcome> run_here(const std::vector<TrialModel>& models,
                                                 const std::vector<TrialTask>& tasks, int threads,
                                                 const TrialExecutor::Finished& finished);

}  // namespace fingerforge::sim
