// Physics validation of a design run (docs/validation.md).
#include "fingerforge/sim/validate.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "fingerforge/core/design_json.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/io.hpp"
#include "fingerforge/core/fields_json.hpp"
#include "fingerforge/core/random_stream.hpp"
#include "fingerforge/core/rules.hpp"
#include "fingerforge/core/settings.hpp"
#include "fingerforge/core/text.hpp"
#include "fingerforge/core/version.hpp"
#include "fingerforge/design/job.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/design/search.hpp"
#include "fingerforge/grasp/epsilon.hpp"
#include "fingerforge/grasp/quality.hpp"
#include "fingerforge/part/part.hpp"
#include "fingerforge/sim/executor.hpp"
#include "fingerforge/sim/statistics.hpp"
#include "fingerforge/store/store.hpp"

namespace fingerforge::sim {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

json read_json_file(const fs::path& path) {
  const std::string text = read_file(path, "the result.json of a design run");
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": not valid JSON: " + e.what());
  }
}

// The readers of result.json: an InputError naming the file, the place and the key, never
// nlohmann's own message.
const json& field(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError(where + ": missing key \"" + key + "\"");
  return j[key];
}

const json& item(const json& a, std::size_t i, const std::string& where) {
  if (!a.is_array() || i >= a.size()) {
    throw InputError(where + ": missing item " + std::to_string(i) + " (expected a list of at least " +
                     std::to_string(i + 1) + ")");
  }
  return a[i];
}

double number(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_number()) throw InputError(where + ": \"" + key + "\": expected a number, found " + v.dump());
  return v.get<double>();
}

std::string text(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_string()) throw InputError(where + ": \"" + key + "\": expected a text value, found " + v.dump());
  return v.get<std::string>();
}

Vec3 vec3(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number()) {
    throw InputError(where + ": expected [x, y, z], found " + j.dump());
  }
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

Vec3 vec3(const json& j, const char* key, const std::string& where) {
  return vec3(field(j, key, where), where + ": \"" + key + "\"");
}

LoadOptions load_options(const json& spec, const json& settings, const std::string& where) {
  LoadOptions o;
  o.units = parse_unit(text(spec, "units", where), where + ".units");
  o.units_given = true;
  o.up = parse_up_axis(text(spec, "up", where), where + ".up");
  o.rotate_deg = vec3(spec, "rotate_deg", where);
  // Written into the settings only when it is not 1.
  if (spec.contains("scale")) o.scale = number(spec, "scale", where);
  if (spec.contains("com") && !spec["com"].is_null()) o.com_file = vec3(spec, "com", where);
  if (settings.contains("tessellation")) {
    const json& t = settings["tessellation"];
    const std::string tw = where + ": settings.tessellation";
    if (t.contains("chordal_deflection")) o.read.chordal_deflection_mm = number(t, "chordal_deflection", tw);
    if (t.contains("angular_deflection")) o.read.angular_deflection_rad = number(t, "angular_deflection", tw);
  }
  return o;
}


// What a trial's held contacts give the hold LP (SPEC §11.3 on the contacts MuJoCo made, each
// with its torsion; docs/validation.md "Trials against the hold LP"): the weight and the load at
// the grasp's load point.
struct HoldContext {
  double mass_g = 0.0, gravity = 9.81, load_n = 0.0;
  Vec3 load_point_O = Vec3::Zero();
};

// The least-force search's try nearest F_req (ties to the lower force): the grasp at the force
// F_req is about. nullptr without tries or F_req.
const GripForceTry* try_nearest(const GripForceResult& search, double f_req) {
  const GripForceTry* near = nullptr;
  if (!std::isfinite(f_req)) return near;
  for (const GripForceTry& t : search.tries) {
    const double d = std::abs(t.force - f_req);
    if (near == nullptr || d < std::abs(near->force - f_req) || (d == std::abs(near->force - f_req) && t.force < near->force)) {
      near = &t;
    }
  }
  return near;
}

json contacts_json(const ContactSet& s, const HoldContext& h, grasp::HoldSolver& lp) {
  int tips = 0, plates = 0;
  std::array<int, 2> per_finger{};
  for (const TrialContact& c : s.contacts) {
    ++(c.plate ? plates : tips);
    if (!c.plate) ++per_finger[static_cast<std::size_t>(c.finger - 1)];
  }
  const auto bearing = tips_bearing(s.contacts, s.finger_tips);
  const auto forces = tip_normal_forces(s.contacts, s.finger_tips);
  json j{{"at", s.at.empty() ? json(nullptr) : json(s.at)},
         {"tips", tips},
         {"tips_per_finger", {per_finger[0], per_finger[1]}},
         {"tips_bearing", {bearing[0], bearing[1]}},
         {"tip_normal_forces", {forces[0], forces[1]}},
         {"plates", plates},
         {"f_req", nullptr}};
  bool on1 = false, on2 = false;
  for (const TrialContact& c : s.contacts) (c.finger == 1 ? on1 : on2) = true;
  if (!on1 || !on2) return j;  // a finger without a contact: no grasp to hold with
  grasp::HoldResult res;
  if (lp.solve(hold_request_of(s, h.mass_g, h.gravity, h.load_n, h.load_point_O), res) == grasp::LpStatus::optimal &&
      std::isfinite(res.f_req)) {
    j["f_req"] = res.f_req;
  }
  return j;
}

json held_contacts_json(const TrialResult& r, const HoldContext& h, grasp::HoldSolver& lp) {
  return contacts_json(r.held, h, lp);
}

json trial_json(const TrialResult& r, const HoldContext& h, grasp::HoldSolver& lp) {
  json cycles = json::array();
  for (const Drift& d : r.cycles) cycles.push_back({{"slip_mm", d.slip_mm}, {"rotation_deg", d.rotation_deg}});
  return {{"success", r.success},
          {"failed_phase", r.failed_phase.empty() ? json(nullptr) : json(r.failed_phase)},
          {"lost", r.lost},
          {"unstable", r.unstable},
          {"slip_mm", r.max.slip_mm},
          {"rotation_deg", r.max.rotation_deg},
          {"cycles", cycles},
          {"load", {{"slip_mm", r.load.slip_mm}, {"rotation_deg", r.load.rotation_deg}}},
          {"at_rest", r.at_rest},
          {"rest_motion", {{"slip_mm", r.rest_motion.slip_mm}, {"rotation_deg", r.rest_motion.rotation_deg}}},
          {"tip_contacts", r.tip_contacts},
          {"apex_s", {r.apex_s[0], r.apex_s[1]}},
          {"grip_shift_mm", r.grip_shift_mm},
          {"grip_turn_deg", r.grip_turn_deg},
          {"plate_contact", r.plate_contact},
          {"penetration_mm", r.penetration_mm},
          {"held_contacts", held_contacts_json(r, h, lp)},
          {"rest_contacts", contacts_json(r.rest_contacts, h, lp)},
          {"simulated_s", r.simulated_s}};
}

// Competition ranks (1 = best; equal values share the better rank), rounded to 9 decimals.
std::vector<int> ranks(const std::vector<double>& v) {
  std::vector<int> r(v.size(), 1);
  auto q = [](double x) { return round9(x); };
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = 0; j < v.size(); ++j)
      if (q(v[j]) > q(v[i])) ++r[i];
  return r;
}

struct Agreement {
  int concordant = 0, discordant = 0, tied = 0;
};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

bool inside_folder(const fs::path& path, const fs::path& dir) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  const fs::path d = fs::weakly_canonical(fs::absolute(dir), ec);
  const fs::path rel = p.lexically_relative(d);
  return !rel.empty() && rel.is_relative() && *rel.begin() != "..";
}

}  // namespace

// The share of a grasp's k + 1 trials that held: the simulated score the measures are
// ranked against.
double sim_score(const GraspValidation& g) {
  return (static_cast<double>(g.nominal.success) + g.perturbed_successes) /
         (1.0 + static_cast<double>(g.perturbed.size()));
}

fs::path find_run_store(const fs::path& result_dir, const json& provenance, const std::optional<fs::path>& db) {
  if (db) {
    if (!fs::exists(*db)) throw InputError(db->string() + ": no results store there (--db)");
    return *db;
  }
  const std::string where = (result_dir / "result.json").string();
  const std::string recorded = provenance.is_object() ? provenance.value("db", std::string()) : std::string();
  const std::string recorded_abs =
      provenance.is_object() ? provenance.value("db_absolute", std::string()) : std::string();
  std::vector<fs::path> candidates;
  if (!recorded_abs.empty()) {
    // provenance.db is relative to result.json's folder when the store was inside it.
    if (!recorded.empty()) candidates.push_back(fs::path(recorded).is_relative() ? result_dir / recorded : fs::path(recorded));
    candidates.push_back(recorded_abs);
  } else {
    // Written before provenance.db_absolute: provenance.db was relative to the folder the
    // design ran in, unknown here. The store is then the one beside result.json.
    candidates.push_back(result_dir / "fingerforge.db");
    if (!recorded.empty() && fs::path(recorded).is_absolute()) candidates.push_back(recorded);
  }
  std::error_code ec;
  for (const fs::path& c : candidates) {
    if (!fs::is_regular_file(c, ec)) continue;
    if (!inside_folder(c, result_dir)) {
      throw InputError(where + ": its results store " + c.string() + " is outside the result folder " +
                       result_dir.string() + " (a copied or moved folder, or a design run with --db); validating "
                       "would add to that store, so name it with --db to use it, or copy the store into the folder");
    }
    return c;
  }
  std::string looked;
  for (const fs::path& c : candidates) looked += (looked.empty() ? "" : ", ") + c.string();
  throw InputError(where + ": no results store for its run (looked for " + looked + "); name it with --db");
}

