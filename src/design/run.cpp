// A whole design run: load, reuse, compute, summarise, store (issue 4 items 4–6).
#include "fingerforge/design/run.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <numeric>
#include <thread>
#include <tuple>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "design/part_json.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/fields_json.hpp"
#include "fingerforge/core/io.hpp"
#include "fingerforge/core/random_stream.hpp"
#include "fingerforge/core/rules.hpp"
#include "fingerforge/core/version.hpp"
#include "fingerforge/store/store.hpp"

namespace fingerforge {

namespace fs = std::filesystem;
using nlohmann::json;

// Bump when a change to the search changes any stored row, so old rows are not reused.
inline constexpr int kRowsVersion = 1;
// Rows per chunk of θ held in memory before they are stored (at most 64 θ per chunk).
inline constexpr std::size_t kChunkRows = 1 << 16;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The cache key's hash: FNV-1a (core/rules.hpp) over doubles as their bytes and strings with
// their length first.
struct Fnv : Fnv1a64 {
  void bytes(const void* p, std::size_t n) { add(p, n); }
  void f64(double v) { add(&v, sizeof v); }
  void str(const std::string& s) {
    const std::uint64_t n = s.size();
    add(&n, sizeof n);
    add(s.data(), s.size());
  }
};

json opt_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

using design_detail::vec_json;

}  // namespace

json job_settings_json(const Job& job) {
  json j;
  auto section = [&]<class T>(const char* name, T Job::*m, const FieldInfo&) { j[name] = fields_to_json(job.*m); };
  Job::sections(section);
  // The values in force: the standard grasp's spacing, under physical an unset opening
  // bound is the Franka Hand's stroke, and an unset contact_check is the method's (SPEC §11.4).
  j["finger"]["d_f_max"] = job.finger.effective_d_f_max();
  // The further design parameters (issue 17 §1) only when away from the paper's finger, so that
  // the settings of a d_f-only run stay as they were.
  if (job.finger.offset == ParamSpace{0.0}) j["finger"].erase("offset");
  if (job.finger.tips_1 == ParamSpace{1.0}) j["finger"].erase("tips_1");
  if (job.finger.d_1.values.empty()) j["finger"].erase("d_1");
  j["gripper"]["opening"] = {{"min", opt_json(job.gripper.effective_opening_min(job.method))},
                             {"max", opt_json(job.gripper.effective_opening_max(job.method))}};
  // The robot model's hand (issue 18 §3) only when away from its defaults, so that the settings
  // of a run without it stay as they were.
  if (job.gripper.hand == GripperSettings::Hand{}) j["gripper"].erase("hand");
  j["quality"]["robustness"]["contact_check"] = job.quality.robustness.effective_contact_check(job.method);
  // θ solving (issue 17 §2) only when on, so that the settings of a run without it stay as they were.
  j["grasp_space"].erase("theta_solve");
  if (job.grasp_space.effective_theta_solve(job.method)) j["grasp_space"]["theta_solve"] = true;
  j["quality"]["weights"] = fields_to_json(job.quality.weights.effective(job.method));
  // The optimiser (issue 17 §3) only when it is not the grid, so that the settings of a grid run stay as they were.
  if (!job.optimiser.nlopt()) j.erase("optimiser");
  j["method"] = method_name(job.method);
  j["tessellation"] = {{"chordal_deflection", job.tessellation.chordal_deflection_mm},
                       {"angular_deflection", job.tessellation.angular_deflection_rad}};
  json parts = json::array();
  for (const PartSpec& p : job.parts) {
    json e{{"name", p.name}, {"file", p.file.string()}, {"units", unit_name(p.load.units)},
           {"up", up_axis_name(p.load.up)}, {"rotate_deg", vec_json(p.load.rotate_deg)},
           {"mass", p.mass_g}, {"friction", p.friction}};
    e["com"] = p.load.com_file ? vec_json(*p.load.com_file) : json(nullptr);
    if (p.load.scale != 1.0) e["scale"] = p.load.scale;  // only when given, so earlier settings stay as they were
    parts.push_back(e);
  }
  j["parts"] = parts;
  return j;
}

