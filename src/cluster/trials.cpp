// The physics across MPI ranks (issue 19): see fingerforge/cluster/trials.hpp and
// docs/scaling.md. Rank 0's ClusterTrialExecutor and a worker's TrialService.
#include "fingerforge/cluster/trials.hpp"

#include <mpi.h>
#include <tbb/task_arena.h>

#include <condition_variable>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include "fingerforge/core/error.hpp"
#include "protocol.hpp"

namespace fingerforge::cluster {

using namespace detail;

namespace {

// Settings travel as their bytes: plain values only (a field that is not would stop the build
// here, rather than be sent as a pointer).
static_assert(std::is_trivially_copyable_v<sim::PhysicsSettings>);
static_assert(std::is_trivially_copyable_v<sim::TrialSettings>);
static_assert(std::is_trivially_copyable_v<sim::CollisionSettings>);
static_assert(std::is_trivially_copyable_v<sim::ThresholdSearch>);
static_assert(std::is_trivially_copyable_v<sim::ThresholdTry>);
static_assert(std::is_trivially_copyable_v<sim::Drift>);
static_assert(std::is_trivially_copyable_v<FlatMount>);
static_assert(std::is_trivially_copyable_v<Tip>);
static_assert(std::is_trivially_copyable_v<Triangle>);
// The types written field by field below: a field added to one of them changes its size and
// stops the build here until it is sent too (the MPI tests compare every output byte for byte
// with one process's).
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(FingerShape) == 176, "FingerShape changed: send its new fields (put/get below)");
static_assert(sizeof(sim::TrialContact) == 96, "TrialContact changed: send its new fields");
static_assert(sizeof(sim::ContactSet) == 112, "ContactSet changed: send its new fields");
static_assert(sizeof(sim::TrialResult) == 440, "TrialResult changed: send its new fields");
static_assert(sizeof(sim::GripForceResult) == 88, "GripForceResult changed: send its new fields");
static_assert(sizeof(sim::SimPartInputs) == 408, "SimPartInputs changed: send its new fields");
#endif

void put(Out& o, const FingerShape& f) {
  for (double v : {f.d_f, f.tip_depth, f.tip_radius, f.tip_height, f.base_length, f.base_width, f.base_height}) o.put(v);
  o.put(f.mount);
  o.put(f.flat);
  for (const std::vector<Tip>& row : f.tips) o.put_vector(row);
}

FingerShape get_finger(In& in) {
  FingerShape f;
  for (double* v : {&f.d_f, &f.tip_depth, &f.tip_radius, &f.tip_height, &f.base_length, &f.base_width, &f.base_height}) {
    *v = in.get<double>();
  }
  f.mount = in.get<FingerMount>();
  f.flat = in.get<FlatMount>();
  for (std::vector<Tip>& row : f.tips) row = in.get_vector<Tip>();
  return f;
}

void put(Out& o, const sim::SimPartInputs& p, const sim::PhysicsSettings& physics) {
  o.put_string(p.name);
  o.put(static_cast<std::uint64_t>(p.mesh_O.vertices.size()));
  for (const Vec3& v : p.mesh_O.vertices) o.put_vec3(v);
  o.put_vector(p.mesh_O.triangles);
  o.put(p.mass_g);
  o.put(p.friction);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) o.put(p.inertia_per_density(r, c));
  o.put(p.volume_mm3);
  o.put(p.z_c);
  put(o, p.fingers);
  o.put(p.collision);
  o.put(physics);
}

sim::TrialModel get_model(In& in) {
  sim::TrialModel m;
  sim::SimPartInputs& p = m.inputs;
  p.name = in.get_string();
  const auto nv = in.get<std::uint64_t>();
  in.need(nv * 3 * sizeof(double));
  p.mesh_O.vertices.resize(nv);
  for (Vec3& v : p.mesh_O.vertices) v = in.get_vec3();
  p.mesh_O.triangles = in.get_vector<Triangle>();
  for (const Triangle& t : p.mesh_O.triangles) {
    if (t[0] >= nv || t[1] >= nv || t[2] >= nv) throw std::runtime_error("cluster: a model's triangle out of range");
  }
  p.mass_g = in.get<double>();
  p.friction = in.get<double>();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.inertia_per_density(r, c) = in.get<double>();
  p.volume_mm3 = in.get<double>();
  p.z_c = in.get<double>();
  p.fingers = get_finger(in);
  p.collision = in.get<sim::CollisionSettings>();
  m.physics = in.get<sim::PhysicsSettings>();
  return m;
}

