// design --verify: the trials, their reuse and the verified choice (pipeline/verify.hpp).
#include "fingerforge/pipeline/verify.hpp"

#include <nlohmann/json.hpp>

#include "fingerforge/core/error.hpp"

#ifdef FINGERFORGE_HAVE_SIM
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>

#include "fingerforge/core/io.hpp"
#include "fingerforge/core/rules.hpp"
#include "fingerforge/core/version.hpp"
#include "fingerforge/sim/executor.hpp"
#include "fingerforge/sim/model.hpp"
#include "fingerforge/sim/trial.hpp"
#include "fingerforge/sim/validate.hpp"
#include "fingerforge/store/store.hpp"
#endif

namespace fingerforge {

#ifdef FINGERFORGE_HAVE_SIM

namespace {

using nlohmann::json;

// Bump when a change to the simulator (src/sim: the model, the trial, the collision pieces)
// changes any trial's outcome, so that earlier runs' trials are not reused; as kRowsVersion
// does for the search's rows.
constexpr int kTrialsVersion = 1;

// What determines a trial, hashed (FNV-1a over doubles as bytes, strings with their length).
struct Key : Fnv1a64 {
  void f64(double v) { add(&v, sizeof v); }
  void str(const std::string& s) {
    const std::uint64_t n = s.size();
    add(&n, sizeof n);
    add(s.data(), s.size());
  }
  [[nodiscard]] std::string hex() const {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
    return b;
  }
};

// The part as the simulator sees it: its mesh, mass, µ and contact plane.
Key part_key(const PreparedPart& p) {
  Key k;
  k.str("fingerforge-verify-part");
  k.add(&kTrialsVersion, sizeof kTrialsVersion);
  k.str(kVersion);
  hash_mesh(k, p.part.mesh_O);
  k.f64(p.spec.mass_g);
  k.f64(p.spec.friction);
  k.f64(p.z_c);
  return k;
}

// The fingers' geometry of one design.
void add_shape(Key& k, const FingerShape& s) {
  for (double x : {s.d_f, s.tip_depth, s.tip_radius, s.tip_height, s.base_length, s.base_width, s.base_height}) k.f64(x);
  for (const auto& row : s.tips) {
    const std::uint64_t n = row.size();
    k.add(&n, sizeof n);
    for (const Tip& t : row) {
      k.f64(t.offset);
      k.f64(t.depth);
    }
  }
}

// Every trial of the store's earlier runs, newest first: key → the grasp's outcome (from a run's
// verify.json, or the checkpoint of one that did not finish it).
std::map<std::string, VerifiedGrasp> stored_trials(const store::ResultsStore& db, std::int64_t before_run) {
  std::map<std::string, VerifiedGrasp> out;
  for (std::int64_t id = before_run - 1; id >= 1; --id) {
    auto text = db.attachment(id, kVerifyFile);
    if (!text) text = db.attachment(id, kVerifyPartialFile);
    if (!text) continue;
    json j;
    try {
      j = json::parse(*text);
      if (j.value("schema", 0) != kVerifySchema) continue;
      for (const json& d : j.at("verification").at("designs")) {
        for (const json& p : d.at("parts")) {
          for (const json& g : p.at("grasps")) {
            if (!g.at("simulated").get<bool>()) continue;
            VerifiedGrasp v;
            v.simulated = true;
            v.held = g.at("held").get<bool>();
            v.failed_phase = g.at("failed_phase").is_null() ? std::string() : g.at("failed_phase").get<std::string>();
            v.slip_mm = g.at("slip_mm").get<double>();
            v.rotation_deg = g.at("rotation_deg").get<double>();
            v.tip_contacts = g.at("tip_contacts").get<int>();
            if (g.contains("every_tip_bore") && g.at("every_tip_bore").is_boolean()) {
              v.every_tip_bore = g.at("every_tip_bore").get<bool>();
            }
            out.emplace(g.at("key").get<std::string>(), v);  // the newest run's first
          }
        }
      }
    } catch (const json::exception&) {
      continue;  // an unreadable attachment is not a cache
    }
  }
  return out;
}

// The checkpoint of the trials simulated so far (kVerifyPartialFile), in the shape of
// verify.json's grasps that stored_trials reads. add() may be called from any thread.
class Checkpoint {
 public:
  Checkpoint(store::ResultsStore& db, std::int64_t run_id) : db_(db), run_id_(run_id) {}
  void add(const VerifiedGrasp& g) {
    const std::lock_guard lock(mu_);
    grasps_.push_back({{"key", g.key},
                       {"simulated", true},
                       {"held", g.held},
                       {"failed_phase", g.failed_phase.empty() ? json(nullptr) : json(g.failed_phase)},
                       {"slip_mm", g.slip_mm},
                       {"rotation_deg", g.rotation_deg},
                       {"tip_contacts", g.tip_contacts},
                       {"every_tip_bore", g.every_tip_bore ? json(*g.every_tip_bore) : json(nullptr)}});
    const std::size_t n = grasps_.size();
    if (n >= std::max<std::size_t>(8, written_ + written_ / 4) ||
        std::chrono::steady_clock::now() - last_ > std::chrono::seconds(30)) {
      write_locked();
    }
  }
  void write() {
    const std::lock_guard lock(mu_);
    if (grasps_.size() > written_) write_locked();
  }