std::string part_cache_key(const PreparedPart& p, const Job& job, grasp::LpBackend lp) {
  Fnv f;
  f.str("fingerforge-rows");
  const int rv = kRowsVersion;
  f.bytes(&rv, sizeof rv);
  f.str(p.spec.name);
  hash_mesh(f, p.part.mesh_O);
  const PointCloud& cl = p.part.cloud_O;
  const std::uint64_t np = cl.points.size();
  f.bytes(&np, sizeof np);
  for (std::size_t i = 0; i < cl.points.size(); ++i) {
    f.bytes(cl.points[i].data(), 3 * sizeof(double));
    if (i < cl.normals.size()) f.bytes(cl.normals[i].data(), 3 * sizeof(double));
  }
  f.f64(job.finger.point_cloud_radius);
  // Every setting a row depends on (d_f, θ, y_o are in the row's own key).
  f.f64(job.grasp_space.depth);
  // h_t: the one value of a job that does not search it; a searched h_t is in each row's design key.
  if (job.finger.tip_depth.single()) f.f64(job.finger.tip_depth.front());
  else f.str("finger.tip_depth: per design");
  f.f64(job.finger.contact_tolerance);
  f.f64(job.finger.effective_d_f_max());
  f.f64(job.gripper.opening_min.value_or(-1));
  f.f64(job.gripper.opening_max.value_or(-1));
  const QualityWeights w = job.quality.weights.effective(job.method);
  for (double x : {w.fc, w.com, w.r, w.v}) f.f64(x);
  const RobustnessSettings& r = job.quality.robustness;
  f.f64(r.samples);
  f.f64(r.sigma_theta);
  f.f64(r.sigma_y);
  f.f64(r.alpha);
  f.bytes(&job.quality.seed, sizeof job.quality.seed);
  f.f64(p.spec.friction);
  f.str(std::string(grasp::to_string(lp)));
  if (job.method == Method::physical) {
    // Only physical rows depend on these, so paper rows keep the keys they always had.
    f.str("physical");
    f.f64(job.gripper.effective_opening_min(job.method).value_or(-1));
    f.f64(job.gripper.effective_opening_max(job.method).value_or(-1));
    f.f64(job.finger.shape.base_length);
    f.f64(job.finger.shape.tip_height);
    // The hold check (SPEC §11.3): rows of physical runs before it are keyed apart.
    f.str("hold");
    f.f64(job.gripper.force);
    f.f64(job.hold.load);
    f.f64(job.quality.gravity);
    f.f64(p.spec.mass_g);
    f.f64(job.baseline.cone_edges);
    f.f64(*w.hold);
  }
  // SPEC §11.4 changes Q_r, so rows of one value are never reused for the other; off (paper's
  // default, and every row stored before the setting existed) keeps the keys it always had.
  if (job.quality.robustness.effective_contact_check(job.method)) f.str("robustness.contact_check");
  // Solved poses (issue 17 §2) depend on the θ step (their window); off keeps the keys it had.
  if (job.grasp_space.effective_theta_solve(job.method)) {
    f.str("grasp_space.theta_solve");
    f.f64(job.grasp_space.theta.step);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(f.h));
  // A second, differently seeded pass halves the chance of a collision again.
  Fnv g = f;
  g.str("second");
  char hex2[17];
  std::snprintf(hex2, sizeof hex2, "%016llx", static_cast<unsigned long long>(g.h));
  return std::string(hex) + hex2;
}

namespace {

// Measured (docs/performance.md "Size of a run"): the peak resident memory of a run is a fixed
// part (the program, its libraries, the chunks of rows in flight: ~75–95 MB) and a part per pose
// evaluation: the feasible grasps' outcomes, ~160 bytes each (the outcome table keeps no byte per
// pose since issue 16), so 16 bytes covers a part feasible at a tenth of its poses; the store
// grows by about 16 bytes per evaluation (schema 5 and later, "The store").
constexpr double kMemoryBytesFixed = 100e6;
constexpr double kMemoryBytesPerEvaluation = 16.0;
constexpr double kStoreBytesPerEvaluation = 16.0;  // schema 5: 0.5–11 measured (docs/performance.md)

std::string grouped(std::uint64_t n) {
  std::string d = std::to_string(n), out;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (i > 0 && (d.size() - i) % 3 == 0) out += ',';
    out += d[i];
  }
  return out;
}

std::string bytes_text(double b) {
  char buf[32];
  if (b >= 1e9) std::snprintf(buf, sizeof buf, "%.1f GB", b / 1e9);
  else if (b >= 1e6) std::snprintf(buf, sizeof buf, "%.0f MB", b / 1e6);
  else std::snprintf(buf, sizeof buf, "%.0f kB", std::max(1.0, b / 1e3));
  return buf;
}

std::string count_of(std::uint64_t n, const char* one, const char* many) {
  return grouped(n) + " " + (n == 1 ? one : many);
}

}  // namespace

RunEstimate estimate_run(const Job& job) {
  RunEstimate e;
  e.parts = job.parts.size();
  // optimiser: nlopt evaluates at most max_evaluations designs (issue 17 §3).
  double nd = design_space_size(job.finger);
  if (job.optimiser.nlopt()) nd = static_cast<double>(job.optimiser.max_evaluations);
  e.designs = nd >= 1.8e19 ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(nd);
  // The ranges' sizes without building them (a range may hold 10^7 values).
  const auto count = [](const RangeSpec& r) {
    return static_cast<std::uint64_t>(std::floor((r.to - r.from) / r.step + 1e-9)) + 1;
  };
  e.poses = count(job.grasp_space.theta) * count(job.grasp_space.y_o);
  // In floating point first: parts × designs × poses may overflow 64 bits.
  const double n = static_cast<double>(e.parts) * nd * static_cast<double>(e.poses);
  e.evaluations = n >= 1.8e19 ? std::numeric_limits<std::uint64_t>::max() : e.parts * e.designs * e.poses;
  e.memory_bytes = kMemoryBytesFixed + n * kMemoryBytesPerEvaluation;
  e.store_bytes = n * kStoreBytesPerEvaluation;
  return e;
}

std::string estimate_text(const RunEstimate& e) {
  return count_of(e.parts, "part", "parts") + " × " + count_of(e.designs, "design", "designs") + " × " +
         count_of(e.poses, "pose", "poses") + " = " + count_of(e.evaluations, "pose evaluation", "pose evaluations") +
         " (about " + bytes_text(e.memory_bytes) + " of memory, " + bytes_text(e.store_bytes) + " of store)";
}