void put(Out& o, const sim::TrialTask& t) {
  o.put(t.pose.theta);
  o.put(t.pose.y_o);
  o.put_vec3(t.load_point_O);
  o.put(t.trial);
  o.put(static_cast<std::uint8_t>(t.grip_search ? 1 : 0));
  o.put(t.search);
  o.put_vector(t.known);
  o.put_vector(t.known_rest);
}

sim::TrialTask get_task(In& in) {
  sim::TrialTask t;
  t.pose.theta = in.get<double>();
  t.pose.y_o = in.get<double>();
  t.load_point_O = in.get_vec3();
  t.trial = in.get<sim::TrialSettings>();
  t.grip_search = in.get<std::uint8_t>() != 0;
  t.search = in.get<sim::ThresholdSearch>();
  t.known = in.get_vector<sim::ThresholdTry>();
  t.known_rest = in.get_vector<sim::ThresholdTry>();
  return t;
}

void put(Out& o, const sim::TrialContact& c) {
  o.put_vec3(c.p_O);
  o.put_vec3(c.n_O);
  o.put(c.finger);
  o.put(c.plate);
  o.put(c.mu);
  o.put(c.torsion);
  o.put(c.depth_mm);
  o.put(c.tip);
  o.put(c.normal_n);
}

sim::TrialContact get_contact(In& in) {
  sim::TrialContact c;
  c.p_O = in.get_vec3();
  c.n_O = in.get_vec3();
  c.finger = in.get<int>();
  c.plate = in.get<bool>();
  c.mu = in.get<double>();
  c.torsion = in.get<double>();
  c.depth_mm = in.get<double>();
  c.tip = in.get<int>();
  c.normal_n = in.get<double>();
  return c;
}

void put(Out& o, const std::vector<sim::TrialContact>& v) {
  o.put(static_cast<std::uint64_t>(v.size()));
  for (const sim::TrialContact& c : v) put(o, c);
}

std::vector<sim::TrialContact> get_contacts(In& in) {
  const auto n = in.get<std::uint64_t>();
  in.need(n);  // at least a byte each: a length past the message is refused before it is allocated
  std::vector<sim::TrialContact> v;
  v.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) v.push_back(get_contact(in));
  return v;
}

// A ContactSet: its contacts, phase, x_g, up and tip counts, in that order.
void put(Out& o, const sim::ContactSet& s) {
  put(o, s.contacts);
  o.put_string(s.at);
  o.put_vec3(s.x_g_O);
  o.put_vec3(s.up_O);
  o.put(s.finger_tips);
}

sim::ContactSet get_contact_set(In& in) {
  sim::ContactSet s;
  s.contacts = get_contacts(in);
  s.at = in.get_string();
  s.x_g_O = in.get_vec3();
  s.up_O = in.get_vec3();
  s.finger_tips = in.get<std::array<int, 2>>();
  return s;
}

void put(Out& o, const sim::TrialResult& r) {
  o.put(r.success);
  o.put_string(r.failed_phase);
  o.put(r.lost);
  o.put(r.unstable);
  o.put(r.max);
  o.put_vector(r.cycles);
  o.put(r.load);
  o.put(r.rest_motion);
  o.put(r.at_rest);
  put(o, r.rest_contacts);
  o.put(r.tip_contacts);
  o.put(r.apex_s);
  o.put(r.grip_shift_mm);
  o.put(r.grip_turn_deg);
  o.put(r.plate_contact);
  o.put(r.penetration_mm);
  o.put(r.simulated_s);
  o.put(r.steps);
  put(o, r.held);
  o.put(r.pair_decisions);
  o.put(r.pairs_enabled);
}

sim::TrialResult get_trial(In& in) {
  sim::TrialResult r;
  r.success = in.get<bool>();
  r.failed_phase = in.get_string();
  r.lost = in.get<bool>();
  r.unstable = in.get<bool>();
  r.max = in.get<sim::Drift>();
  r.cycles = in.get_vector<sim::Drift>();
  r.load = in.get<sim::Drift>();
  r.rest_motion = in.get<sim::Drift>();
  r.at_rest = in.get<bool>();
  r.rest_contacts = get_contact_set(in);
  r.tip_contacts = in.get<int>();
  r.apex_s = in.get<std::array<double, 2>>();
  r.grip_shift_mm = in.get<double>();
  r.grip_turn_deg = in.get<double>();
  r.plate_contact = in.get<bool>();
  r.penetration_mm = in.get<double>();
  r.simulated_s = in.get<double>();
  r.steps = in.get<long>();
  r.held = get_contact_set(in);
  r.pair_decisions = in.get<long>();
  r.pairs_enabled = in.get<double>();
  return r;
}