void check_store_holds_run(const store::ResultsStore& store, std::int64_t run_id, const fs::path& result_dir,
                           const json& settings, const json& parts) {
  const std::string both = " (result folder " + result_dir.string() + ", results store " + store.path().string() + ")";
  const auto run = store.run(run_id);
  if (!run) {
    throw InputError(store.path().string() + ": has no run " + std::to_string(run_id) + ", which " +
                     (result_dir / "result.json").string() + " names: the store is not this run's" + both +
                     "; name the run's store with --db");
  }
  json stored;
  try {
    stored = json::parse(run->settings_json);
  } catch (const json::exception&) {
    stored = nullptr;
  }
  if (stored != settings) {
    throw InputError("run " + std::to_string(run_id) + " in " + store.path().string() +
                     " is not the run in " + result_dir.string() + ": its job settings differ from result.json's" +
                     both + "; name the run's store with --db");
  }
  std::vector<std::string> names;
  for (const std::int64_t id : store.run_parts(run_id)) {
    const auto p = store.part(id);
    names.push_back(p ? p->name : std::string("?"));
  }
  std::vector<std::string> expected;
  for (const json& p : parts) expected.push_back(p.value("name", std::string()));
  if (names != expected) {
    const auto list = [](const std::vector<std::string>& v) {
      std::string s;
      for (const std::string& n : v) s += (s.empty() ? "" : ", ") + n;
      return "[" + s + "]";
    };
    throw InputError("run " + std::to_string(run_id) + " in " + store.path().string() + " is not the run in " +
                     result_dir.string() + ": its parts are " + list(names) + ", result.json's " + list(expected) +
                     both + "; name the run's store with --db");
  }
}

void ValidationSettings::validate(const std::string& f) const {
  physics.validate(f + ".physics");
  trial.validate(f + ".trial");
  collision.validate(f + ".collision");
  if (samples && *samples < 0) throw InputError(f + ".samples: expected ≥ 0, found " + std::to_string(*samples));
  if (grip_force && !(std::isfinite(*grip_force) && *grip_force > 0)) {
    throw InputError(f + ".grip_force: expected a value > 0 (N per finger), found " + fmt("%g", *grip_force));
  }
  if (load && !(std::isfinite(*load) && *load >= 0)) {
    throw InputError(f + ".load: expected a value ≥ 0 (N), found " + fmt("%g", *load));
  }
  grip_force_search.validate(f + ".grip_force_search");
  if (sample < 0) throw InputError(f + ".sample: expected a number of grasps ≥ 0, found " + std::to_string(sample));
  if (bootstrap_resamples < 1) {
    throw InputError(f + ".bootstrap_resamples: expected ≥ 1, found " + std::to_string(bootstrap_resamples));
  }
}

json settings_json(const ValidationSettings& s) {
  const PhysicsSettings& p = s.physics;
  const TrialSettings& t = s.trial;
  const CollisionSettings& c = s.collision;
  return {{"physics",
           {{"grip_force", p.grip_force},
            {"finger_mass", p.finger_mass},
            {"closing_speed", p.closing_speed},
            {"finger_damping", p.damping()},
            {"finger_servo_gain", p.finger_servo_gain},
            {"hand_mass", p.hand_mass},
            {"timestep", p.timestep},
            {"held_step_factor", p.held_step_factor},
            {"contact_time_constant", p.contact_time_constant},
            {"contact_damping_ratio", p.contact_damping_ratio},
            {"contact_dmin", p.contact_dmin},
            {"contact_dmax", p.contact_dmax},
            {"contact_width", p.contact_width},
            {"friction_impedance_ratio", p.friction_impedance_ratio},
            {"noslip_iterations", p.noslip_iterations},
            {"solver_iterations", p.solver_iterations},
            {"table_friction", p.table_friction},
            {"friction", p.friction ? json(*p.friction) : json(nullptr)},
            {"tip_torsion", p.tip_torsion ? json(*p.tip_torsion) : json(nullptr)},
            {"gravity", p.gravity}}},
          {"trial",
           {{"cycles", t.cycles},
            {"lift", t.lift},
            {"carry", t.carry},
            {"max_acceleration", t.max_acceleration},
            {"approach_height", t.approach_height},
            {"clearance", t.clearance},
            {"settle_time", t.settle_time},
            {"release_time", t.release_time},
            {"load", t.load},
            {"load_time", t.load_time},
            {"load_ramp", t.load_ramp},
            {"slip_limit", t.slip_limit},
            {"rotation_limit", t.rotation_limit},
            {"rest_window", t.rest_window},
            {"rest_slip", t.rest_slip},
            {"rest_rotation", t.rest_rotation},
            {"settle_factor", t.settle_factor},
            {"lost_factor", t.lost_factor}}},
          {"collision",
           {{"max_slab", c.decomposition.max_slab},
            {"min_slab", c.decomposition.min_slab},
            {"max_slabs", c.decomposition.max_slabs},
            {"dent_tolerance", c.decomposition.dent_tolerance},
            {"band_margin", c.band_margin},
            {"tip_slab", c.tip_slab},
            {"hull_directions", c.hull_directions}}},
          {"samples", s.samples ? json(*s.samples) : json(nullptr)},
          {"chosen_only", s.chosen_only},
          {"find_grip_force", s.find_grip_force},
          {"grip_force_search",
           {{"min", s.grip_force_search.min},
            {"max", s.grip_force_search.max},
            {"tolerance", s.grip_force_search.tolerance},
            {"first_step", s.grip_force_search.first_step}}},
          {"sample", s.sample},
          {"sample_seed", s.sample_seed ? json(*s.sample_seed) : json(nullptr)},
          {"bootstrap_resamples", s.bootstrap_resamples}};
}