void ensure_output_dir(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  for (fs::path p = dir; !p.empty(); p = p.parent_path()) {
    if (fs::exists(p, ec) && !fs::is_directory(p, ec)) {
      throw InputError(dir.string() + ": cannot create the output folder: " + p.string() +
                       " exists and is not a folder");
    }
    if (p == p.parent_path()) break;
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(dir.string() + ": cannot create the output folder: " + ec.message());
  }
}

namespace {

store::PoseRow to_row(const PreparedPart& part, const FingerShape& shape, const std::string& design, double theta,
                      double y, const PoseOutcome& o) {
  store::PoseRow r;
  static_cast<PoseOutcome&>(r) = o;
  r.design = design;
  r.d_q = quantize6(shape.d_f);
  r.theta_q = quantize6(theta);
  r.y_q = quantize6(y);
  // The store keeps the contacts of the rows it keeps whole only (store::keeps_outcome).
  if (store::keeps_outcome(o.check)) {
    const auto c = pose_contacts(part, GraspPose{o.theta_at(theta), y}, shape, o);
    for (std::size_t i = 0; i < c.size(); ++i) r.contacts[i] = c[i];
    r.has_contacts = true;
  }
  return r;
}

json part_info_json(const PreparedPart& p) {
  json j = design_detail::part_numbers_json(p);
  j["format"] = format_name(p.part.format);
  j["triangles"] = p.part.mesh_O.triangles.size();
  const auto& sg = p.model->standard_grasp();
  j["standard_radius"] = sg ? json(sg->radius) : json(nullptr);
  return j;
}

json warnings_json(const Part& part) {
  json w = json::array();
  for (const Warning& x : part.warnings) w.push_back({{"code", x.code}, {"message", x.message}});
  return w;
}

}  // namespace

namespace {

// Refused before any work (issue 13): a grid that would outgrow the machine.
void refuse_oversized(const Job& job, const DesignRunOptions& options) {
  const RunEstimate estimate = estimate_run(job);
  if (estimate.evaluations > options.max_evaluations) {
    throw InputError((job.path.empty() ? std::string() : job.path.string() + ": ") +
                     (job.finger.beyond_d_f()
                          ? "grasp_space.theta × grasp_space.y_o × the design space (finger.d_f, tip_depth, offset, "
                            "tips_1, d_1) × parts: the job asks for "
                          : "grasp_space.theta × grasp_space.y_o × finger.d_f × parts: the job asks for ") +
                     estimate_text(estimate) + ", more than the limit of " + grouped(options.max_evaluations) +
                     (job.optimiser.nlopt() ? "; lower optimiser.max_evaluations, narrow grasp_space's ranges, or raise"
                                            : "; narrow those ranges, or raise") + std::string(" the limit with --max-poses ") + std::to_string(estimate.evaluations) +
                     " if the machine has the memory");
  }
}

// The run's results store, with a warning when it was migrated from an older schema.
std::unique_ptr<store::ResultsStore> open_store(DesignRun& run) {
  auto db = store::ResultsStore::open(run.db_path);
  if (db->migrated_from() != 0) {
    run.warnings.push_back({"store_migrated", run.db_path.string() + ": results store migrated from schema version " +
                                                  std::to_string(db->migrated_from()) + " to " +
                                                  std::to_string(store::kSchemaVersion) +
                                                  (db->migrated_from() < 5
                                                       ? " (its rows packed into a block per design and θ, in which a "
                                                         "rejected pose keeps its check; its runs and their results are "
                                                         "kept)"
                                                       : " (its blocks and ε keyed by the design's parameters beyond d_f "
                                                         "too, all of them the paper finger's; its runs and their "
                                                         "results are kept)")});
  }
  return db;
}

// The order in which to start loading the parts: the likely slowest first, so that a STEP or
// IGES part's transfer (one thread: XSTEP is serialised) overlaps the other parts' loading
// rather than starting after them (issue 16: the corpus nut's transfer waited for the block).
// CAD files first (tessellation is most of their time), then larger files first; ties and
// unreadable sizes keep the job's order. The order only schedules: each part fills its own
// slot, so the parts and the first error reported are the same in any order.
std::vector<std::size_t> load_order(const Job& job) {
  struct Cost {
    bool cad = false;
    std::uintmax_t bytes = 0;
  };
  std::vector<Cost> cost(job.parts.size());
  for (std::size_t i = 0; i < job.parts.size(); ++i) {
    const fs::path& f = job.parts[i].file;
    try {
      const FileFormat fmt = format_from_extension(f);
      cost[i].cad = fmt == FileFormat::step || fmt == FileFormat::iges;
    } catch (const InputError&) {
      // an unknown extension: prepare_part says so, in its slot
    }
    std::error_code ec;
    const std::uintmax_t n = fs::file_size(f, ec);
    cost[i].bytes = ec ? 0 : n;
  }
  std::vector<std::size_t> order(job.parts.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::tie(cost[a].cad, cost[a].bytes) > std::tie(cost[b].cad, cost[b].bytes);
  });
  return order;
}