void put(Out& o, const sim::GripForceResult& g) {
  o.put(g.least);
  o.put(g.below);
  o.put(g.rest_least);
  o.put(g.rest_below);
  o.put(static_cast<std::uint64_t>(g.tries.size()));
  for (const sim::GripForceTry& t : g.tries) {
    o.put(t.force);
    put(o, t.result);
  }
}

sim::GripForceResult get_grip(In& in) {
  sim::GripForceResult g;
  g.least = in.get<std::optional<double>>();
  g.below = in.get<std::optional<double>>();
  g.rest_least = in.get<std::optional<double>>();
  g.rest_below = in.get<std::optional<double>>();
  const auto n = in.get<std::uint64_t>();
  in.need(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    sim::GripForceTry t;
    t.force = in.get<double>();
    t.result = get_trial(in);
    g.tries.push_back(std::move(t));
  }
  return g;
}

void put(Out& o, const sim::TrialOutcome& r, bool grip) {
  o.put(r.seconds);
  if (grip) {
    put(o, r.grip);
  } else {
    put(o, r.trial);
  }
}

sim::TrialOutcome get_outcome(In& in, bool grip) {
  sim::TrialOutcome r;
  r.seconds = in.get<double>();
  if (grip) {
    r.grip = get_grip(in);
  } else {
    r.trial = get_trial(in);
  }
  return r;
}

// ---------------------------------------------------------------------------------------
// A worker's trials

class Service final : public TrialService {
 public:
  explicit Service(int threads) : arena_(threads) {
    for (int i = 0; i < threads; ++i) pool_.emplace_back([this] { work(); });
  }
  ~Service() override {
    {
      const std::lock_guard lock(mu_);
      stopping_ = true;
    }
    cv_.notify_all();
    for (std::thread& t : pool_) t.join();
  }

  void handle(const Message& m) override {
    In in{m.b.data(), m.b.data() + m.b.size()};
    const auto generation = in.get<std::uint64_t>();
    if (generation != generation_) {
      // rank 0 starts a new set of models only when every trial of the last has come back
      const std::lock_guard lock(mu_);
      FF_ASSERT(queue_.empty() && running_ == 0, "cluster: new models while trials run");
      models_.clear();
      generation_ = generation;
    }
    if (m.tag == kTrialModel) {
      const auto id = in.get<std::uint64_t>();
      auto b = std::make_unique<Built>();
      b->view = get_model(in);
      arena_.execute([&] { b->part = sim::make_sim_part(b->view.inputs); });
      b->model = std::make_unique<sim::SimModel>(b->part, b->view.inputs.fingers, b->view.physics);
      b->view.inputs.mesh_O = TriangleMesh{};  // the SimPart has it
      b->view.part = &b->part;
      b->view.model = b->model.get();
      models_[id] = std::move(b);
      return;
    }
    const auto index = in.get<std::uint64_t>();
    const auto model = in.get<std::uint64_t>();
    const auto it = models_.find(model);
    if (it == models_.end()) throw std::runtime_error("cluster: a trial on a model this rank was not sent");
    Work work{index, &it->second->view, get_task(in)};
    {
      const std::lock_guard lock(mu_);
      queue_.push_back(std::move(work));
    }
    cv_.notify_one();
  }

  void poll() override {
    std::vector<std::vector<unsigned char>> done;
    std::vector<std::pair<int, std::string>> errors;
    {
      const std::lock_guard lock(mu_);
      done.swap(done_);
      errors.swap(errors_);
    }
    for (const auto& b : done) send(0, kTrialResult, b);
    for (const auto& [kind, what] : errors) send_error(kind, what);
  }

  void finish() override {
    {
      std::unique_lock lock(mu_);
      idle_.wait(lock, [&] { return queue_.empty() && running_ == 0; });
    }
    poll();
  }

 private:
  struct Built {
    sim::TrialModel view;
    sim::SimPart part;
    std::unique_ptr<sim::SimModel> model;
  };
  struct Work {
    std::uint64_t index = 0;
    const sim::TrialModel* model = nullptr;
    sim::TrialTask task;
  };

  void work() {
    for (;;) {
      Work job;
      {
        std::unique_lock lock(mu_);
        cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
        ++running_;
      }
      Out o;
      int error_kind = 0;
      std::string error;
      try {
        o.put(job.index);
        put(o, sim::run_task(*job.model, job.task), job.task.grip_search);
      } catch (const InputError& e) {
        error_kind = 1;
        error = e.what();
      } catch (const std::exception& e) {
        error_kind = 2;
        error = e.what();
      }
      {
        const std::lock_guard lock(mu_);
        if (error_kind != 0) {
          errors_.emplace_back(error_kind, error);
        } else {
          done_.push_back(std::move(o.b));
        }
        --running_;
      }
      idle_.notify_all();
    }
  }