namespace {

// What validate_run reads of the run once: result.json, the run's store and settings, and
// the chosen design.
struct RunInputs {
  json result;
  std::string where;  // result.json's path, for messages
  const json* settings = nullptr;
  std::unique_ptr<store::ResultsStore> store;
  std::vector<std::int64_t> part_ids;
  std::uint64_t seed = 0;
  double sigma_theta = 0, sigma_y = 0;
  FingerShape fingers;
  Design chosen;            // the chosen design's parameters (issue 17 §1)
  std::string design_key;   // … and its store key beyond d_f
  GripperSettings gripper;  // the job's (its force is the trials' unless overridden)
  HoldSettings hold;        // the job's (its load is the load phase's unless overridden)
  double d_f_max = 0;
  BaselineSettings baseline;
  std::size_t design = 0;  // the chosen design's index in result.json's designs
  Job job;                 // the run's job settings, for Q_r both ways and F_req (design/search.hpp)
};

// The run's job as result.json's settings record it (job_settings_json): its sections, its
// method (a run from before the key: paper) and its parts; the part files are as recorded.
Job job_of_run(const json& settings, const std::string& where) {
  Job job;
  const std::string sw = where + ": settings";
  (void)field(settings, "quality", sw);
  (void)field(settings, "finger", sw);
  auto section = [&]<class T>(const char* name, T Job::*m, const FieldInfo&) {
    if (settings.contains(name) && !settings[name].is_null()) fields_from_json(settings[name], job.*m, sw + "." + name);
  };
  Job::sections(section);
  // θ solving is recorded only when on (job_settings_json): absent, the run did not solve.
  if (!job.grasp_space.theta_solve) job.grasp_space.theta_solve = false;
  const std::string method = settings.contains("method") ? text(settings, "method", sw) : std::string("paper");
  const auto m = parse_method(method);
  if (!m) throw InputError(sw + ".method: expected paper or physical, found " + method);
  job.method = *m;
  const json& parts = field(settings, "parts", sw);
  for (std::size_t j = 0; j < parts.size(); ++j) {
    const std::string pw = sw + ".parts[" + std::to_string(j) + "]";
    const json& p = parts[j];
    PartSpec spec;
    spec.name = text(p, "name", pw);
    spec.file = text(p, "file", pw);
    spec.load = load_options(p, settings, pw);
    spec.mass_g = number(p, "mass", pw);
    spec.friction = number(p, "friction", pw);
    job.parts.push_back(std::move(spec));
  }
  return job;
}

RunInputs read_run(const fs::path& result_dir, const ValidationOptions& options, ValidationResult& out) {
  const ValidationSettings& vs = options.settings;
  RunInputs in;
  const fs::path result_path = result_dir / "result.json";
  in.result = read_json_file(result_path);
  const json& result = in.result;
  const std::string& where = in.where = result_path.string();
  const json& chosen = field(result, "chosen", where);
  if (chosen.is_null()) {
    throw InputError(where + ": the run chose no fingertip design (" + result.value("why_none", std::string("")) +
                     "), so there is nothing to validate");
  }
  const double d_f = number(chosen, "d_f", where + ": chosen");
  const json& settings = *(in.settings = &field(result, "settings", where));
  const json& prov = field(result, "provenance", where);
  out.d_f = d_f;
  const json& stored_run_id = field(prov, "run_id", where + ": provenance");
  if (!stored_run_id.is_number_integer()) {
    throw InputError(where + ": provenance: \"run_id\": expected a whole number, found " + stored_run_id.dump());
  }
  out.run_id = options.run_id.value_or(stored_run_id.get<std::int64_t>());
  out.db = find_run_store(result_dir, prov, options.db);
  in.store = store::ResultsStore::open(out.db);
  check_store_holds_run(*in.store, out.run_id, result_dir, settings, field(result, "parts", where));
  in.part_ids = in.store->run_parts(out.run_id);

  // The run's settings, read through their field lists (core/fields_json.hpp).
  in.job = job_of_run(settings, where);
  const fingerforge::QualitySettings& quality = in.job.quality;  // (grasp::QualityModelSettings is the measures' own)
  in.seed = quality.seed;
  in.sigma_theta = quality.robustness.sigma_theta;
  in.sigma_y = quality.robustness.sigma_y;
  out.samples = vs.samples.value_or(quality.robustness.samples);
  const FingerSettings& finger = in.job.finger;
  // A run that searched beyond d_f names the chosen design's parameters (issue 17 §1); one that
  // did not has the job's one value of each.
  in.chosen = design_of(finger, d_f);
  if (const auto it = chosen.find("design"); it != chosen.end()) in.chosen = design_from_json(*it, where + ": chosen.design");
  in.design_key = design_key(in.chosen, finger);
  in.fingers = finger_shape(finger, in.chosen);
  in.d_f_max = finger.effective_d_f_max();
  in.baseline = in.job.baseline;
  // A run from before SPEC §11.1 has no gripper section: its default is the gripper's; one from
  // before SPEC §11.3 has no hold section: the paper's 5 N (job_of_run keeps the defaults).
  in.gripper = in.job.gripper;
  in.hold = in.job.hold;

  const json& parts_info = field(result, "parts", where);
  const json& designs = field(result, "designs", where);
  in.design = designs.size();
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const std::string w = where + ": designs[" + std::to_string(i) + "]";
    const double design_d_f = number(designs[i], "d_f", w);
    const auto it = designs[i].find("design");
    if (it == designs[i].end() ? quantize6(design_d_f) == quantize6(d_f) : design_from_json(*it, w + ".design") == in.chosen) {
      in.design = i;
    }
  }
  if (in.design == designs.size()) {
    throw InputError(where + ": the chosen d_f = " + fmt("%g", d_f) + " mm is not among the designs");
  }
  if (in.part_ids.size() != parts_info.size()) {
    throw InputError(out.db.string() + ": run " + std::to_string(out.run_id) + " has " +
                     std::to_string(in.part_ids.size()) + " parts, " + where + " has " +
                     std::to_string(parts_info.size()));
  }
  return in;
}

