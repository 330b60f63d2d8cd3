#pragma once
// A design run across the ranks of an MPI job (issue 19, docs/scaling.md):
//   mpirun -n N fingerforge design JOB.yaml [--out DIR] [--threads T]
// Rank 0 runs the design as one process would — the results store, the outputs, the summaries,
// the report — and hands the search's (part, θ) tasks to ranks 1 … N−1 (a ClusterExecutor, the
// design's TaskExecutor), a batch of T tasks at a time to whichever rank is free, so that a slow
// part does not idle the others. A worker rank reads the job and the part files itself,
// prepares the parts as rank 0 does (checked: each part's cache key must be rank 0's), evaluates
// each batch on its T threads and sends back a compact row per (design, θ): a check byte per
// pose and the whole outcome of the poses the store keeps whole. Nothing but rank 0 writes.
// MPI types stay out of this header.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fingerforge/design/search.hpp"

namespace fingerforge::cluster {

// This process's place in an MPI job, or none. MPI is started only when the process was
// launched by an MPI launcher (mpirun / srun: OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK set)
// with more than one rank, so that a plain `fingerforge` never starts MPI.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();  // rank 0: releases the workers still waiting (they exit 0); then MPI_Finalize
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  [[nodiscard]] bool active() const { return size_ > 1; }
  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  // Ends the job at once with this status, every rank (after an error on rank 0).
  [[noreturn]] void abort(int status) const;

 private:
  int rank_ = 0, size_ = 1;
  bool initialised_ = false;
};

// The process's session (null before one is made or after it ends).
[[nodiscard]] Session* current_session();

// Rank 0's executor: the search's tasks to the other ranks. `threads`: rank 0's own (its
// summaries and store; it evaluates no task itself).
class ClusterExecutor final : public TaskExecutor {
 public:
  explicit ClusterExecutor(const Session& session);
  ~ClusterExecutor() override;
  void begin(const std::vector<PreparedPart>& parts, const Job& job, grasp::LpBackend lp) override;
  void evaluate(const std::vector<SearchTask>& tasks, const std::vector<Design>& designs, const Done& done) override;
  [[nodiscard]] std::size_t lanes() const override;  // the workers' threads

  // What it sent and received (bench and docs/scaling.md's model).
  struct Counts {
    std::uint64_t tasks = 0, batches = 0, bytes_sent = 0, bytes_received = 0;
    double wait_s = 0.0;  // rank 0 blocked on a result
  };
  [[nodiscard]] const Counts& counts() const { return counts_; }
  // Each rank's threads, from its hello (index 0, rank 0, is 0); empty before begin.
  [[nodiscard]] const std::vector<int>& worker_threads() const;

 private:
  struct State;
  const Session& session_;
  std::unique_ptr<State> state_;
  Counts counts_;
};

// A worker rank (rank > 0) of `fingerforge design`: reads the job file and prepares its parts
// (an error goes to rank 0, which stops the run with it) and evaluates rank 0's batches on
// `threads` threads (0: all cores) until rank 0 ends the run.
void serve(const Session& session, const std::filesystem::path& job_file, grasp::LpBackend lp, int threads);

// A worker rank of `fingerforge validate` (and of any command whose only distributed work is
// physics): says hello with its threads and runs the trials rank 0 sends (cluster/trials.hpp)
// until rank 0 ends the run.
void serve_trials(const Session& session, int threads);

// The cache keys a worker compares with rank 0's, hashed (FNV-1a 64 of every part's key).
[[nodiscard]] std::uint64_t parts_key_hash(const std::vector<PreparedPart>& parts, const Job& job, grasp::LpBackend lp);

}  // namespace fingerforge::cluster