  tbb::task_arena arena_;
  std::uint64_t generation_ = 0;
  std::map<std::uint64_t, std::unique_ptr<Built>> models_;
  std::mutex mu_;
  std::condition_variable cv_, idle_;
  std::deque<Work> queue_;
  int running_ = 0;
  bool stopping_ = false;
  std::vector<std::vector<unsigned char>> done_;
  std::vector<std::pair<int, std::string>> errors_;
  std::vector<std::thread> pool_;
};

}  // namespace

namespace detail {

std::unique_ptr<TrialService> make_trial_service(int threads) { return std::make_unique<Service>(std::max(1, threads)); }

}  // namespace detail

// ---------------------------------------------------------------------------------------
// Rank 0

TrialQueue::TrialQueue(std::vector<std::size_t> task_models, std::size_t window)
    : model_(std::move(task_models)), sent_(model_.size(), false), left_(model_.size()), window_(std::max<std::size_t>(1, window)) {}

std::size_t TrialQueue::take(const std::vector<bool>& has) {
  FF_ASSERT(left_ > 0, "TrialQueue::take on an empty queue");
  std::size_t pick = first_;
  for (std::size_t i = first_, seen = 0; i < model_.size() && seen < window_; ++i) {
    if (sent_[i]) continue;
    ++seen;
    if (model_[i] < has.size() && has[model_[i]]) {
      pick = i;
      break;
    }
  }
  sent_[pick] = true;
  --left_;
  while (first_ < model_.size() && sent_[first_]) ++first_;
  return pick;
}

double predict_trials(const std::vector<double>& task_s, const std::vector<std::size_t>& task_model,
                      const std::vector<double>& build_s, int ranks, int threads) {
  FF_ASSERT(task_s.size() == task_model.size(), "predict_trials: a model per task");
  if (task_s.empty() || ranks < 2) return 0.0;
  const auto nr = static_cast<std::size_t>(ranks);
  const std::size_t lanes = (nr - 1) * static_cast<std::size_t>(std::max(1, threads));
  TrialQueue queue(task_model, 4 * lanes);
  std::vector<std::vector<bool>> has(nr, std::vector<bool>(build_s.size(), false));
  // Lanes in the order the executor fills them (rank by rank, round), then by when they free.
  using Lane = std::pair<double, std::size_t>;  // (free at, lane index); lane → rank 1 + lane % (N − 1)
  std::vector<Lane> heap;
  for (std::size_t l = 0; l < lanes; ++l) heap.emplace_back(0.0, l);
  const auto later = [](const Lane& a, const Lane& b) { return a > b; };
  std::make_heap(heap.begin(), heap.end(), later);
  double end = 0.0;
  while (!queue.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    Lane lane = heap.back();
    const std::size_t r = 1 + lane.second % (nr - 1);
    const std::size_t i = queue.take(has[r]);
    double t = lane.first + task_s[i];
    if (!has[r][task_model[i]]) {
      has[r][task_model[i]] = true;
      t += build_s.at(task_model[i]);
    }
    end = std::max(end, t);
    heap.back() = {t, lane.second};
    std::push_heap(heap.begin(), heap.end(), later);
  }
  return end;
}

std::size_t model_message_bytes(const sim::TrialModel& model) {
  Out o;
  o.put(std::uint64_t{0});
  o.put(std::uint64_t{0});
  put(o, model.inputs, model.physics);
  return o.b.size();
}

std::size_t task_message_bytes(const sim::TrialTask& task) {
  Out o;
  for (int i = 0; i < 3; ++i) o.put(std::uint64_t{0});
  put(o, task);
  return o.b.size();
}

std::size_t outcome_message_bytes(const sim::TrialOutcome& outcome, bool grip_search) {
  Out o;
  o.put(std::uint64_t{0});
  put(o, outcome, grip_search);
  return o.b.size();
}

ClusterTrialExecutor::ClusterTrialExecutor(const Session& session, const ClusterExecutor* search)
    : session_(session), search_(search) {}
// Workers of serve_trials said hello at their start: a validation that ran no trial (every
// part skipped) takes their hellos here, so that none is left unreceived at MPI_Finalize.
ClusterTrialExecutor::~ClusterTrialExecutor() {
  if (search_ != nullptr || !threads_.empty()) return;
  try {
    for (int r = 1; r < session_.size(); ++r) (void)receive(r);
  } catch (...) {
  }
}