// Part j: loaded again and checked against the run, its collision model, and the grasps to
// try (chosen, best ε, worst) with their perturbed poses; `unique` gets the indices of the
// grasps that are simulated (a repeated pose is not). Returns the part's SimPart, or none
// for a part that is skipped.
std::optional<SimPart> prepare_part(const RunInputs& in, const ValidationOptions& options, std::size_t j,
                                    const std::vector<GraspPose>& samples, ValidationResult& out,
                                    std::vector<std::size_t>& unique, SimPartInputs& inputs) {
  const ValidationSettings& vs = options.settings;
  const json& result = in.result;
  const json& settings = *in.settings;
  const std::string& where = in.where;
  const json& parts_info = field(result, "parts", where);
  const json& part_specs = field(settings, "parts", where + ": settings");
  const json& designs = field(result, "designs", where);
  const json& comparison = result.contains("comparison") ? result["comparison"] : json(nullptr);
  const std::size_t di = in.design;
  const double d_f = out.d_f;
  const FingerShape& fingers = in.fingers;
  std::optional<SimPart> sim_part;
  const json& info = parts_info[j];
  const std::string pw = where + ": parts[" + std::to_string(j) + "]";
  PartValidation& pv = out.parts[j];
  pv.name = text(info, "name", pw);
  const json& spec = item(part_specs, j, where + ": settings.parts");
  const fs::path file = text(spec, "file", pw);
  Part part = load_part(file, load_options(spec, settings, pw));
  if (part.is_point_cloud) {
    pv.skipped = "a point cloud: it has no volume to simulate";
    return sim_part;
  }
  const double vol = number(info, "volume", pw);
  const json& bbox = field(info, "bbox", pw);
  const Vec3 bmin = vec3(bbox, "min", pw + ".bbox"), bmax = vec3(bbox, "max", pw + ".bbox");
  if (std::abs(part.mass.volume - vol) > 1e-6 * std::abs(vol) ||
      (part.bbox_O.min - bmin).cwiseAbs().maxCoeff() > 1e-6 || (part.bbox_O.max - bmax).cwiseAbs().maxCoeff() > 1e-6) {
    throw InputError(file.string() + ": part " + pv.name + " changed since run " + std::to_string(out.run_id) +
                     " (volume " + fmt("%.6f", part.mass.volume) + " mm³, the run had " + fmt("%.6f", vol) +
                     "); run the design again");
  }
  const double mu = number(info, "friction", pw);
  inputs = SimPartInputs{.name = pv.name,
                         .mesh_O = part.mesh_O,
                         .mass_g = number(info, "mass", pw),
                         .friction = mu,
                         .inertia_per_density = part.mass.inertia_per_density,
                         .volume_mm3 = part.mass.volume,
                         .z_c = number(info, "z_c", pw),
                         .fingers = fingers,
                         .collision = vs.collision};
  sim_part = make_sim_part(inputs);
  pv.collision = sim_part->collision;
  pv.prisms = pv.collision.prisms.size();
  pv.slabs = pv.collision.slab_bounds.empty() ? 0 : pv.collision.slab_bounds.size() - 1;

  // The store's rows of the chosen design: measures and contacts of any pose.
  std::map<std::pair<std::int64_t, std::int64_t>, store::PoseRow> rows;
  const std::int64_t dq = quantize6(d_f);
  // Keyed by the θ the pose was evaluated at (a solved θ under grasp_space.theta_solve), as
  // result.json names it.
  for (store::PoseRow& r : in.store->rows(in.part_ids[j], in.design_key, dq, std::numeric_limits<std::int64_t>::min(),
                                          std::numeric_limits<std::int64_t>::max())) {
    rows.emplace(std::make_pair(r.solved_theta ? quantize6(*r.solved_theta) : r.theta_q, r.y_q), r);
  }
  grasp::QualityModelSettings qs;
  qs.mu = mu;
  const Vec3 ext = vec3(bbox, "extents", pw + ".bbox");
  qs.bbox = Vec2(ext.x(), ext.y());
  qs.d_f_max = in.d_f_max;
  qs.cone_edges = in.baseline.cone_edges;
  if (in.baseline.torque_scale) {
    qs.torque_scale = *in.baseline.torque_scale;
  }
  const grasp::QualityModel qmodel(qs);
  // The part as the design search saw it, for Q_r both ways and (under paper) F_req: prepared as
  // under physical, which adds the finger sweep and the load points to what paper needs.
  Job prep_job = in.job;
  prep_job.method = Method::physical;
  const fingerforge::PreparedPart prepared = fingerforge::prepare_part(in.job.parts.at(j), std::move(part), prep_job);
  SearchWorkspace ws;

  const std::string dw = where + ": designs[" + std::to_string(di) + "].parts[" + std::to_string(j) + "]";
  const json& dp = item(field(designs[di], "parts", where + ": designs[" + std::to_string(di) + "]"), j, dw);
  std::vector<std::pair<std::string, GraspPose>> wanted;
  auto want = [&](const char* role, const json& g) {
    wanted.emplace_back(role, GraspPose{number(g, "theta", dw + ": " + role), number(g, "y_o", dw + ": " + role)});
  };
  // The grasp to use: after design --verify the verified one (result.json verify.parts[j], the
  // best by Q_net of the top grasps that held), else the chosen design's best by Q_net.
  const json* verified = nullptr;
  if (result.contains("chosen") && result["chosen"].is_object() && result["chosen"].value("by", "") == "verify" &&
      result.contains("verify") && result["verify"].is_object()) {
    const json& vp = field(result["verify"], "parts", where + ": verify");
    const json& e = item(vp, j, where + ": verify.parts");
    if (e.contains("theta") && e["theta"].is_number()) verified = &e;
  }
  if (verified) {
    want("chosen", *verified);
  } else if (!field(dp, "best", dw).is_null()) {
    want("chosen", dp["best"]);
  }
  if (!vs.chosen_only) {
    if (comparison.is_object() && comparison.contains("parts") && j < comparison["parts"].size()) {
      const std::string cw = where + ": comparison.parts[" + std::to_string(j) + "]";
      const json& be = field(comparison["parts"][j], "by_epsilon", cw);
      if (be.is_array() && !be.empty()) want("best_epsilon", be[0]);
    }
    if (!field(dp, "worst", dw).is_null()) want("worst", dp["worst"]);
  }
  for (const GraspPose& pose : samples) wanted.emplace_back("sample", pose);
  const bool paper = in.job.method == Method::paper;
  for (const auto& [role, pose] : wanted) {
    GraspValidation gv;
    gv.role = role;
    gv.pose = pose;
    const auto it = rows.find({quantize6(gv.pose.theta), quantize6(gv.pose.y_o)});
    if (it == rows.end() || !it->second.has_contacts) {
      throw InputError(out.db.string() + ": run " + std::to_string(out.run_id) + " has no stored pose θ = " +
                       fmt("%g", gv.pose.theta) + ", y_o = " + fmt("%g", gv.pose.y_o) + " for part " + pv.name);
    }
    const store::PoseRow& row = it->second;
    gv.q_net = row.m.q_net;
    gv.q_r = row.m.q_r;
    GraspMeasures& m = gv.measures;
    m.q_fc = row.m.q_fc;
    m.q_com = row.m.q_com;
    m.q_v = row.m.q_v;
    m.q_r_lines = fingerforge::robustness(prepared, in.job, gv.pose, fingers, ws, false);
    m.q_r_contact_check = fingerforge::robustness(prepared, in.job, gv.pose, fingers, ws, true);
    m.q_net_paper = fingerforge::q_net(QualityWeights{}, m.q_fc, m.q_com, m.q_r_lines, m.q_v, 0.0);
    // F_req and Q_hold (SPEC §11.3): stored under physical, computed here under paper.
    // The row's three or four contacts (finger 1's tips first; four: a 2 + 2 finger, issue 17 §1).
    const std::size_t nc = row.n_contacts;
    const std::span<const Contact> rc(row.contacts.data(), nc);
    const grasp::ContactSet three{row.contacts[0], row.contacts[1], row.contacts[2]};
    m.f_req = paper ? fingerforge::hold_force(prepared, in.job, gv.pose.x_g(), three, ws) : row.m.f_req;  // paper: 3
    m.q_hold = paper ? std::clamp(1.0 - m.f_req / in.gripper.force, 0.0, 1.0) : row.m.q_hold;
    if (!std::isfinite(m.q_hold)) m.q_hold = 0.0;
    {
      grasp::HoldRequest req;
      const double torsion = tip_torsion_mm(*sim_part, fingers, vs.physics);
      for (std::size_t c = 0; c < nc; ++c) req.contacts.push_back({rc[c], c + 2 < nc ? 1 : 2, torsion});
      req.x_g = gv.pose.x_g();
      req.mu = vs.physics.friction.value_or(mu);
      req.cone_edges = 64;
      const Vec3 lp = farthest_point(sim_part->mesh_O, rc).p_O;
      req.external = grasp::weight_and_load(sim_part->mass_g, vs.physics.gravity, vs.trial.load, lp);
      grasp::HoldResult hr;
      m.f_req_sim_model = ws.hold->solve(req, hr) == grasp::LpStatus::optimal ? hr.f_req
                                                                               : std::numeric_limits<double>::infinity();
      // The same with the close's split of each two-tip finger's squeeze (hold_after_close).
      m.tip_stiffness = tip_stiffness_n_per_mm(vs.physics, sim_part->mass_g);
      grasp::CloseHoldResult cr;
      m.f_req_close = grasp::hold_after_close(*ws.hold, req, m.tip_stiffness, cr) == grasp::LpStatus::optimal
                          ? cr.hold.f_req
                          : std::numeric_limits<double>::infinity();
      m.tip_gap_mm = cr.gap_mm;
      m.every_tip_bears_from = m.tip_stiffness * std::max(cr.gap_mm[0], cr.gap_mm[1]);
      m.friction_angle_deg = std::atan(req.mu) * 180.0 / std::numbers::pi;
    }
    for (std::size_t c = 0; c < nc; ++c) {
      const Vec3 push = (c + 2 < nc ? 1.0 : -1.0) * gv.pose.x_g();
      const double cosine = std::clamp(rc[c].n_O.dot(push), -1.0, 1.0);
      m.obliquity_deg = std::max(m.obliquity_deg, std::acos(cosine) * 180.0 / std::numbers::pi);
    }
    grasp::EpsilonResult er;
    const grasp::ContactSet4 four{row.contacts[0], row.contacts[1], row.contacts[2], row.contacts[3]};
    if (qmodel.epsilon_options() &&
        (nc == 4 ? grasp::ferrari_canny(four, mu, *qmodel.epsilon_options(), er)
                 : grasp::ferrari_canny(three, mu, *qmodel.epsilon_options(), er)) == grasp::EpsilonStatus::ok) {
      gv.epsilon = er.epsilon;
    }
    gv.load_point = farthest_point(sim_part->mesh_O, rc);
    for (std::size_t e = 0; e < pv.grasps.size(); ++e) {
      const GraspValidation& earlier = pv.grasps[e];
      if (gv.same_as.empty() && earlier.same_as.empty() && quantize6(earlier.pose.theta) == quantize6(gv.pose.theta) &&
          quantize6(earlier.pose.y_o) == quantize6(gv.pose.y_o)) {
        gv.same_as = earlier.role;
        gv.same_index = e;
      }
    }
    if (gv.same_as.empty()) unique.push_back(pv.grasps.size());
    const std::uint64_t key = pose_key(in.seed, fnv1a64(pv.name), gv.pose.theta, gv.pose.y_o);
    for (int k = 0; k < out.samples; ++k) {
      const PoseDraw draw = pose_draw(key, static_cast<std::uint64_t>(k), in.sigma_theta, in.sigma_y);
      PerturbedTrial pt;
      pt.d_theta = draw.d_theta;
      pt.d_y = draw.d_y;
      pt.pose = {gv.pose.theta + draw.d_theta, gv.pose.y_o + draw.d_y};
      gv.perturbed.push_back(pt);
    }
    pv.grasps.push_back(std::move(gv));
  }
  return sim_part;
}

// The models, in parallel, then every trial and then the grip-force searches through the
// options' executor (this process's threads when none); the models are returned for the
// summary (their geoms) and --write-mjcf.
std::vector<std::unique_ptr<SimModel>> run_trials(const RunInputs& in, const ValidationOptions& options,
                                                  const std::vector<std::optional<SimPart>>& sim_parts,
                                                  std::vector<SimPartInputs> inputs,
                                                  const std::vector<std::vector<std::size_t>>& unique,
                                                  ValidationResult& out) {
  const ValidationSettings& vs = options.settings;
  const FingerShape& fingers = in.fingers;
  const std::size_t np = sim_parts.size();
  struct Slot {
    std::size_t part, grasp;
    int trial;  // 0: nominal; k ≥ 1: perturbed draw k − 1
  };
  std::vector<Slot> slots;
  std::vector<TrialTask> tasks;
  for (std::size_t j = 0; j < np; ++j) {
    for (std::size_t g : unique[j]) {
      const GraspValidation& gv = out.parts[j].grasps[g];
      for (int t = 0; t <= out.samples; ++t) {
        slots.push_back({j, g, t});
        TrialTask task;
        task.model = j;
        task.pose = t == 0 ? gv.pose : gv.perturbed[static_cast<std::size_t>(t - 1)].pose;
        task.load_point_O = gv.load_point.p_O;
        task.trial = vs.trial;
        tasks.push_back(std::move(task));
      }
    }
  }
  // The grip-force searches: one per simulated grasp, after its trials (its nominal trial is a
  // known point of the bracket).
  std::vector<std::pair<std::size_t, std::size_t>> searches;
  if (vs.find_grip_force) {
    for (std::size_t j = 0; j < np; ++j)
      for (std::size_t g : unique[j]) searches.emplace_back(j, g);
  }
  const std::size_t total = tasks.size() + searches.size();
  std::vector<std::unique_ptr<SimModel>> models(np);
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, np, [&](std::size_t j) {
      if (!sim_parts[j]) return;
      const auto t0 = std::chrono::steady_clock::now();
      models[j] = std::make_unique<SimModel>(*sim_parts[j], fingers, vs.physics);
      out.parts[j].model_seconds = seconds_since(t0);
    });
  });
  std::vector<TrialModel> trial_models(np);
  for (std::size_t j = 0; j < np; ++j) {
    trial_models[j] = TrialModel{std::move(inputs[j]), vs.physics, sim_parts[j] ? &*sim_parts[j] : nullptr, models[j].get()};
  }
  std::atomic<std::size_t> done{0};
  const auto finished = [&](std::size_t, const TrialOutcome&) {
    const std::size_t n = ++done;
    if (options.progress) options.progress(n, total);
  };
  const auto run = [&](const std::vector<TrialTask>& t) {
    return options.executor ? options.executor->run(trial_models, t, finished)
                            : run_here(trial_models, t, options.threads, finished);
  };
  const std::vector<TrialOutcome> trials = run(tasks);
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const Slot& t = slots[i];
    GraspValidation& g = out.parts[t.part].grasps[t.grasp];
    (t.trial == 0 ? g.nominal : g.perturbed[static_cast<std::size_t>(t.trial - 1)].result) = trials[i].trial;
    g.seconds += trials[i].seconds;
  }
  std::vector<TrialTask> search_tasks;
  for (const auto& [j, gi] : searches) {
    const GraspValidation& g = out.parts[j].grasps[gi];
    TrialTask task;
    task.model = j;
    task.pose = g.pose;
    task.load_point_O = g.load_point.p_O;
    task.trial = vs.trial;
    task.grip_search = true;
    task.search = vs.grip_force_search;
    // Start from the hold LP's answer when it has one (SPEC §11.3).
    if (std::isfinite(g.measures.f_req) && g.measures.f_req > 0) task.search.start = g.measures.f_req;
    task.known = {{vs.physics.grip_force, g.nominal.success}};
    task.known_rest = {{vs.physics.grip_force, g.nominal.at_rest}};
    search_tasks.push_back(std::move(task));
  }
  const std::vector<TrialOutcome> found = search_tasks.empty() ? std::vector<TrialOutcome>{} : run(search_tasks);
  for (std::size_t i = 0; i < searches.size(); ++i) {
    GraspValidation& g = out.parts[searches[i].first].grasps[searches[i].second];
    g.grip_force = found[i].grip;
    g.seconds += found[i].seconds;
  }
  if (options.mjcf_dir) {
    std::error_code ec;
    fs::create_directories(*options.mjcf_dir, ec);
    if (ec) throw InputError(options.mjcf_dir->string() + ": cannot create the folder for --write-mjcf: " + ec.message());
    for (std::size_t j = 0; j < np; ++j) {
      if (!models[j]) continue;
      const fs::path file = *options.mjcf_dir / (out.parts[j].name + ".xml");
      write_file(file, models[j]->mjcf());
    }
  }

  return models;
}