// Every part loaded and prepared (in parallel, the likely slowest first; each slot is its
// own); the first error names the part.
void load_parts(DesignRun& run, const DesignRunOptions& options, tbb::task_arena& arena) {
  const Job& job = run.job;
  const auto t_load = Clock::now();
  run.parts.resize(job.parts.size());
  std::vector<std::string> errors(job.parts.size());
  std::atomic<std::size_t> loaded{0};
  const std::vector<std::size_t> order = load_order(job);
  arena.execute([&] {
    // One part per task, started in `order`.
    const auto load_one = [&](std::size_t i) {
      try {
        run.parts[i] = prepare_part(job.parts[i], job);
      } catch (const InputError& e) {
        errors[i] = "parts[" + std::to_string(i) + "] '" + job.parts[i].name + "': " + e.what();
      }
      if (options.progress) options.progress("load", ++loaded, job.parts.size());
    };
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, order.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t k = r.begin(); k != r.end(); ++k) load_one(order[k]);
        },
        tbb::simple_partitioner());
  });
  for (const std::string& e : errors) {
    if (!e.empty()) throw InputError((job.path.empty() ? std::string() : job.path.string() + ": ") + e);
  }
  run.times.load_s = seconds_since(t_load);
}

// The run's provenance, stored first so that even an interrupted run is recorded.
void begin_run(DesignRun& run, store::ResultsStore& db) {
  const Job& job = run.job;
  store::RunRecord rec;
  rec.started = store::utc_now();
  rec.version = kVersion;
  rec.git_revision = kGitRevision;
  rec.job_path = job.path.empty() ? std::string() : fs::absolute(job.path).lexically_normal().string();
  rec.settings_json = job_settings_json(job).dump();
  rec.seed = job.quality.seed;
  run.started = rec.started;
  run.run_id = db.begin_run(rec);
}

// Writes the search's batches of rows on a thread of its own, through its own connection to
// the store (WAL: the search reads what is stored while this writes), one transaction per
// batch and at most kPending batches behind: the search waits for the store only when it
// runs that far ahead. A run that is killed loses at most the batches in flight; one that
// fails (an exception) still writes what was queued. flush() waits for all and rethrows
// the writer's error.
class StoreWriter {
 public:
  explicit StoreWriter(const fs::path& db) : db_(store::ResultsStore::open(db)), thread_([this] { loop(); }) {}
  ~StoreWriter() {
    {
      std::lock_guard lk(m_);
      done_ = true;
    }
    ready_.notify_all();
    thread_.join();
  }
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  void push(std::int64_t part_id, std::vector<std::vector<store::PoseRow>> rows) {
    std::unique_lock lk(m_);
    space_.wait(lk, [&] { return queue_.size() < kPending || error_; });
    if (error_) std::rethrow_exception(error_);
    queue_.push_back({part_id, std::move(rows)});
    ready_.notify_one();
  }
  void flush() {
    std::unique_lock lk(m_);
    space_.wait(lk, [&] { return (queue_.empty() && !busy_) || error_; });
    if (error_) std::rethrow_exception(error_);
  }
  // The writer thread's own time in the store (beside the search).
  [[nodiscard]] double seconds() {
    std::lock_guard lk(m_);
    return busy_s_;
  }

 private:
  static constexpr std::size_t kPending = 2;
  struct Batch {
    std::int64_t part_id = 0;
    std::vector<std::vector<store::PoseRow>> rows;
  };
  void loop() {
    for (;;) {
      Batch b;
      {
        std::unique_lock lk(m_);
        ready_.wait(lk, [&] { return !queue_.empty() || done_; });
        if (queue_.empty()) return;
        b = std::move(queue_.front());
        queue_.pop_front();
        busy_ = true;
      }
      const auto t0 = Clock::now();
      std::exception_ptr error;
      try {
        std::vector<const store::PoseRow*> rows;
        for (const auto& v : b.rows) {
          for (const store::PoseRow& r : v) rows.push_back(&r);
        }
        db_->insert(b.part_id, std::move(rows));
      } catch (...) {
        error = std::current_exception();
      }
      {
        std::lock_guard lk(m_);
        busy_ = false;
        busy_s_ += seconds_since(t0);
        if (error && !error_) error_ = error;
      }
      space_.notify_all();
    }
  }

  std::unique_ptr<store::ResultsStore> db_;
  std::mutex m_;
  std::condition_variable ready_, space_;
  std::deque<Batch> queue_;
  bool busy_ = false, done_ = false;
  std::exception_ptr error_;
  double busy_s_ = 0.0;
  std::thread thread_;  // last: it starts once the rest is built
};

