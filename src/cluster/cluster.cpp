// The design search across MPI ranks (issue 19): see fingerforge/cluster/cluster.hpp and
// docs/scaling.md. Messages are byte buffers (MPI_BYTE) of the shapes below; ranks are the
// same binary on the same kind of machine, so outcomes travel as their own bytes.
#include "fingerforge/cluster/cluster.hpp"

#include <mpi.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/rules.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/store/store.hpp"
#include "protocol.hpp"

namespace fingerforge::cluster {

namespace detail {

Message receive(int from, const std::function<void()>& idle) {
  MPI_Status st;
  int flag = 0;
  for (int waited = 0;; ++waited) {
    MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag) break;
    if (idle) idle();
    if (waited < 200) {
      std::this_thread::yield();  // a result or a batch is often microseconds away
    } else if (waited < 400) {
      // a search batch takes milliseconds: look every 10 … 100 µs for 20 ms
      std::this_thread::sleep_for(std::chrono::microseconds(std::min(100, 10 * (waited - 199))));
    } else {
      // a trial takes a second: every millisecond (polling at 0.1 ms cost the waiting ranks a
      // fifth of a core between them)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  Message m;
  m.source = st.MPI_SOURCE;
  m.tag = st.MPI_TAG;
  m.b.resize(static_cast<std::size_t>(n));
  MPI_Recv(m.b.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return m;
}

}  // namespace detail

using namespace detail;

namespace {

// The outcomes are sent as their bytes (and compared bit for bit in the tests).
static_assert(std::is_trivially_copyable_v<PoseOutcome>, "PoseOutcome is sent as its bytes");

Session* g_session = nullptr;

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

std::vector<unsigned char> designs_message(const std::vector<Design>& designs) {
  Out o;
  for (const Design& d : designs) {
    o.put(d.d_f);
    o.put(d.offset);
    o.put(static_cast<double>(d.tips_1));
    o.put(d.d_1);
    o.put(d.tip_depth);
  }
  return o.b;
}

std::vector<Design> parse_designs(const std::vector<unsigned char>& b) {
  In in{b.data(), b.data() + b.size()};
  std::vector<Design> designs;
  while (in.p != in.end) {
    Design d;
    d.d_f = in.get<double>();
    d.offset = in.get<double>();
    d.tips_1 = static_cast<int>(in.get<double>());
    d.d_1 = in.get<double>();
    d.tip_depth = in.get<double>();
    designs.push_back(d);
  }
  return designs;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Session

Session::Session(int& argc, char**& argv) {
  g_session = this;
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() {
  if (initialised_) {
    if (rank_ == 0) {
      // Every worker waits for rank 0's next message (or has returned): release them.
      for (int r = 1; r < size_; ++r) send(r, kStop, {});
    }
    MPI_Finalize();
  }
  g_session = nullptr;
}

void Session::abort(int status) const {
  if (initialised_) MPI_Abort(MPI_COMM_WORLD, status);
  std::exit(status);
}

Session* current_session() { return g_session; }

std::uint64_t parts_key_hash(const std::vector<PreparedPart>& parts, const Job& job, grasp::LpBackend lp) {
  Fnv1a64 h;
  for (const PreparedPart& p : parts) {
    const std::string key = part_cache_key(p, job, lp);
    h.add(key.data(), key.size());
    h.add("\n", 1);
  }
  return h.h;
}

// ---------------------------------------------------------------------------------------
// Rank 0

struct ClusterExecutor::State {
  std::size_t ny = 0;                  // the grid's y_o count: a task's row length per design
  std::vector<int> threads;            // per rank (index 0 unused)
  std::vector<Design> designs;         // the tasks' designs, as last sent
  std::uint64_t version = 0;           // bumped when `designs` change
  std::vector<std::uint64_t> sent;     // per rank: the version it has
  bool begun = false;
};

ClusterExecutor::ClusterExecutor(const Session& session) : session_(session), state_(std::make_unique<State>()) {}
ClusterExecutor::~ClusterExecutor() = default;

void ClusterExecutor::begin(const std::vector<PreparedPart>& parts, const Job& job, grasp::LpBackend lp) {
  State& s = *state_;
  s.ny = make_grid(job.grasp_space).y_o.size();
  s.threads.assign(static_cast<std::size_t>(session_.size()), 0);
  s.sent.assign(static_cast<std::size_t>(session_.size()), 0);
  const std::uint64_t mine = parts_key_hash(parts, job, lp);
  // Every worker's parts, prepared from its own reading of the files, must be rank 0's.
  for (int r = 1; r < session_.size(); ++r) {
    const Message m = receive(r);
    In in{m.b.data(), m.b.data() + m.b.size()};
    if (m.tag != kHello) throw std::runtime_error("cluster: rank " + std::to_string(r) + " sent an unexpected message");
    const auto ok = in.get<std::uint8_t>();
    const auto threads = in.get<std::int32_t>();
    const auto hash = in.get<std::uint64_t>();
    if (ok == 0) throw InputError("rank " + std::to_string(r) + " could not prepare the job's parts: " + in.rest());
    if (hash != mine) {
      throw InputError("rank " + std::to_string(r) + " read different parts than rank 0 (their cache keys differ): "
                       "every rank reads the job's part files itself, so every node must see the same files");
    }
    s.threads[static_cast<std::size_t>(r)] = std::max(1, static_cast<int>(threads));
  }
  s.begun = true;
}

const std::vector<int>& ClusterExecutor::worker_threads() const { return state_->threads; }

std::size_t ClusterExecutor::lanes() const {
  std::size_t n = 0;
  for (int t : state_->threads) n += static_cast<std::size_t>(t);
  return std::max<std::size_t>(1, n);
}

void ClusterExecutor::evaluate(const std::vector<SearchTask>& tasks, const std::vector<Design>& designs,
                               const Done& done) {
  State& s = *state_;
  FF_ASSERT(s.begun, "ClusterExecutor::evaluate before begin");
  if (designs != s.designs || s.version == 0) {
    s.designs = designs;
    ++s.version;
  }
  const std::size_t nd = designs.size(), ny = s.ny, n = tasks.size();
  std::vector<std::vector<std::size_t>> in_flight(static_cast<std::size_t>(session_.size()));
  std::size_t next = 0;
  int busy = 0;
  // A batch: at least a worker's threads' worth of tasks, and big enough that each worker gets
  // about 8 batches of this call's tasks (small one-design searches of the optimiser would
  // otherwise send a message per millisecond of work), so that a slow batch idles no one long.
  const std::size_t workers = static_cast<std::size_t>(session_.size() - 1);
  const std::size_t share = std::max<std::size_t>(1, n / (workers * 8));
  const auto send_batch = [&](int r) {
    const auto ri = static_cast<std::size_t>(r);
    if (s.sent[ri] != s.version) {
      const auto b = designs_message(s.designs);
      send(r, kDesigns, b);
      counts_.bytes_sent += b.size();
      s.sent[ri] = s.version;
    }
    Out o;
    auto& batch = in_flight[ri];
    batch.clear();
    const std::size_t size = std::max<std::size_t>(static_cast<std::size_t>(s.threads[ri]), share);
    for (std::size_t k = 0; k < size && next < n; ++k, ++next) {
      batch.push_back(next);
      o.put(static_cast<std::uint64_t>(tasks[next].part));
      o.put(static_cast<std::uint64_t>(tasks[next].theta));
    }
    send(r, kTasks, o.b);
    counts_.bytes_sent += o.b.size();
    ++counts_.batches;
    ++busy;
  };
  for (int r = 1; r < session_.size() && next < n; ++r) send_batch(r);
  std::vector<std::vector<PoseOutcome>> slab(nd, std::vector<PoseOutcome>(ny));
  while (busy > 0) {
    const auto t0 = std::chrono::steady_clock::now();
    const Message m = receive(MPI_ANY_SOURCE);
    counts_.wait_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    counts_.bytes_received += m.b.size();
    --busy;
    In in{m.b.data(), m.b.data() + m.b.size()};
    if (m.tag == kError) throw_worker_error(m);
    if (m.tag != kResult) throw std::runtime_error("cluster: rank " + std::to_string(m.source) + " sent an unexpected message");
    const auto& batch = in_flight[static_cast<std::size_t>(m.source)];
    // The counts are at the end, for the whole batch: given with its first task.
    SearchStats counts;
    {
      In tail{m.b.data() + m.b.size() - 5 * sizeof(std::uint64_t), m.b.data() + m.b.size()};
      if (m.b.size() < 5 * sizeof(std::uint64_t)) throw std::runtime_error("cluster: a truncated result");
      counts.lp_solves = tail.get<std::uint64_t>();
      counts.line_queries = tail.get<std::uint64_t>();
      counts.lp_numerical_trouble = tail.get<std::uint64_t>();
      counts.theta_solve_tries = tail.get<std::uint64_t>();
      counts.theta_solved = tail.get<std::uint64_t>();
      in.end -= 5 * sizeof(std::uint64_t);
    }
    for (std::size_t j = 0; j < batch.size(); ++j) {
      for (std::size_t di = 0; di < nd; ++di) {
        std::vector<PoseOutcome>& row = slab[di];
        for (std::size_t yi = 0; yi < ny; ++yi) {
          row[yi] = PoseOutcome{};
          row[yi].check = static_cast<Check>(in.get<std::uint8_t>());
        }
        const auto kept = in.get<std::uint32_t>();
        for (std::uint32_t i = 0; i < kept; ++i) {
          const auto yi = in.get<std::uint32_t>();
          if (yi >= ny) throw std::runtime_error("cluster: a result's pose out of range");
          row[yi] = in.get<PoseOutcome>();
        }
      }
      done(batch[j], slab, j == 0 ? counts : SearchStats{});
      ++counts_.tasks;
    }
    if (next < n) send_batch(m.source);
  }
}

// ---------------------------------------------------------------------------------------
// Workers

namespace detail {

void send_error(int kind, const std::string& what) {
  Out o;
  o.put(static_cast<std::uint8_t>(kind));
  o.put_text(what);
  send(0, kError, o.b);
}

void throw_worker_error(const Message& m) {
  In in{m.b.data(), m.b.data() + m.b.size()};
  const auto kind = in.get<std::uint8_t>();
  const std::string what = "rank " + std::to_string(m.source) + ": " + in.rest();
  if (kind == 1) throw InputError(what);
  throw std::runtime_error(what);
}

#ifndef FINGERFORGE_HAVE_SIM
std::unique_ptr<TrialService> make_trial_service(int) { return nullptr; }
#endif

}  // namespace detail

namespace {

// What a worker of `design` searches with (none for a trials-only worker).
struct SearchContext {
  Job job;
  std::vector<PreparedPart> parts;
  grasp::LpBackend lp = grasp::LpBackend::in_house;
};

// A worker's loop: rank 0's messages until kStop — the search's batches (with a context) and
// the trials, which run on their own threads while the search's batches and further trials are
// received.
void worker_loop(tbb::task_arena& arena, const SearchContext* search) {
  const std::unique_ptr<TrialService> trials = make_trial_service(arena.max_concurrency());
  const std::function<void()> idle = trials ? std::function<void()>([&] { trials->poll(); }) : std::function<void()>();
  std::vector<Design> designs;
  std::unique_ptr<SearchResult> r;
  std::unique_ptr<SearchLoop> loop;
  SearchStats before;
  for (;;) {
    const Message m = receive(0, idle);
    if (m.tag == kStop) {
      if (trials) trials->finish();
      return;
    }
    try {
      if (m.tag == kTrialModel || m.tag == kTrial) {
        if (!trials) throw std::runtime_error("this fingerforge was built without the sim module: it cannot run trials");
        trials->handle(m);
        continue;
      }
      if (search == nullptr) throw std::runtime_error("cluster: a search message to a trials-only worker");
      if (m.tag == kDesigns) {
        designs = parse_designs(m.b);
        loop.reset();
        r = std::make_unique<SearchResult>();
        // The worker's table is scratch (rank 0 keeps the results): no pose checks.
        loop = std::make_unique<SearchLoop>(search->parts, search->job, search->lp, *r, &designs, false);
        before = SearchStats{};
        continue;
      }
      if (m.tag != kTasks || !loop) throw std::runtime_error("cluster: an unexpected message from rank 0");
      In in{m.b.data(), m.b.data() + m.b.size()};
      std::vector<SearchTask> tasks;
      while (in.p != in.end) {
        SearchTask t;
        t.part = static_cast<std::size_t>(in.get<std::uint64_t>());
        t.theta = static_cast<std::size_t>(in.get<std::uint64_t>());
        if (t.part >= search->parts.size() || t.theta >= r->grid.theta.size()) {
          throw std::runtime_error("cluster: a task out of range");
        }
        tasks.push_back(t);
      }
      // Each task's compact rows into its own buffer (the sink runs on the loop's threads).
      std::vector<Out> rows(tasks.size());
      arena.execute([&] {
        loop->run(tasks, [&](std::size_t k, const std::vector<std::vector<PoseOutcome>>& slab) {
          Out& o = rows[k];
          for (const std::vector<PoseOutcome>& row : slab) {
            std::uint32_t kept = 0;
            for (const PoseOutcome& p : row) {
              o.put(static_cast<std::uint8_t>(p.check));
              kept += store::keeps_outcome(p.check) ? 1 : 0;
            }
            o.put(kept);
            for (std::size_t yi = 0; yi < row.size(); ++yi) {
              if (!store::keeps_outcome(row[yi].check)) continue;
              o.put(static_cast<std::uint32_t>(yi));
              o.put(row[yi]);
            }
          }
        });
      });
      SearchStats now;
      loop->add_counts(now);
      Out result;
      for (const Out& o : rows) result.b.insert(result.b.end(), o.b.begin(), o.b.end());
      result.put(now.lp_solves - before.lp_solves);
      result.put(now.line_queries - before.line_queries);
      result.put(now.lp_numerical_trouble - before.lp_numerical_trouble);
      result.put(now.theta_solve_tries - before.theta_solve_tries);
      result.put(now.theta_solved - before.theta_solved);
      before = now;
      send(0, kResult, result.b);
    } catch (const InputError& e) {
      send_error(1, e.what());
    } catch (const std::exception& e) {
      send_error(2, e.what());
    }
  }
}

void send_hello(bool ok, int threads, std::uint64_t hash, const std::string& error) {
  Out hello;
  hello.put(static_cast<std::uint8_t>(ok ? 1 : 0));
  hello.put(static_cast<std::int32_t>(threads));
  hello.put(hash);
  hello.put_text(error);
  send(0, kHello, hello.b);
}

}  // namespace

void serve(const Session& session, const std::filesystem::path& job_file, grasp::LpBackend lp, int threads) {
  (void)session;
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  SearchContext context;
  context.lp = lp;
  try {
    context.job = read_job(job_file);
    context.job.validate();
    const Job& job = context.job;
    context.parts.resize(job.parts.size());
    std::vector<std::string> errors(job.parts.size());
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, job.parts.size(), [&](std::size_t i) {
        try {
          context.parts[i] = prepare_part(job.parts[i], job);
        } catch (const std::exception& e) {
          errors[i] = "parts[" + std::to_string(i) + "] '" + job.parts[i].name + "': " + e.what();
        }
      });
    });
    for (const std::string& e : errors) {
      if (!e.empty()) throw InputError(e);
    }
  } catch (const std::exception& e) {
    send_hello(false, 0, 0, e.what());
    worker_loop(arena, nullptr);  // rank 0 stops the run on the error
    return;
  }
  send_hello(true, arena.max_concurrency(), parts_key_hash(context.parts, context.job, lp), "");
  worker_loop(arena, &context);
}

void serve_trials(const Session& session, int threads) {
  (void)session;
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  send_hello(true, arena.max_concurrency(), 0, "");
  worker_loop(arena, nullptr);
}

}  // namespace fingerforge::cluster