// Part j's entry of validation.json, with its grasps' ranks over its distinct grasps; the
// pairs of grasps go into `agreement` and the nominal holds into `held`.
json part_summary_json(PartValidation& pv, const SimModel* model, const std::optional<SimPart>& sim_part,
                       const ValidationSettings& vs, std::map<std::string, Agreement>& agreement, std::map<std::string, std::pair<int, int>>& held) {
  if (model) pv.geoms = model->geoms();
  for (GraspValidation& g : pv.grasps) {
    if (!g.same_as.empty()) {
      const GraspValidation& e = pv.grasps[g.same_index];
      g.nominal = e.nominal;
      g.perturbed = e.perturbed;
      g.grip_force = e.grip_force;
    }
    g.perturbed_successes = 0;
    for (const PerturbedTrial& pt : g.perturbed) g.perturbed_successes += pt.result.success ? 1 : 0;
    g.sim_robustness = g.perturbed.empty() ? 0.0 : static_cast<double>(g.perturbed_successes) / g.perturbed.size();
    auto& h = held[g.role];
    h.first += g.nominal.success ? 1 : 0;
    h.second += 1;
  }
  json pj{{"name", pv.name}, {"skipped", pv.skipped.empty() ? json(nullptr) : json(pv.skipped)}};
  if (!pv.skipped.empty()) return pj;
  pj["collision"] = {{"band", {pv.collision.z_lo, pv.collision.z_hi}},
                     {"slab_bounds", pv.collision.slab_bounds},
                     {"slabs", pv.slabs},
                     {"prisms", pv.prisms},
                     {"geoms", pv.geoms},
                     {"fallback_hulls", pv.collision.fallback_hulls},
                     {"open_chains", pv.collision.open_chains},
                     {"dropped_slivers", pv.collision.dropped_slivers},
                     {"hull_points", sim_part->hull_points.size()}};
  if (model) pj["tip_torsion_mm"] = tip_torsion_mm(model->part(), model->fingers(), model->physics());
  // Ranks over the part's distinct grasps.
  std::vector<const GraspValidation*> distinct;
  std::vector<std::size_t> place(pv.grasps.size(), 0);  // each grasp's index in `distinct`
  for (std::size_t i = 0; i < pv.grasps.size(); ++i) {
    const GraspValidation& g = pv.grasps[i];
    place[i] = g.same_as.empty() ? distinct.size() : place[g.same_index];
    if (g.same_as.empty()) distinct.push_back(&g);
  }
  std::vector<double> qn, qr, eps, sim;
  for (const GraspValidation* g : distinct) {
    qn.push_back(g->q_net);
    qr.push_back(g->q_r);
    eps.push_back(g->epsilon);
    sim.push_back(sim_score(*g));
  }
  const std::vector<int> rq = ranks(qn), rr = ranks(qr), re = ranks(eps), rs = ranks(sim);
  auto agree = [&](const char* name, const std::vector<double>& m) {
    Agreement& a = agreement[name];
    for (std::size_t x = 0; x < m.size(); ++x) {
      for (std::size_t y = x + 1; y < m.size(); ++y) {
        const long dm = round9(m[x]) - round9(m[y]);
        const long ds = round9(sim[x]) - round9(sim[y]);
        if (dm == 0 || ds == 0) {
          ++a.tied;
        } else if ((dm > 0) == (ds > 0)) {
          ++a.concordant;
        } else {
          ++a.discordant;
        }
      }
    }
  };
  agree("q_net", qn);
  agree("q_r", qr);
  agree("epsilon", eps);
  json grasps = json::array();
  const std::unique_ptr<grasp::HoldSolver> lp = grasp::make_hold_solver();
  for (std::size_t gi = 0; gi < pv.grasps.size(); ++gi) {
    const GraspValidation& g = pv.grasps[gi];
    const GraspMeasures& m = g.measures;
    const HoldContext hc{sim_part->mass_g, vs.physics.gravity, vs.trial.load, g.load_point.p_O};
    json gj{{"role", g.role},
            {"same_as", g.same_as.empty() ? json(nullptr) : json(g.same_as)},
            {"theta", g.pose.theta},
            {"y_o", g.pose.y_o},
            {"q_net", g.q_net},
            {"q_r", g.q_r},
            {"epsilon", g.epsilon},
            {"measures",
             {{"q_fc", m.q_fc},
              {"q_com", m.q_com},
              {"q_r_lines", m.q_r_lines},
              {"q_r_contact_check", m.q_r_contact_check},
              {"q_v", m.q_v},
              {"q_net_paper", m.q_net_paper},
              {"f_req", std::isfinite(m.f_req) ? json(m.f_req) : json(nullptr)},
              {"q_hold", m.q_hold},
              {"f_req_sim_model", std::isfinite(m.f_req_sim_model) ? json(m.f_req_sim_model) : json(nullptr)},
              {"f_req_close", std::isfinite(m.f_req_close) ? json(m.f_req_close) : json(nullptr)},
              {"tip_gap_mm", json::array({m.tip_gap_mm[0], m.tip_gap_mm[1]})},
              {"tip_stiffness", m.tip_stiffness},
              {"every_tip_bears_from", m.every_tip_bears_from},
              {"obliquity_deg", m.obliquity_deg},
              {"friction_angle_deg", m.friction_angle_deg}}},
            {"load_point", {g.load_point.p_O.x(), g.load_point.p_O.y(), g.load_point.p_O.z()}},
            {"load_distance", g.load_point.distance},
            {"every_tip_bore", every_tip_bears(g.nominal.held.contacts, g.nominal.held.finger_tips)},
            {"nominal", trial_json(g.nominal, hc, *lp)},
            {"perturbed_successes", g.perturbed_successes},
            {"sim_robustness", g.sim_robustness},
            {"sim_score", sim_score(g)}};
    json pert = json::array();
    for (const PerturbedTrial& pt : g.perturbed) {
      json tj = trial_json(pt.result, hc, *lp);
      tj["d_theta"] = pt.d_theta;
      tj["d_y"] = pt.d_y;
      tj["theta"] = pt.pose.theta;
      tj["y_o"] = pt.pose.y_o;
      pert.push_back(tj);
    }
    gj["perturbed"] = pert;
    gj["least_holding_force"] = g.grip_force && g.grip_force->least ? json(*g.grip_force->least) : json(nullptr);
    gj["least_resting_force"] = g.grip_force && g.grip_force->rest_least ? json(*g.grip_force->rest_least) : json(nullptr);
    if (g.grip_force) {
      json tries = json::array();
      for (const GripForceTry& t : g.grip_force->tries) {
        tries.push_back({{"force", t.force},
                         {"success", t.result.success},
                         {"failed_phase", t.result.failed_phase.empty() ? json(nullptr) : json(t.result.failed_phase)},
                         {"slip_mm", t.result.max.slip_mm},
                         {"rotation_deg", t.result.max.rotation_deg},
                         {"at_rest", t.result.at_rest},
                         {"rest_motion", {{"slip_mm", t.result.rest_motion.slip_mm},
                                          {"rotation_deg", t.result.rest_motion.rotation_deg}}},
                         {"tip_contacts", t.result.tip_contacts},
                         {"held_contacts", held_contacts_json(t.result, hc, *lp)},
                         {"rest_contacts", contacts_json(t.result.rest_contacts, hc, *lp)}});
      }
      // The grasp at F_req: the search's try nearest it (ties to the lower force). Did its close
      // bear on every tip, as F_req assumes?
      const GripForceTry* near = try_nearest(*g.grip_force, m.f_req);
      gj["every_tip_bore_at_f_req"] =
          near ? json(every_tip_bears(near->result.held.contacts, near->result.held.finger_tips)) : json(nullptr);
      gj["grip_force_search"] = {{"least", gj["least_holding_force"]},
                                 {"below", g.grip_force->below ? json(*g.grip_force->below) : json(nullptr)},
                                 {"rest_least", gj["least_resting_force"]},
                                 {"rest_below", g.grip_force->rest_below ? json(*g.grip_force->rest_below) : json(nullptr)},
                                 {"tries", tries}};
    } else {
      gj["every_tip_bore_at_f_req"] = nullptr;
      gj["grip_force_search"] = nullptr;
    }
    // The grasp's place among the part's distinct grasps (a repeated pose shares its ranks).
    const std::size_t k = place[gi];
    gj["ranks"] = {{"q_net", rq[k]}, {"q_r", rr[k]}, {"epsilon", re[k]}, {"sim", rs[k]}};
    grasps.push_back(gj);
  }
  pj["grasps"] = grasps;
  return pj;
}