// The search through the results store. Per part, the grid in chunks of θ: what the store
// already has is reused, the rest computed in parallel and stored in one transaction per
// chunk, so that a run that is killed loses at most the chunk in flight, and memory holds one
// chunk's rows, not the grid's (issue 13): the outcome table keeps a byte per pose and the
// feasible grasps.
class StoredSearch {
 public:
  // Over r's designs: `designs`, or else the job's design space. `writer` stores the computed rows.
  StoredSearch(DesignRun& run, const DesignRunOptions& options, store::ResultsStore& db, tbb::task_arena& arena,
               SearchResult& r, StoreWriter& writer, const std::vector<Design>* designs = nullptr)
      : run_(run), job_(run.job), options_(options), db_(db), arena_(arena), r_(r),
        loop_(run.parts, run.job, options.lp, r, designs, options.keep_pose_checks), writer_(writer) {
    loop_.set_executor(options.executor);
    const PoseGrid& g = r_.grid;
    nd_ = r_.designs.size();
    ny_ = g.y_o.size();
    chunk_ = std::clamp<std::size_t>(kChunkRows / std::max<std::size_t>(1, nd_ * ny_), 1, 64);
    if (options.executor) {
      // A chunk is a barrier (its rows are stored before the next is read): give the other
      // ranks' lanes a task each at least, within 16 × the rows in flight of one process.
      const std::size_t most = std::max<std::size_t>(1, 16 * kChunkRows / std::max<std::size_t>(1, nd_ * ny_));
      chunk_ = std::max(chunk_, std::min(options.executor->lanes(), most));
    }
    for (std::size_t yi = 0; yi < ny_; ++yi) {
      y_index_.emplace(quantize6(g.y_o[yi]), yi);
      grid_y_q_.push_back(quantize6(g.y_o[yi]));
    }
    total_tasks_ = run.parts.size() * g.theta.size();
    shapes_ = design_shapes(job_.finger, r_.designs);
    for (const Design& d : r_.designs) keys_.push_back(design_key(d, job_.finger));
  }

  void run() {
    const std::size_t nt = r_.grid.theta.size();
    // Every part's record first: during the search this connection only reads, so it never
    // waits for the writer's transactions.
    if (ids_.empty()) {
      for (std::size_t pi = 0; pi < run_.parts.size(); ++pi) ids_.push_back(store_part(pi));
    }
    for (std::size_t pi = 0; pi < run_.parts.size(); ++pi) {
      const std::int64_t part_id = ids_[pi];
      for (std::size_t c0 = 0; c0 < nt; c0 += chunk_) {
        const std::vector<std::size_t> todo = reuse_stored(pi, part_id, c0, std::min(nt, c0 + chunk_));
        if (!todo.empty()) compute_and_store(pi, part_id, todo);
        if (options_.should_stop && options_.should_stop()) stop();
      }
    }
    loop_.add_counts(r_.stats);
  }

  // The time the store held the search back: its reads, and waiting for the writer.
  [[nodiscard]] double store_seconds() const { return store_s_; }
  // Waits until every computed row is stored (counted in store_seconds()).
  void flush() {
    const auto t0 = Clock::now();
    writer_.flush();
    store_s_ += seconds_since(t0);
  }
  [[nodiscard]] double writer_seconds() { return writer_.seconds(); }
  // Each (part, θ)'s memo, kept between the optimiser's searches (SearchLoop::set_memos).
  void set_memos(std::vector<ThetaMemo>* memos) { loop_.set_memos(memos); }
  // The parts' store ids: stored by the first run(), handed to the next search of the run.
  [[nodiscard]] const std::vector<std::int64_t>& part_ids() const { return ids_; }
  void set_part_ids(std::vector<std::int64_t> ids) { ids_ = std::move(ids); }

  // The ε earlier runs stored for these parts' poses of this grid (EpsilonCache).
  EpsilonCache stored_epsilons() {
    const auto t0 = Clock::now();
    EpsilonCache cache;
    const PoseGrid& g = r_.grid;
    std::map<std::pair<std::string, std::int64_t>, std::size_t> d_index;
    std::unordered_map<std::int64_t, std::size_t> t_index;
    for (std::size_t di = 0; di < nd_; ++di) d_index.emplace(std::pair(keys_[di], quantize6(r_.designs[di].d_f)), di);
    for (std::size_t ti = 0; ti < g.theta.size(); ++ti) t_index.emplace(quantize6(g.theta[ti]), ti);
    for (std::size_t pi = 0; pi < ids_.size(); ++pi) {
      const auto& eo = run_.parts[pi].model->epsilon_options();
      if (!eo) continue;
      for (const store::StoredEpsilon& e : db_.epsilons(ids_[pi], eo->cone_edges, eo->torque_scale)) {
        const auto d = d_index.find(std::pair(e.design, e.d_q));
        const auto t = t_index.find(e.theta_q);
        const auto y = y_index_.find(e.y_q);
        if (d == d_index.end() || t == t_index.end() || y == y_index_.end()) continue;  // another grid's
        cache.known.emplace(EpsilonCache::Key{pi, d->second, t->second * ny_ + y->second}, e.epsilon);
      }
    }
    store_s_ += seconds_since(t0);
    return cache;
  }
  // Stores the ε the summaries computed (after flush(), so the run's connection writes alone).
  void store_epsilons(const EpsilonCache& cache) {
    const auto t0 = Clock::now();
    const PoseGrid& g = r_.grid;
    std::vector<std::vector<store::StoredEpsilon>> per_part(ids_.size());
    for (const auto& [k, eps] : cache.computed) {
      per_part[k.part].push_back({quantize6(r_.designs[k.design].d_f), quantize6(g.theta_of(k.pose)),
                                  quantize6(g.y_o_of(k.pose)), eps, keys_[k.design]});
    }
    for (std::size_t pi = 0; pi < ids_.size(); ++pi) {
      const auto& eo = run_.parts[pi].model->epsilon_options();
      if (eo) db_.put_epsilons(ids_[pi], eo->cone_edges, eo->torque_scale, per_part[pi]);
    }
    store_s_ += seconds_since(t0);
  }