 private:
  void write_locked() {
    const json j{{"schema", kVerifySchema},
                 {"partial", true},
                 {"verification", {{"designs", json::array({{{"parts", json::array({{{"grasps", grasps_}}})}}})}}}};
    db_.put_attachment(run_id_, kVerifyPartialFile, j.dump());
    written_ = grasps_.size();
    last_ = std::chrono::steady_clock::now();
  }
  store::ResultsStore& db_;
  const std::int64_t run_id_;
  std::mutex mu_;
  json grasps_ = json::array();
  std::size_t written_ = 0;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

const Verification* verify_run(DesignRun& run, const VerifyOptions& options) {
  options.settings.validate("verify");
  if (options.cycles && *options.cycles < 0) {
    throw InputError("verify.cycles: expected a whole number ≥ 0, found " + std::to_string(*options.cycles));
  }
  if (!run.result.chosen) return nullptr;
  const Job& job = run.job;
  std::vector<std::string> names;
  for (const PreparedPart& p : run.parts) names.push_back(p.spec.name);
  Verification v = plan_verification(run.result, names, options.settings);
  for (VerifiedDesign& d : v.designs) d.label = design_label(d.params, run.job.finger);

  // validate's protocol at the run's gripper.force and hold.load (SPEC §11.1, §11.3).
  sim::ValidationSettings vs;
  vs.physics.grip_force = job.gripper.force;
  vs.trial.load = job.hold.load;
  if (options.cycles) vs.trial.cycles = *options.cycles;
  vs.validate("verify");
  v.grip_force = vs.physics.grip_force;
  v.load = vs.trial.load;
  v.cycles = vs.trial.cycles;
  const std::string settings_text = sim::settings_json(vs).dump();

  // Every (design, part) to simulate on, and every grasp's key.
  struct Slot {
    std::size_t d = 0, p = 0;              // into v.designs, and the part
    FingerShape shape;
    std::optional<sim::SimPart> part;
    std::unique_ptr<sim::SimModel> model;
  };
  // A task per simulated grasp: its slot and grasp, the trial through sim::TrialTask.
  std::vector<Slot> slots;
  struct Task {
    std::size_t slot = 0, grasp = 0;
  };
  std::vector<Task> tasks;
  std::vector<sim::TrialTask> trials;
  const auto db = store::ResultsStore::open(run.db_path);
  const std::map<std::string, VerifiedGrasp> stored = stored_trials(*db, run.run_id);
  std::vector<Key> part_keys;
  for (const PreparedPart& p : run.parts) part_keys.push_back(part_key(p));
  for (std::size_t d = 0; d < v.designs.size(); ++d) {
    VerifiedDesign& vd = v.designs[d];
    const FingerShape shape = finger_shape(job.finger, vd.params);
    for (std::size_t pi = 0; pi < run.parts.size(); ++pi) {
      const PreparedPart& pp = run.parts[pi];
      VerifiedPart& part = vd.parts[pi];
      if (pp.is_cloud()) {
        part.skipped = "a point cloud: it has no volume to simulate";
        continue;
      }
      Slot slot{d, pi, shape, std::nullopt, nullptr};
      bool needed = false;
      for (std::size_t gi = 0; gi < part.grasps.size(); ++gi) {
        VerifiedGrasp& g = part.grasps[gi];
        Key k = part_keys[pi];
        k.str("design");
        add_shape(k, shape);
        k.str("pose");
        k.f64(g.theta);
        k.f64(g.y_o);
        k.str(settings_text);
        g.key = k.hex();
        ++v.trials;
        if (const auto it = stored.find(g.key); it != stored.end()) {
          const std::string key = g.key;
          const std::size_t pose = g.pose;
          const double theta = g.theta, y_o = g.y_o, q_net = g.q_net;
          g = it->second;
          g.key = key;
          g.pose = pose;
          g.theta = theta;
          g.y_o = y_o;
          g.q_net = q_net;
          g.reused = true;
          ++v.reused;
          continue;
        }
        const GraspPose pose{g.theta, g.y_o};
        const std::vector<Contact> c = pose_contacts(pp, pose, shape, run.result.outcomes.at(pi, vd.design, g.pose));
        tasks.push_back({slots.size(), gi});
        sim::TrialTask t;
        t.model = slots.size();
        t.pose = pose;
        t.load_point_O = sim::farthest_point(pp.part.mesh_O, std::span<const Contact>(c)).p_O;
        t.trial = vs.trial;
        trials.push_back(std::move(t));
        needed = true;
      }
      if (needed) slots.push_back(std::move(slot));
    }
  }
  v.simulated = tasks.size();

  // The models, in parallel, then the trials through the options' executor (this process's
  // threads when none).
  std::vector<sim::TrialModel> models(slots.size());
  std::atomic<std::size_t> done{0};
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, slots.size(), [&](std::size_t i) {
      Slot& s = slots[i];
      const PreparedPart& pp = run.parts[s.p];
      sim::TrialModel& m = models[i];
      m.inputs = sim::SimPartInputs{.name = pp.spec.name,
                                    .mesh_O = pp.part.mesh_O,
                                    .mass_g = pp.spec.mass_g,
                                    .friction = pp.spec.friction,
                                    .inertia_per_density = pp.part.mass.inertia_per_density,
                                    .volume_mm3 = pp.part.mass.volume,
                                    .z_c = pp.z_c,
                                    .fingers = s.shape,
                                    .collision = vs.collision};
      m.physics = vs.physics;
      s.part = sim::make_sim_part(m.inputs);
      s.model = std::make_unique<sim::SimModel>(*s.part, s.shape, vs.physics);
      m.part = &*s.part;
      m.model = s.model.get();
    });
  });
  // Each trial's outcome into its grasp as it comes in, and into the checkpoint.
  const auto apply = [&](std::size_t i, const sim::TrialResult& r) -> VerifiedGrasp& {
    const Task& t = tasks[i];
    const Slot& s = slots[t.slot];
    VerifiedGrasp& g = v.designs[s.d].parts[s.p].grasps[t.grasp];
    g.simulated = true;
    g.held = r.success;
    g.failed_phase = r.failed_phase;
    g.slip_mm = r.max.slip_mm;
    g.rotation_deg = r.max.rotation_deg;
    g.tip_contacts = r.tip_contacts;
    g.every_tip_bore = sim::every_tip_bears(r.held.contacts, r.held.finger_tips);
    return g;
  };
  Checkpoint checkpoint(*db, run.run_id);
  const auto finished = [&](std::size_t i, const sim::TrialOutcome& o) {
    checkpoint.add(apply(i, o.trial));
    const std::size_t n = ++done;
    if (options.progress) options.progress(n, trials.size());
  };
  try {
    // (each outcome went into its grasp through `finished`)
    (void)(options.executor ? options.executor->run(models, trials, finished)
                                : sim::run_here(models, trials, options.threads, finished));
  } catch (...) {
    checkpoint.write();  // what came in is kept for the next run
    throw;
  }

