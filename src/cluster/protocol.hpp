#pragma once
// The messages between rank 0 and the workers (cluster.cpp: the design search; trials.cpp: the
// physics). Messages are byte buffers (MPI_BYTE); the ranks are the same binary on the same
// kind of machine, so plain values travel as their own bytes.
#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "fingerforge/core/types.hpp"

namespace fingerforge::cluster::detail {

enum Tag : int {
  kHello = 1,    // worker → 0: ok u8, threads i32, parts key hash u64 (0: a trials-only worker),
                 // then the error text when not ok
  kDesigns = 2,  // 0 → worker: the designs of the tasks that follow, 5 f64 each
  kTasks = 3,    // 0 → worker: (part u64, θ index u64) per task
  kResult = 4,   // worker → 0: per task, per design: a check byte per y_o, the kept poses
                 // (count u32, then (y_o index u32, PoseOutcome) each); then 5 u64 counts
  kError = 5,    // worker → 0: kind u8 (1 bad input, 2 internal), the message
  kStop = 6,     // 0 → worker: the run is over
  kTrialModel = 7,   // 0 → worker: generation u64, model u64, the model's inputs (trials.cpp)
  kTrial = 8,        // 0 → worker: generation u64, task u64, the task (trials.cpp)
  kTrialResult = 9,  // worker → 0: task u64, its outcome (trials.cpp)
};

struct Out {
  std::vector<unsigned char> b;
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
  }
  void put_text(const std::string& s) { b.insert(b.end(), s.begin(), s.end()); }
  // A string or a vector of plain values with its length first.
  void put_string(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    put_text(s);
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(static_cast<std::uint64_t>(v.size()));
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    b.insert(b.end(), p, p + v.size() * sizeof(T));
  }
  void put_vec3(const Vec3& v) {
    put(v.x());
    put(v.y());
    put(v.z());
  }
};

struct In {
  const unsigned char* p;
  const unsigned char* end;
  void need(std::size_t n) const {
    if (static_cast<std::size_t>(end - p) < n) throw std::runtime_error("cluster: a truncated message");
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    return v;
  }
  std::string rest() { return {reinterpret_cast<const char*>(p), reinterpret_cast<const char*>(end)}; }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(reinterpret_cast<const char*>(p), n);
    p += n;
    return s;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    if (n > static_cast<std::uint64_t>(end - p) / sizeof(T)) throw std::runtime_error("cluster: a truncated message");
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), p, n * sizeof(T));
    p += n * sizeof(T);
    return v;
  }
  Vec3 get_vec3() {
    const double x = get<double>(), y = get<double>(), z = get<double>();
    return {x, y, z};
  }
};

inline void send(int to, int tag, const std::vector<unsigned char>& b) {
  MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

// The next message for this rank from `from` (MPI_ANY_SOURCE: anyone).
struct Message {
  int source = 0, tag = 0;
  std::vector<unsigned char> b;
};
// Open MPI's blocking probe spins a core while it waits; a rank that waits (rank 0 for results,
// a worker for its next batch) would take that core from the ranks that compute. So it polls,
// yielding, then sleeping a little longer each time up to 0.1 ms, and after about 20 ms every
// millisecond. `idle`, when given, runs between the polls (a worker sends the trials its
// threads finished).
Message receive(int from, const std::function<void()>& idle = {});

// To rank 0: kind 1 (bad input: InputError there) or 2 (internal), and the message.
void send_error(int kind, const std::string& what);
// On rank 0, for a kError message from a worker: throws its error, naming the rank.
[[noreturn]] void throw_worker_error(const Message& m);

// A worker's trials (trials.cpp): the models it is sent, built here, and the tasks run on its
// own threads as they come, their outcomes sent back as each finishes.
class TrialService {
 public:
  virtual ~TrialService() = default;
  virtual void handle(const Message& m) = 0;  // a kTrialModel or kTrial message
  virtual void poll() = 0;                    // sends what its threads finished (and their errors)
  virtual void finish() = 0;                  // waits for its threads; then poll()
};
// Null when this fingerforge has no sim module.
std::unique_ptr<TrialService> make_trial_service(int threads);

}  // namespace fingerforge::cluster::detail