 private:
  // should_stop fired: what was computed is committed before the run unwinds, so that the
  // store holds every finished chunk (the run's record stays unfinished, as a killed run's).
  [[noreturn]] void stop() {
    flush();
    throw Interrupted("design run interrupted after " + std::to_string(done_.load()) + " of " +
                      std::to_string(total_tasks_) + " (part, θ) tasks; the computed rows are in " +
                      run_.db_path.string() + ", and a rerun on that store reuses them");
  }

  // Part pi's record (its cache key, info, warnings and section), linked to the run.
  std::int64_t store_part(std::size_t pi) {
    const PreparedPart& p = run_.parts[pi];
    const Job& job = job_;
    const DesignRunOptions& options = options_;
    const auto t0 = Clock::now();
    store::PartRecord pr;
    pr.cache_key = part_cache_key(p, job, options.lp);
    pr.name = p.spec.name;
    pr.file = p.spec.file.string();
    pr.info_json = part_info_json(p).dump();
    pr.warnings_json = warnings_json(p.part).dump();
    for (const SectionSegment& s : p.section.segments) pr.section.insert(pr.section.end(), {s.a.x(), s.a.y(), s.b.x(), s.b.y()});
    for (const BandPoint& b : p.band.points) pr.section.insert(pr.section.end(), {b.xy.x(), b.xy.y(), b.xy.x(), b.xy.y()});
    const std::int64_t id = db_.part_id(pr);
    db_.add_run_part(run_.run_id, id, static_cast<int>(pi));
    store_s_ += seconds_since(t0);
    return id;
  }

  // The θ of [c0, c1) whose rows the store has for every design and y_o go into the outcome
  // table; the others are returned, to be computed.
  std::vector<std::size_t> reuse_stored(std::size_t pi, std::int64_t part_id, std::size_t c0, std::size_t c1) {
    const PoseGrid& g = r_.grid;
    const std::size_t nd = nd_, ny = ny_, nc = c1 - c0;
    SearchResult& r = r_;
    // What the store has for these θ: slot (θ − c0, design, y_o).
    const auto t_read = Clock::now();
    std::unordered_map<std::int64_t, std::size_t> t_index;
    for (std::size_t ti = c0; ti < c1; ++ti) t_index.emplace(quantize6(g.theta[ti]), ti - c0);
    // The stored blocks (a check per pose, whole rows for the feasible ones), and for each the
    // place of every grid y_o in it (-1: not stored; the block may be another grid's).
    struct Found {
      store::PoseBlock block;
      std::vector<std::int32_t> at;   // grid y_o index → the block's pose
      std::vector<std::int32_t> row;  // the block's pose → its rich row, or -1
      bool whole = true;              // every grid y_o is there
    };
    std::vector<Found> stored;
    std::vector<std::int32_t> slot(nc * nd, -1);  // (θ − c0, design) → stored
    for (std::size_t di = 0; di < nd; ++di) {
      for (store::PoseBlock& b : db_.blocks(part_id, keys_[di], quantize6(r.designs[di].d_f), quantize6(g.theta[c0]),
                                            quantize6(g.theta[c1 - 1]))) {
        const auto t = t_index.find(b.theta_q);
        if (t == t_index.end()) continue;  // another grid's θ
        Found f;
        f.at.assign(ny, -1);
        if (b.y_q == grid_y_q_) {
          std::iota(f.at.begin(), f.at.end(), 0);
        } else {
          for (std::size_t i = 0; i < b.y_q.size(); ++i) {
            const auto y = y_index_.find(b.y_q[i]);
            if (y != y_index_.end()) f.at[y->second] = static_cast<std::int32_t>(i);
          }
          f.whole = std::find(f.at.begin(), f.at.end(), -1) == f.at.end();
        }
        f.row.assign(b.y_q.size(), -1);
        std::int32_t k = 0;
        for (std::size_t i = 0; i < b.y_q.size(); ++i) {
          if (store::keeps_outcome(b.check[i])) f.row[i] = k++;
        }
        f.block = std::move(b);
        slot[t->second * nd + di] = static_cast<std::int32_t>(stored.size());
        stored.push_back(std::move(f));
      }
    }
    std::vector<std::size_t> todo;
    std::vector<Check> checks(ny);
    for (std::size_t ti = c0; ti < c1; ++ti) {
      const std::int32_t* s = slot.data() + (ti - c0) * nd;
      bool all = true;
      for (std::size_t di = 0; di < nd && all; ++di) all = s[di] >= 0 && stored[static_cast<std::size_t>(s[di])].whole;
      if (!all) {
        todo.push_back(ti);
        continue;
      }
      for (std::size_t di = 0; di < nd; ++di) {
        const Found& f = stored[static_cast<std::size_t>(s[di])];
        std::vector<std::pair<std::uint32_t, PoseOutcome>> feasible;
        for (std::size_t yi = 0; yi < ny; ++yi) {
          const auto i = static_cast<std::size_t>(f.at[yi]);
          checks[yi] = f.block.check[i];
          if (checks[yi] == Check::feasible) {
            feasible.emplace_back(static_cast<std::uint32_t>(yi), f.block.rich[static_cast<std::size_t>(f.row[i])]);
          }
        }
        r.outcomes.set_row(pi, di, ti, checks.data(), std::move(feasible));
      }
      run_.reused_rows += nd * ny;
      if (options_.progress) options_.progress("search", ++done_, total_tasks_);
    }
    stored = {};
    store_s_ += seconds_since(t_read);
    return todo;
  }

