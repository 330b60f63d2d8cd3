// Trials on this process's threads (sim/executor.hpp).
#include "fingerforge/sim/executor.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>

#include "fingerforge/core/error.hpp"

namespace fingerforge::sim {

SimPart make_sim_part(const SimPartInputs& in) {
  return make_sim_part(in.name, in.mesh_O, in.mass_g, in.friction, in.inertia_per_density, in.volume_mm3, in.z_c,
                       in.fingers, in.collision);
}

TrialOutcome run_task(const TrialModel& m, const TrialTask& t) {
  FF_ASSERT(m.part != nullptr && (t.grip_search || m.model != nullptr), "run_task: the model is not built");
  const auto t0 = std::chrono::steady_clock::now();
  TrialOutcome o;
  if (t.grip_search) {
    o.grip = least_holding_force(*m.part, m.inputs.fingers, m.physics, t.pose, t.load_point_O, t.trial, t.search,
                                 t.known, t.known_rest);
  } else {
    o.trial = run_trial(*m.model, t.pose, t.load_point_O, t.trial);
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

std::vector<TrialOutcome> run_here(const std::vector<TrialModel>& models, const std::vector<TrialTask>& tasks,
                                   int threads, const TrialExecutor::Finished& finished) {
  std::vector<TrialOutcome> out(tasks.size());
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(
        std::size_t{0}, tasks.size(),
        [&](std::size_t i) {
          out[i] = run_task(models.at(tasks[i].model), tasks[i]);
          if (finished) finished(i, out[i]);
        },
        tbb::simple_partitioner{});
  });
  return out;
}

}  // namespace fingerforge::sim