std::vector<sim::TrialOutcome> ClusterTrialExecutor::run(const std::vector<sim::TrialModel>& models,
                                                         const std::vector<sim::TrialTask>& tasks,
                                                         const sim::TrialExecutor::Finished& finished) {
  const int ranks = session_.size();
  if (threads_.empty()) {
    if (search_ != nullptr) {
      threads_ = search_->worker_threads();
    } else {
      // Each worker of serve_trials says hello with its threads.
      threads_.assign(static_cast<std::size_t>(ranks), 0);
      for (int r = 1; r < ranks; ++r) {
        const Message m = receive(r);
        In in{m.b.data(), m.b.data() + m.b.size()};
        if (m.tag != kHello) throw std::runtime_error("cluster: rank " + std::to_string(r) + " sent an unexpected message");
        const auto ok = in.get<std::uint8_t>();
        const auto threads = in.get<std::int32_t>();
        (void)in.get<std::uint64_t>();
        if (ok == 0) throw InputError("rank " + std::to_string(r) + ": " + in.rest());
        threads_[static_cast<std::size_t>(r)] = threads;
      }
    }
    FF_ASSERT(threads_.size() == static_cast<std::size_t>(ranks), "ClusterTrialExecutor: the workers' threads");
  }
  std::vector<sim::TrialOutcome> out(tasks.size());
  if (tasks.empty()) return out;
  const std::uint64_t generation = ++generation_;
  std::vector<int> free(static_cast<std::size_t>(ranks), 0);
  for (int r = 1; r < ranks; ++r) free[static_cast<std::size_t>(r)] = std::max(1, threads_[static_cast<std::size_t>(r)]);
  std::vector<std::vector<bool>> has(static_cast<std::size_t>(ranks), std::vector<bool>(models.size(), false));
  std::size_t lanes = 0;
  for (int r = 1; r < ranks; ++r) lanes += static_cast<std::size_t>(free[static_cast<std::size_t>(r)]);
  std::vector<std::size_t> task_models;
  for (const sim::TrialTask& t : tasks) task_models.push_back(t.model);
  TrialQueue queue(std::move(task_models), 4 * lanes);
  int busy = 0;
  const auto send_task = [&](int r) {
    const auto ri = static_cast<std::size_t>(r);
    const std::size_t i = queue.take(has[ri]);
    const sim::TrialTask& t = tasks[i];
    if (!has[ri][t.model]) {
      has[ri][t.model] = true;
      Out o;
      o.put(generation);
      o.put(static_cast<std::uint64_t>(t.model));
      put(o, models.at(t.model).inputs, models.at(t.model).physics);
      send(r, kTrialModel, o.b);
      counts_.bytes_sent += o.b.size();
      ++counts_.models_sent;
    }
    Out o;
    o.put(generation);
    o.put(static_cast<std::uint64_t>(i));
    o.put(static_cast<std::uint64_t>(t.model));
    put(o, t);
    send(r, kTrial, o.b);
    counts_.bytes_sent += o.b.size();
    --free[ri];
    ++busy;
  };
  // One task to each free thread in turn, the ranks taken round: every rank gets work at once.
  const auto dispatch = [&] {
    for (bool sent = true; sent && !queue.empty();) {
      sent = false;
      for (int r = 1; r < ranks && !queue.empty(); ++r) {
        if (free[static_cast<std::size_t>(r)] > 0) {
          send_task(r);
          sent = true;
        }
      }
    }
  };
  dispatch();
  while (busy > 0) {
    const Message m = receive(MPI_ANY_SOURCE);
    counts_.bytes_received += m.b.size();
    In in{m.b.data(), m.b.data() + m.b.size()};
    if (m.tag == kError) throw_worker_error(m);
    if (m.tag != kTrialResult) {
      throw std::runtime_error("cluster: rank " + std::to_string(m.source) + " sent an unexpected message");
    }
    const auto index = in.get<std::uint64_t>();
    if (index >= tasks.size()) throw std::runtime_error("cluster: a trial's index out of range");
    out[index] = get_outcome(in, tasks[index].grip_search);
    if (in.p != in.end) throw std::runtime_error("cluster: a trial's result has bytes left over");
    ++free[static_cast<std::size_t>(m.source)];
    --busy;
    ++counts_.tasks;
    if (finished) finished(index, out[index]);
    dispatch();
  }
  return out;
}

}  // namespace fingerforge::cluster