  // The θ in todo, in parallel (each θ's rows into its own slot), then stored in key order.
  void compute_and_store(std::size_t pi, std::int64_t part_id, const std::vector<std::size_t>& todo) {
    const PoseGrid& g = r_.grid;
    const std::size_t nd = nd_, ny = ny_;
    const PreparedPart& p = run_.parts[pi];
    std::vector<std::vector<store::PoseRow>> computed(todo.size());
    std::vector<SearchTask> tasks;
    for (const std::size_t ti : todo) tasks.push_back({pi, ti});
    arena_.execute([&] {
      loop_.run(tasks, [&](std::size_t k, const std::vector<std::vector<PoseOutcome>>& slab) {
        const std::size_t ti = todo[k];
        computed[k].reserve(nd * ny);
        for (std::size_t di = 0; di < nd; ++di) {
          for (std::size_t yi = 0; yi < ny; ++yi) {
            computed[k].push_back(to_row(p, shapes_[di], keys_[di], g.theta[ti], g.y_o[yi], slab[di][yi]));
          }
        }
        if (options_.progress) options_.progress("search", ++done_, total_tasks_);
      });
    });
    const auto t0 = Clock::now();
    for (const auto& v : computed) run_.computed_rows += v.size();
    writer_.push(part_id, std::move(computed));  // the store puts them in key order
    store_s_ += seconds_since(t0);
  }

  DesignRun& run_;
  const Job& job_;
  const DesignRunOptions& options_;
  store::ResultsStore& db_;
  tbb::task_arena& arena_;
  SearchResult& r_;
  SearchLoop loop_;
  std::size_t nd_ = 0, ny_ = 0, chunk_ = 1, total_tasks_ = 0;
  std::unordered_map<std::int64_t, std::size_t> y_index_;
  std::vector<std::int64_t> grid_y_q_;  // the grid's y_o, quantised, in order
  std::vector<std::int64_t> ids_;       // the parts' store ids
  std::vector<FingerShape> shapes_;  // per design, built once
  std::vector<std::string> keys_;    // per design: its store key beyond d_f (design_key)
  std::atomic<std::size_t> done_{0};
  double store_s_ = 0.0;
  StoreWriter& writer_;
};

// optimiser: nlopt (issue 17 §3). Each design the optimiser asks for is one design's search
// through the store (rows reused or computed and stored, as a grid design's), scored by its
// summary; the run's result is then every evaluated design, in design-space order, with their
// rows copied from the evaluations. Returns the search over those designs (for ε and the store).
std::unique_ptr<StoredSearch> optimised_search(DesignRun& run, const DesignRunOptions& options, store::ResultsStore& db,
                                               tbb::task_arena& arena, StoreWriter& writer, double& store_s) {
  const Job& job = run.job;
  DesignRunOptions inner = options;
  inner.progress = {};  // progress by evaluations, below
  std::vector<SearchResult> evaluated;
  std::vector<std::int64_t> ids;
  // What each (part, θ) computes for every design, kept from one design's search to the next.
  std::vector<ThetaMemo> memos(run.parts.size() * make_grid(job.grasp_space).theta.size());
  SearchStats counts;
  const auto budget = static_cast<std::size_t>(job.optimiser.max_evaluations);
  auto evaluate = [&](const Design& d) {
    SearchResult& ev = evaluated.emplace_back();
    const std::vector<Design> one{d};
    StoredSearch s(run, inner, db, arena, ev, writer, &one);
    s.set_part_ids(ids);
    s.set_memos(&memos);
    s.run();
    if (ids.empty()) ids = s.part_ids();
    store_s += s.store_seconds();
    summarize_designs(run.parts, job, ev);
    const DesignSummary& sum = ev.summaries.front();
    DesignScore score{sum.feasible_for_set, sum.score, 0, run.parts.size()};
    for (const PartDesignSummary& p : sum.parts) {
      if (p.best) {
        ++score.feasible_parts;
      } else {
        score.progress += checks_progress(p.rejected, job.method, ev.outcomes.poses());
      }
    }
    counts.lp_solves += ev.stats.lp_solves;
    counts.line_queries += ev.stats.line_queries;
    counts.lp_numerical_trouble += ev.stats.lp_numerical_trouble;
    counts.theta_solve_tries += ev.stats.theta_solve_tries;
    counts.theta_solved += ev.stats.theta_solved;
    ev.summaries.clear();
    if (options.progress) options.progress("search", evaluated.size(), budget);
    return score;
  };
  run.optimiser = optimise_designs(job.finger, job.optimiser, evaluate);
  // The evaluated designs in design-space order (tips_1, d_1, offset, h_t, d_f).
  std::vector<std::size_t> order(evaluated.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto rank = [](const Design& d) { return std::tuple(d.tips_1, d.d_1, d.offset, d.tip_depth, d.d_f); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return rank(evaluated[a].designs.front()) < rank(evaluated[b].designs.front());
  });
  std::vector<Design> designs;
  for (const std::size_t i : order) designs.push_back(evaluated[i].designs.front());
  SearchResult& r = run.result;
  auto search = std::make_unique<StoredSearch>(run, inner, db, arena, r, writer, &designs);
  search->set_part_ids(ids);
  for (std::size_t k = 0; k < order.size(); ++k) {
    r.outcomes.copy_design(evaluated[order[k]].outcomes, 0, k);
    evaluated[order[k]] = SearchResult{};
  }
  r.stats.lp_solves = counts.lp_solves;
  r.stats.line_queries = counts.line_queries;
  r.stats.lp_numerical_trouble = counts.lp_numerical_trouble;
  r.stats.theta_solve_tries = counts.theta_solve_tries;
  r.stats.theta_solved = counts.theta_solved;
  return search;
}

}  // namespace