// validate --sample: `n` grasps drawn without replacement, uniformly over the feasible grasps of
// the chosen design on every part (partial Fisher–Yates on SplitMix64 from the seed), each
// part's in pose order. A pool smaller than n gives all of it.
std::vector<std::vector<GraspPose>> draw_sample(const RunInputs& in, const ValidationResult& out, int n,
                                                std::uint64_t seed) {
  struct Candidate {
    std::size_t part;
    std::int64_t theta_q, y_q;
    double theta;  // the evaluated θ (the solved one under grasp_space.theta_solve)
  };
  std::vector<Candidate> pool;
  const std::int64_t dq = quantize6(out.d_f);
  for (std::size_t j = 0; j < in.part_ids.size(); ++j) {
    std::vector<Candidate> part_pool;
    for (const store::PoseRow& r : in.store->rows(in.part_ids[j], in.design_key, dq,
                                                  std::numeric_limits<std::int64_t>::min(),
                                                  std::numeric_limits<std::int64_t>::max())) {
      if (r.feasible()) part_pool.push_back({j, r.theta_q, r.y_q, r.theta_at(static_cast<double>(r.theta_q) * 1e-6)});
    }
    std::sort(part_pool.begin(), part_pool.end(),
              [](const Candidate& a, const Candidate& b) { return std::tie(a.theta_q, a.y_q) < std::tie(b.theta_q, b.y_q); });
    pool.insert(pool.end(), part_pool.begin(), part_pool.end());
  }
  SplitMix64 rng(mix64(seed ^ 0x73616d706c65ull));  // "sample": not the Q_r stream
  const std::size_t take = std::min(pool.size(), static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < take; ++i) std::swap(pool[i], pool[i + rng.below(pool.size() - i)]);
  pool.resize(take);
  std::sort(pool.begin(), pool.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.part, a.theta_q, a.y_q) < std::tie(b.part, b.theta_q, b.y_q);
  });
  std::vector<std::vector<GraspPose>> per_part(in.part_ids.size());
  for (const Candidate& c : pool) per_part[c.part].push_back({c.theta, static_cast<double>(c.y_q) * 1e-6});
  return per_part;
}

}  // namespace

namespace {

// The measures of the agreement (issue 15 §5) as validation.json's grasps hold them: "measures"
// members, or the grasp's own ("q_net", "epsilon").
struct MeasureKey {
  const char* name;
  bool in_measures;
};
constexpr MeasureKey kAgreementMeasures[] = {
    {"q_fc", true},  {"q_com", true}, {"q_r_lines", true},   {"q_r_contact_check", true}, {"q_v", true},
    {"q_net", false}, {"q_net_paper", true}, {"epsilon", false}, {"f_req", true},         {"q_hold", true},
};

}  // namespace

std::vector<AgreementGrasp> agreement_grasps(const json& v, const std::string& where) {
  std::vector<AgreementGrasp> out;
  const json& settings = field(v, "settings", where);
  double censored = 0;
  if (settings.contains("grip_force_search")) {
    const json& s = settings["grip_force_search"];
    censored = number(s, "max", where + ": settings.grip_force_search") +
               number(s, "tolerance", where + ": settings.grip_force_search");
  }
  const json& parts = field(v, "parts", where);
  for (std::size_t j = 0; j < parts.size(); ++j) {
    const json& p = parts[j];
    if (!field(p, "skipped", where).is_null()) continue;
    const json& grasps = field(p, "grasps", where + ": parts[" + std::to_string(j) + "]");
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      const json& g = grasps[i];
      const std::string gw = where + ": parts[" + std::to_string(j) + "].grasps[" + std::to_string(i) + "]";
      if (!field(g, "same_as", gw).is_null()) continue;
      const json& m = field(g, "measures", gw);
      AgreementGrasp a;
      for (const MeasureKey& k : kAgreementMeasures) {
        const json& x = field(k.in_measures ? m : g, k.name, gw);
        if (std::string(k.name) == "f_req") {
          a.f_req = x.is_null() ? std::numeric_limits<double>::infinity() : number(m, "f_req", gw);
          a.measures.push_back(std::isfinite(a.f_req) ? -a.f_req : -1e12);  // lower is better
        } else {
          a.measures.push_back(number(k.in_measures ? m : g, k.name, gw));
        }
      }
      a.f_req_sim_model = m.contains("f_req_sim_model") && m["f_req_sim_model"].is_number()
                              ? m["f_req_sim_model"].get<double>()
                              : std::numeric_limits<double>::infinity();
      a.f_req_close = m.contains("f_req_close") && m["f_req_close"].is_number() ? m["f_req_close"].get<double>()
                                                                              : std::numeric_limits<double>::infinity();
      if (m.contains("every_tip_bears_from") && m["every_tip_bears_from"].is_number()) {
        a.every_tip_bears_from = m["every_tip_bears_from"].get<double>();
      }
      a.q_fc = number(m, "q_fc", gw);
      a.q_com = number(m, "q_com", gw);
      a.q_v = number(m, "q_v", gw);
      a.q_hold = number(m, "q_hold", gw);
      a.q_r = number(g, "q_r", gw);
      a.share_held = number(g, "sim_score", gw);
      a.searched = g.contains("grip_force_search") && !g["grip_force_search"].is_null();
      if (a.searched && g["least_holding_force"].is_number()) a.least = g["least_holding_force"].get<double>();
      if (a.searched && g.contains("least_resting_force") && g["least_resting_force"].is_number()) {
        a.least_rest = g["least_resting_force"].get<double>();
      }
      if (g.contains("every_tip_bore") && g["every_tip_bore"].is_boolean()) a.every_tip_bore = g["every_tip_bore"].get<bool>();
      if (g.contains("every_tip_bore_at_f_req") && g["every_tip_bore_at_f_req"].is_boolean()) {
        a.every_tip_bore_at_f_req = g["every_tip_bore_at_f_req"].get<bool>();
      }
      a.censored = censored;
      out.push_back(std::move(a));
    }
  }
  return out;
}