  choose_verified(v);
  run.verification = std::move(v);
  arena.execute([&] { set_chosen(run.parts, job, run.result, run.verification->chosen, options.lp); });

  // The run's outputs follow the verified choice; the trials are stored with it.
  const json result = result_json(run);
  if (options.write_file) {
    write_file(run.out_dir / "result.json", result.dump(2) + "\n");
    write_tables(run, run.out_dir);
  }
  db->finish_run(run.run_id, result.dump());
  const json vj{{"schema", kVerifySchema},
                {"fingerforge", kVersion},
                {"run_id", run.run_id},
                {"settings", {{"verify", result.at("verify").at("settings")}, {"sim", sim::settings_json(vs)}}},
                {"verification", result.at("verify")}};
  const std::string text = vj.dump(2) + "\n";
  if (options.write_file) write_file(run.out_dir / kVerifyFile, text);
  db->put_attachment(run.run_id, kVerifyFile, text);
  db->remove_attachment(run.run_id, kVerifyPartialFile);
  return &*run.verification;
}

#else

const Verification* verify_run(DesignRun& run, const VerifyOptions&) {
  throw InputError("--verify: this fingerforge was built without MuJoCo and CGAL; install libmujoco-dev and "
                   "libcgal-dev and rebuild (the design results are in " + run.out_dir.string() + ")");
}

#endif

}  // namespace fingerforge