DesignRun run_design(const Job& job_in, const DesignRunOptions& options) {
  const auto t_start = Clock::now();
  DesignRun run;
  run.job = job_in;
  const Job& job = run.job;
  job.validate();
  refuse_oversized(job, options);
  ensure_output_dir(options.out_dir);
  run.db_path = options.db ? *options.db : options.out_dir / "fingerforge.db";
  run.out_dir = options.out_dir;
  const auto db = open_store(run);
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  load_parts(run, options, arena);
  if (options.should_stop && options.should_stop()) throw Interrupted("design run interrupted while loading the parts");
  if (options.executor) options.executor->begin(run.parts, job, options.lp);
  begin_run(run, *db);

  SearchResult& r = run.result;
  const auto t_search = Clock::now();
  StoreWriter writer(run.db_path);
  double store_s = 0.0;
  std::unique_ptr<StoredSearch> search;
  if (job.optimiser.nlopt()) {
    search = optimised_search(run, options, *db, arena, writer, store_s);
  } else {
    search = std::make_unique<StoredSearch>(run, options, *db, arena, r, writer);
    search->run();
  }
  EpsilonCache eps = search->stored_epsilons();
  arena.execute([&] { summarize(run.parts, job, r, options.lp, &eps); });
  search->flush();  // the last batches were written beside the summaries
  search->store_epsilons(eps);
  run.epsilons_computed = eps.computed.size();
  store_s += search->store_seconds();
  r.stats.poses = run.computed_rows;
  run.times.store_s = store_s;
  run.times.store_writer_s = search->writer_seconds();
  run.times.search_s = seconds_since(t_search) - store_s;
  r.stats.search_s = run.times.search_s;

  const auto t_out = Clock::now();
  const json result = result_json(run);
  if (options.write_outputs) {
    write_file(options.out_dir / "result.json", result.dump(2) + "\n");
    write_tables(run, options.out_dir);
  }
  run.times.output_s = seconds_since(t_out);
  const auto t_fin = Clock::now();
  db->finish_run(run.run_id, result.dump());
  run.times.store_s += seconds_since(t_fin);
  run.times.total_s = seconds_since(t_start);
  return run;
}


std::vector<Check> pose_checks(const DesignRun& run, std::size_t part, std::size_t design) {
  const SearchResult& r = run.result;
  const OutcomeTable& t = r.outcomes;
  FF_ASSERT(part < t.parts() && design < t.designs(), "a part and a design of the run");
  std::vector<Check> out(t.poses(), Check::no_contact);
  if (t.has_pose_checks()) {
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = t.check(part, design, k);
    return out;
  }
  if (!fs::exists(run.db_path)) {
    throw InputError(run.db_path.string() + ": the run's results store is gone, and with it every rejected pose's check");
  }
  const auto db = store::ResultsStore::open(run.db_path);
  const std::vector<std::int64_t> ids = db->run_parts(run.run_id);
  const std::string where = run.db_path.string() + ": run " + std::to_string(run.run_id);
  if (part >= ids.size()) throw InputError(where + " lists " + std::to_string(ids.size()) + " parts");
  const store::GridIndex grid(r.grid.theta, r.grid.y_o);
  const Design& d = r.designs[design];
  std::vector<char> found(out.size(), 0);
  for (const store::PoseBlock& b : db->blocks(ids[part], design_key(d, run.job.finger), quantize6(d.d_f),
                                              std::numeric_limits<std::int64_t>::min(),
                                              std::numeric_limits<std::int64_t>::max())) {
    grid.for_each_pose(b, [&](std::size_t i, std::size_t k) {  // another grid's θ or y_o: skipped
      if (k == store::GridIndex::npos) return;
      out[k] = b.check[i];
      found[k] = 1;
    });
  }
  const auto missing = static_cast<std::size_t>(std::count(found.begin(), found.end(), 0));
  if (missing > 0) {
    throw InputError(where + ": " + std::to_string(missing) + " of the " + std::to_string(out.size()) +
                     " poses of part " + std::to_string(part) + ", design " + std::to_string(design) +
                     " are not in the store");
  }
  return out;
}

}  // namespace fingerforge