json agreement_json(const std::vector<AgreementGrasp>& gs, int resamples, std::uint64_t seed) {
  auto r9 = [](double x) { return static_cast<double>(round9(x)); };
  // The least force enters only where every grasp was searched (a mix would rank unsearched
  // grasps arbitrarily).
  const bool searched = !gs.empty() && std::all_of(gs.begin(), gs.end(), [](const AgreementGrasp& g) { return g.searched; });
  std::vector<double> held, least;
  for (const AgreementGrasp& g : gs) {
    held.push_back(r9(g.share_held));
    if (searched) least.push_back(-(g.least ? *g.least : g.censored));  // lower is better
  }
  auto tau = [&](const std::vector<double>& m, const std::vector<double>& o) -> json {
    const auto t = kendall_tau_b(m, o);
    const auto ci = kendall_bootstrap_interval(m, o, seed, resamples);
    return {{"tau_b", t ? json(*t) : json(nullptr)},
            {"ci", ci ? json::array({ci->lo, ci->hi}) : json(nullptr)},
            {"n", m.size()}};
  };
  json measures = json::array();
  for (std::size_t k = 0; k < std::size(kAgreementMeasures); ++k) {
    std::vector<double> m;
    for (const AgreementGrasp& g : gs) m.push_back(r9(g.measures.at(k)));
    json e{{"measure", kAgreementMeasures[k].name}, {"share_held", tau(m, held)}};
    e["least_force"] = searched ? tau(m, least) : json(nullptr);
    measures.push_back(e);
  }
  // The least force against an analytic force (F_req or the LP with the simulator's contacts).
  // With `by`: only the grasps whose `by` is `tips` (every tip bore, or not).
  using TipFlag = std::optional<bool> AgreementGrasp::*;
  auto against = [&](double AgreementGrasp::*analytic,
                     std::optional<double> AgreementGrasp::*simulated = &AgreementGrasp::least, TipFlag by = nullptr,
                     bool tips = true) -> json {
    std::vector<double> f, l, ratio;
    std::size_t considered = 0;
    for (const AgreementGrasp& g : gs) {
      if (by != nullptr && g.*by != tips) continue;
      ++considered;
      const double a = g.*analytic;
      if (!std::isfinite(a) || !(a > 0) || !(g.*simulated)) continue;
      f.push_back(a);
      l.push_back(*(g.*simulated));
      ratio.push_back(l.back() / f.back());
    }
    auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
    return {{"n", f.size()},
            {"left_out", considered - f.size()},
            {"pearson", opt(pearson(f, l))},
            {"median_ratio", opt(quantile(ratio, 0.5))},
            {"ratio_p10", opt(quantile(ratio, 0.1))},
            {"ratio_p90", opt(quantile(ratio, 0.9))}};
  };
  // Q_net with Q_hold's weight w and the other four equal (the family of SPEC §11.5's default).
  // Each with the paired bootstrap interval of its τ-b less that of w = 0 ("gain"): whether the
  // weight ranks the outcome better than Q_net without it.
  json sweep = json::array();
  std::vector<double> without;
  for (int step = 0; step <= 10; ++step) {
    const double w = step / 10.0;
    const double rest = (1.0 - w) / 4.0;
    const QualityWeights qw{.fc = rest, .com = rest, .r = rest, .v = rest, .hold = w};
    std::vector<double> m;
    for (const AgreementGrasp& g : gs) m.push_back(r9(fingerforge::q_net(qw, g.q_fc, g.q_com, g.q_r, g.q_v, g.q_hold)));
    if (step == 0) without = m;
    auto with_gain = [&](const std::vector<double>& outcome) {
      json t = tau(m, outcome);
      const auto t0 = kendall_tau_b(without, outcome);
      const auto ci = kendall_difference_interval(m, without, outcome, seed, resamples);
      t["gain"] = {{"tau_b", t["tau_b"].is_number() && t0 ? json(t["tau_b"].get<double>() - *t0) : json(nullptr)},
                   {"ci", ci ? json::array({ci->lo, ci->hi}) : json(nullptr)}};
      return t;
    };
    json e{{"hold", w}, {"share_held", with_gain(held)}};
    e["least_force"] = searched ? with_gain(least) : json(nullptr);
    sweep.push_back(e);
  }
  json fr = nullptr;
  if (searched) {
    fr = against(&AgreementGrasp::f_req);
    fr["sim_model"] = against(&AgreementGrasp::f_req_sim_model);
    // The close's split (hold_after_close): its F_req against both forces, and whether the grip
    // force from which its far tips bear tells the grasps whose tips all bore at F_req.
    json close = against(&AgreementGrasp::f_req_close);
    close["rest"] = against(&AgreementGrasp::f_req_close, &AgreementGrasp::least_rest);
    std::size_t agree = 0, disagree = 0;
    for (const AgreementGrasp& g : gs) {
      if (!g.every_tip_bears_from || !g.every_tip_bore_at_f_req || !std::isfinite(g.f_req)) continue;
      ((g.f_req > *g.every_tip_bears_from) == *g.every_tip_bore_at_f_req ? agree : disagree) += 1;
    }
    close["tips_at_f_req"] = {{"agree", agree}, {"disagree", disagree}};
    fr["close"] = close;
    fr["rest"] = against(&AgreementGrasp::f_req, &AgreementGrasp::least_rest);
    // Split by whether the simulated close made the planned grasp (F_req takes every tip): every
    // tip bore, or one bore nothing; in the nominal trial (at the validation's grip) and in the
    // least-force search's try nearest F_req (the grasp F_req is of).
    auto split = [&](TipFlag by) {
      json out;
      for (const bool tips : {true, false}) {
        out[tips ? "every_tip_bore" : "a_tip_off"] = {
            {"holding", against(&AgreementGrasp::f_req, &AgreementGrasp::least, by, tips)},
            {"resting", against(&AgreementGrasp::f_req, &AgreementGrasp::least_rest, by, tips)}};
      }
      return out;
    };
    fr["tips"] = {{"nominal", split(&AgreementGrasp::every_tip_bore)},
                  {"at_f_req", split(&AgreementGrasp::every_tip_bore_at_f_req)}};
  }
  return {{"grasps", gs.size()},
          {"bootstrap", {{"resamples", resamples}, {"seed", seed}, {"level", 0.95}}},
          {"measures", measures},
          {"hold_weight", sweep},
          {"f_req_vs_least_force", fr}};
}

json pooled_agreement(const std::vector<fs::path>& files, int resamples, std::optional<std::uint64_t> seed) {
  std::vector<AgreementGrasp> all;
  std::uint64_t s = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const fs::path f = fs::is_directory(files[i]) ? files[i] / kValidationFile : files[i];
    const std::string text = read_file(f, "a validation.json");
    json v;
    try {
      v = json::parse(text);
    } catch (const json::exception& e) {
      throw InputError(f.string() + ": not valid JSON: " + e.what());
    }
    if (i == 0 && v.contains("agreement") && v["agreement"].is_object()) {
      s = v["agreement"].at("bootstrap").value("seed", std::uint64_t{0});
    }
    std::vector<AgreementGrasp> g = agreement_grasps(v, f.string());
    all.insert(all.end(), g.begin(), g.end());
  }
  json a = agreement_json(all, resamples, seed.value_or(s));
  json sources = json::array();
  for (const fs::path& f : files) sources.push_back(f.string());
  a["sources"] = sources;
  return a;
}

ValidationResult validate_run(const fs::path& result_dir, const ValidationOptions& given) {
  const auto t_start = std::chrono::steady_clock::now();
  given.settings.validate("sim");
  ValidationResult out;
  const RunInputs in = read_run(result_dir, given, out);
  // The grip force: the option's, else the run's gripper.force (SPEC §11.1).
  ValidationOptions options = given;
  out.grip_force = options.settings.grip_force.value_or(in.gripper.force);
  out.grip_force_from = options.settings.grip_force ? "option" : "gripper.force";
  options.settings.physics.grip_force = out.grip_force;
  // The load: the option's, else the run's hold.load (SPEC §11.3), the one F_req held against.
  out.load = options.settings.load.value_or(in.hold.load);
  out.load_from = options.settings.load ? "option" : "hold.load";
  options.settings.trial.load = out.load;
  options.settings.trial.validate("sim.trial");
  options.settings.physics.validate("sim.physics");
  const ValidationSettings& vs = options.settings;

  // Parts and their grasps (serial: loading is quick next to the trials).
  const std::size_t np = in.part_ids.size();
  out.parts.resize(np);
  std::vector<std::optional<SimPart>> sim_parts(np);
  std::vector<SimPartInputs> inputs(np);
  std::vector<std::vector<std::size_t>> unique(np);  // indices into grasps that are simulated
  const std::uint64_t sample_seed = vs.sample_seed.value_or(in.seed);
  const std::vector<std::vector<GraspPose>> samples =
      vs.sample > 0 ? draw_sample(in, out, vs.sample, sample_seed) : std::vector<std::vector<GraspPose>>(np);
  for (std::size_t j = 0; j < np; ++j) sim_parts[j] = prepare_part(in, options, j, samples[j], out, unique[j], inputs[j]);

  const std::vector<std::unique_ptr<SimModel>> models =
      run_trials(in, options, sim_parts, std::move(inputs), unique, out);

  // Summaries, in a fixed order.
  std::map<std::string, Agreement> agreement;
  std::map<std::string, std::pair<int, int>> held;  // role → (nominal successes, parts)
  json parts_json = json::array();
  for (std::size_t j = 0; j < np; ++j) {
    parts_json.push_back(part_summary_json(out.parts[j], models[j].get(), sim_parts[j], vs, agreement, held));
  }
  json agree_json = json::object();
  for (const auto& [name, a] : agreement) {
    agree_json[name] = {{"concordant", a.concordant}, {"discordant", a.discordant}, {"tied", a.tied}};
  }
  json held_json = json::object();
  for (const auto& [role, h] : held) held_json[role] = {{"held", h.first}, {"parts", h.second}};
  out.json = {{"schema", kValidationSchema},
              {"fingerforge", kVersion},
              {"run_id", out.run_id},
              {"d_f", out.d_f},
              {"seed", in.seed},
              {"samples", out.samples},
              {"sigma_theta", in.sigma_theta},
              {"sigma_y", in.sigma_y},
              {"grip_force", {{"newtons", out.grip_force}, {"from", out.grip_force_from}}},
              {"load", {{"newtons", out.load}, {"from", out.load_from}}},
              {"settings", settings_json(vs)},
              {"parts", parts_json},
              {"summary", {{"nominal", held_json}, {"agreement", agree_json}}},
              {"agreement", nullptr}};
  out.json["agreement"] = agreement_json(agreement_grasps(out.json, "validation.json"), vs.bootstrap_resamples, sample_seed);
  const std::string text = out.json.dump(2) + "\n";
  if (options.write_file) {
    out.file = result_dir / kValidationFile;
    write_file(out.file, text);
  }
  if (options.store) in.store->put_attachment(out.run_id, kValidationFile, text);
  out.seconds = seconds_since(t_start);
  return out;
}


