#pragma once
// The physics across the ranks of an MPI job (issue 19, docs/scaling.md):
//   mpirun -n N fingerforge validate RESULT_DIR       (and design --verify, design --validate)
// Rank 0 builds the models and plans the trials as one process would, and sends each trial
// (or grip-force search) to a free thread of a worker rank: a worker has as many trials in
// flight as it has threads, and gets the next as each one ends, so that a long trial idles no
// other thread. A model's inputs (the part's mesh, mass properties and contact plane, the
// finger, the collision and physics settings: sim::SimPartInputs) go to a worker once, before
// its first trial on that model; the worker builds the model from them itself, bit for bit as
// rank 0 does, so the outcomes — sent back whole — are those of one process. Only with the sim
// module (MuJoCo, CGAL).
#include <cstdint>
#include <memory>
#include <vector>

#include "fingerforge/cluster/cluster.hpp"
#include "fingerforge/sim/executor.hpp"

namespace fingerforge::cluster {

// Which task a free thread of a rank gets next: among the next `window` tasks not yet sent,
// the first whose model the rank already has (a model is built where it is sent: keeping a
// model's trials together saves its build on other ranks), else the first not yet sent. Rank
// 0's dispatcher and the model's simulation of it (predict_trials) both use it.
class TrialQueue {
 public:
  TrialQueue(std::vector<std::size_t> task_models, std::size_t window);
  [[nodiscard]] bool empty() const { return left_ == 0; }
  // The task to send to a rank that has the models `has` (indices into the models).
  [[nodiscard]] std::size_t take(const std::vector<bool>& has);

 private:
  std::vector<std::size_t> model_;
  std::vector<bool> sent_;
  std::size_t first_ = 0, left_ = 0, window_ = 1;
};

// The wall time of tasks taking `task_s` seconds each on models[task_model] whose build takes
// `build_s` on the rank that first needs it, on ranks 1 … N−1 of `threads` threads each,
// dispatched as ClusterTrialExecutor does (TrialQueue over a window of 4 tasks per lane; a
// lane that takes a task whose model its rank has not got builds it first). Rank 0's own
// cost per result (microseconds) is left out. docs/scaling.md "The physics".
[[nodiscard]] double predict_trials(const std::vector<double>& task_s, const std::vector<std::size_t>& task_model,
                                    const std::vector<double>& build_s, int ranks, int threads);

// The bytes of the messages a model, a task and a task's outcome take (bench --cluster --physics).
[[nodiscard]] std::size_t model_message_bytes(const sim::TrialModel& model);
[[nodiscard]] std::size_t outcome_message_bytes(const sim::TrialOutcome& outcome, bool grip_search);
[[nodiscard]] std::size_t task_message_bytes(const sim::TrialTask& task);

class ClusterTrialExecutor final : public sim::TrialExecutor {
 public:
  // `search`: the design's executor, whose workers' hellos gave their threads; null (validate:
  // the workers run serve_trials), the executor receives each worker's hello on its first run.
  ClusterTrialExecutor(const Session& session, const ClusterExecutor* search);
  ~ClusterTrialExecutor() override;
  [[nodiscard]] std::vector<sim::TrialOutcome> run(const std::vector<sim::TrialModel>& models,
                                                   const std::vector<sim::TrialTask>& tasks,
                                                   const sim::TrialExecutor::Finished& finished) override;

  struct Counts {
    std::uint64_t tasks = 0, models_sent = 0, bytes_sent = 0, bytes_received = 0;
  };
  [[nodiscard]] const Counts& counts() const { return counts_; }

 private:
  const Session& session_;
  const ClusterExecutor* search_;
  std::vector<int> threads_;  // per rank, once known
  std::uint64_t generation_ = 0;
  Counts counts_;
};

}  // namespace fingerforge::cluster