std::string agreement_text(const json& a) {
  if (!a.is_object()) return "";
  std::ostringstream o;
  auto cell = [](const json& t) {
    if (t.is_null() || t.at("tau_b").is_null()) return std::string("      —              ");
    std::string c = fmt("%+.2f", t.at("tau_b").get<double>());
    if (!t.at("ci").is_null()) c += " [" + fmt("%+.2f", t.at("ci")[0].get<double>()) + ", " + fmt("%+.2f", t.at("ci")[1].get<double>()) + "]";
    return c;
  };
  const json& ms = a.at("measures");
  const bool least = !ms.empty() && !ms[0].at("least_force").is_null();
  o << "agreement over " << a.at("grasps").get<std::size_t>() << " grasps (Kendall tau-b, bootstrap 95 % interval; "
    << "oriented so that +1 is perfect agreement: F_req and the least force count lower as better):\n";
  o << "  measure             vs share held" << (least ? "            vs least holding force" : "") << "\n";
  for (const json& m : ms) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-18s  %-23s", m.at("measure").get<std::string>().c_str(),
                  cell(m.at("share_held")).c_str());
    o << line;
    if (least) o << "  " << cell(m.at("least_force"));
    o << "\n";
  }
  // Q_hold's weight in Q_net (SPEC §11.5): τ-b at w and its paired gain over w = 0.
  if (a.contains("hold_weight") && a.at("hold_weight").is_array()) {
    auto gain = [](const json& t) {
      if (t.is_null() || !t.contains("gain") || t.at("gain").at("tau_b").is_null()) return std::string("—");
      const json& g = t.at("gain");
      std::string c = fmt("%+.2f", g.at("tau_b").get<double>());
      if (!g.at("ci").is_null()) c += " [" + fmt("%+.2f", g.at("ci")[0].get<double>()) + ", " + fmt("%+.2f", g.at("ci")[1].get<double>()) + "]";
      return c;
    };
    o << "  Q_net with Q_hold's weight w (the other four equal), tau-b and its gain over w = 0 (paired bootstrap):\n";
    for (const json& e : a.at("hold_weight")) {
      char line[320];
      std::snprintf(line, sizeof line, "  w = %-4s share held %-23s gain %-23s", fmt("%.1f", e.at("hold").get<double>()).c_str(),
                    cell(e.at("share_held")).c_str(), gain(e.at("share_held")).c_str());
      o << line;
      if (least) o << "  least force " << cell(e.at("least_force")) << " gain " << gain(e.at("least_force"));
      o << "\n";
    }
  }
  const json& f = a.at("f_req_vs_least_force");
  if (f.is_object()) {
    // One figure: "over N grasps…: Pearson, median ratio (10th-90th percentile)".
    auto figure = [](const json& x) {
      auto v = [&](const char* k, const char* form) { return x.at(k).is_null() ? std::string("—") : fmt(form, x.at(k).get<double>()); };
      return "Pearson " + v("pearson", "%.3f") + ", median ratio " + v("median_ratio", "%.3f") + " (10th-90th percentile " +
             v("ratio_p10", "%.3f") + "-" + v("ratio_p90", "%.3f") + ")";
    };
    o << "  least holding force against F_req over " << f.at("n").get<std::size_t>() << " grasps ("
      << f.at("left_out").get<std::size_t>() << " left out: no F_req or no holding force): " << figure(f) << "\n";
    if (f.contains("sim_model")) {
      o << "  … against the hold LP with the simulator's contact model (tip torsion, 64 cone edges) over "
        << f.at("sim_model").at("n").get<std::size_t>() << " grasps: " << figure(f.at("sim_model")) << "\n";
    }
    if (f.contains("close")) {
      const json& c = f.at("close");
      o << "  … against the hold LP with the close's split of finger 2's squeeze over " << c.at("n").get<std::size_t>()
        << " grasps: " << figure(c) << "; the least resting force: " << figure(c.at("rest")) << "; whether every tip bears at F_req: "
        << c.at("tips_at_f_req").at("agree").get<std::size_t>() << " agree, "
        << c.at("tips_at_f_req").at("disagree").get<std::size_t>() << " disagree\n";
    }
    if (f.contains("rest") && f.at("rest").at("n").get<std::size_t>() > 0) {
      o << "  least resting force (the part comes to rest under the load, past the limits or not) against F_req over "
        << f.at("rest").at("n").get<std::size_t>() << " grasps: " << figure(f.at("rest")) << "\n";
    }
    // Split by whether every tip bore (F_req takes every tip): at F_req, and at the validation's grip.
    if (f.contains("tips")) {
      for (const auto& [at, where] : {std::pair<const char*, const char*>{"at_f_req", "at F_req (the search's try nearest it)"},
                                      {"nominal", "in the nominal trial"}}) {
        for (const auto& [key, what] : {std::pair<const char*, const char*>{"every_tip_bore", "every tip bore"},
                                        {"a_tip_off", "a tip bore nothing"}}) {
          for (const char* force : {"holding", "resting"}) {
            const json& x = f.at("tips").at(at).at(key).at(force);
            if (x.at("n").get<std::size_t>() == 0) continue;
            o << "  … " << force << ", where " << what << " " << where << ", over " << x.at("n").get<std::size_t>()
              << " grasps: " << figure(x) << "\n";
          }
        }
      }
    }
  }
  return o.str();
}

std::string validation_summary_text(const ValidationResult& r) {
  std::ostringstream o;
  o << "validation of run " << r.run_id << " (d_f = " << fmt("%g", r.d_f) << " mm, grip force " << fmt("%g", r.grip_force)
    << " N per finger" << (r.grip_force_from == "option" ? " (given for this validation)" : " (the run's gripper.force)")
    << ", load " << fmt("%g", r.load) << " N" << (r.load_from == "option" ? " (given for this validation)" : " (the run's hold.load)")
    << ", " << r.samples << " perturbed poses per grasp)\n";
  for (const PartValidation& p : r.parts) {
    if (!p.skipped.empty()) {
      o << "  " << p.name << ": skipped, " << p.skipped << "\n";
      continue;
    }
    o << "  " << p.name << " (" << plural(p.prisms, "convex piece") << " in " << plural(p.slabs, "slab") << ", model "
      << fmt("%.2f", p.model_seconds) << " s)\n";
    for (const GraspValidation& g : p.grasps) {
      char line[512];
      const TrialResult& n = g.nominal;
      std::snprintf(line, sizeof line, "    %-12s theta = %.2f rad, y_o = %+.0f mm: %s (slip %.2f mm, %.2f deg%s%s; tips %.2f mm deep)",
                    g.role.c_str(), g.pose.theta, g.pose.y_o, n.success ? "holds" : "fails", n.max.slip_mm,
                    n.max.rotation_deg, n.success ? "" : ", in ", n.success ? "" : n.failed_phase.c_str(),
                    n.penetration_mm);
      o << line;
      if (!g.perturbed.empty()) {
        std::snprintf(line, sizeof line, "; perturbed %d/%zu hold (sim. robustness %.2f, Q_r %.2f)",
                      g.perturbed_successes, g.perturbed.size(), g.sim_robustness, g.q_r);
        o << line;
      }
      if (g.grip_force) {
        o << "; least holding force "
          << (g.grip_force->least ? fmt("%g N", *g.grip_force->least) : "none up to the search's max") << ", at rest from "
          << (g.grip_force->rest_least ? fmt("%g N", *g.grip_force->rest_least) : "none") << " (F_req "
          << (std::isfinite(g.measures.f_req) ? fmt("%.1f N", g.measures.f_req) : std::string("none")) << ")";
        const GripForceTry* near = try_nearest(*g.grip_force, g.measures.f_req);
        if (near != nullptr && !every_tip_bears(near->result.held.contacts, near->result.held.finger_tips)) {
          o << ", a tip bore nothing at " << fmt("%g N", near->force);
        }
      }
      if (!every_tip_bears(n.held.contacts, n.held.finger_tips)) o << "; a tip bore nothing in the grip";
      if (g.measures.obliquity_deg > g.measures.friction_angle_deg) {
        o << "; a contact " << fmt("%.0f", g.measures.obliquity_deg) << " deg from its finger's push, past the friction angle ("
          << fmt("%.0f", g.measures.friction_angle_deg) << " deg): its tip slides as the jaw closes";
      }
      if (!g.same_as.empty()) {
        o << "; same pose as " << g.same_as << "\n";
      } else {
        o << "; " << fmt("%.2f", g.seconds) << " s\n";
      }
    }
  }
  o << agreement_text(r.json.value("agreement", json(nullptr)));
  if (!r.file.empty()) o << "validation.json in " << r.file.string() << " (" << fmt("%.2f", r.seconds) << " s)\n";
  return o.str();
}

}  // namespace fingerforge::sim
