#pragma once
// Physics validation of a finished design run (issue 8 item 4, docs/validation.md): for every
// part, the chosen design's best grasp ("chosen"), the best grasp by Ferrari–Canny ε on the
// same design (Table 13's comparison, "best_epsilon") and its worst feasible grasp
// ("worst") are each tried in MuJoCo after the paper's §6.6, at the nominal pose and at k
// poses perturbed by SPEC §6's exact random stream (the draws of Q_r), so that a simulated
// robustness stands next to Q_r. The results go to RESULT_DIR/validation.json and into the
// run's results store as the attachment "validation.json".
//
// The library side of `fingerforge validate RESULT_DIR` (and of `design --validate`).
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/sim/grip_force.hpp"
#include "fingerforge/sim/model.hpp"
#include "fingerforge/sim/trial.hpp"

namespace fingerforge::store {
class ResultsStore;
}

namespace fingerforge::sim {

class TrialExecutor;

inline constexpr int kValidationSchema = 1;
inline constexpr const char* kValidationFile = "validation.json";

struct ValidationSettings {
  // physics.grip_force is replaced by the grip force validate_run takes (`grip_force`).
  PhysicsSettings physics;
  // N per finger, the grip force of every trial. Unset: the run's own gripper.force (SPEC §11.1:
  // the job's, 70 N by default, the Franka Hand's continuous force); set (validate --grip-force),
  // it overrides that for this validation. validation.json records which, "grip_force".
  std::optional<double> grip_force;
  // trial.load is replaced the same way: N along −z at the load point. Unset: the run's hold.load
  // (SPEC §11.3, 5 N by default: the load the hold check held against); set (validate --load),
  // it overrides that. validation.json records which, "load".
  std::optional<double> load;
  TrialSettings trial;
  CollisionSettings collision;
  std::optional<int> samples;  // perturbed trials per grasp; default the run's Q_r k
  bool chosen_only = false;    // only the chosen grasp of each part
  // validate --find-grip-force: per simulated grasp, the least grip force per finger at which
  // its nominal trial holds (least_holding_force; the bracket starts at the grasp's F_req and
  // uses the nominal trial at `grip_force` as a known point).
  bool find_grip_force = false;
  ThresholdSearch grip_force_search;  // [1, 140] N to 1 N
  // validate --sample N: N more grasps drawn (seeded, uniformly, without replacement) from the
  // feasible grasps of the chosen design over all the run's parts, as role "sample".
  int sample = 0;
  std::optional<std::uint64_t> sample_seed;  // default: the run's quality.seed
  int bootstrap_resamples = 2000;            // of the agreement's τ-b intervals
  void validate(const std::string& field) const;
};
// Every setting as JSON (stored in validation.json).
[[nodiscard]] nlohmann::json settings_json(const ValidationSettings& settings);

struct ValidationOptions {
  ValidationSettings settings;
  int threads = 0;                                // 0: all cores
  std::optional<std::filesystem::path> db;        // default: find_run_store (result.json's provenance.db)
  std::optional<std::int64_t> run_id;             // default: result.json's provenance.run_id
  bool write_file = true;                         // RESULT_DIR/validation.json
  bool store = true;                              // the run's attachment "validation.json"
  std::optional<std::filesystem::path> mjcf_dir;  // write each part's model as PART.xml (debugging)
  // (done, total) trials; called from worker threads; may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
  // Where the trials run (sim/executor.hpp; e.g. other MPI ranks). Null: on `threads` here.
  // The same validation.json either way.
  TrialExecutor* executor = nullptr;
};

struct PerturbedTrial {
  double d_theta = 0.0, d_y = 0.0;  // SPEC §6's draw j
  GraspPose pose;
  TrialResult result;
};

// Every measure of a grasp (issue 15 §5): the stored row's, the other Q_r variant and, for a
// run under `method: paper`, F_req and Q_hold computed here (SPEC §11.3, the run's hold.load and
// gripper.force).
struct GraspMeasures {
  double q_fc = 0.0, q_com = 0.0, q_v = 0.0;
  double q_r_lines = 0.0;          // SPEC §6: the three lines, force closure, Q_fc ≥ α
  double q_r_contact_check = 0.0;  // SPEC §11.4: and the contact checks at the perturbed pose
  double q_net_paper = 0.0;        // the paper's weights (¼ each) on Q_fc, Q_com, Q_r lines, Q_v
  double f_req = 0.0;              // N per finger, +∞ when no force holds
  double q_hold = 0.0;
  // The hold LP with the simulator's contact model at the planned contacts: each tip's torsion
  // (tip_torsion_mm), 64 cone edges (within 0.1 % of the Coulomb cone MuJoCo's elliptic one is),
  // the load phase's load and the physics' gravity. Where it and F_req differ, the analytic
  // model's point contacts and inscribed cone are the cause; where it and the simulated least
  // force differ, the simulation (or the contacts it made) is.
  double f_req_sim_model = 0.0;
  // The close's split (docs/validation.md "The close's split"): the same LP with the split of
  // each two-tip finger's squeeze fixed as two springs of the simulator's tip stiffness
  // (tip_stiffness_n_per_mm, N/mm, on this part's mass) would fix it, the tip nearer the other
  // finger touching first (grasp::hold_after_close). tip_gap_mm: per finger, how far its far tip
  // is behind its near one along x_g (0 with one tip); every_tip_bears_from (N): the grip force
  // from which the far tips bear, k·δ at the larger gap.
  double f_req_close = 0.0;
  std::array<double, 2> tip_gap_mm{0.0, 0.0};
  double tip_stiffness = 0.0;
  double every_tip_bears_from = 0.0;
  // Degrees: the largest angle between a contact's inward normal and the direction its finger
  // pushes (+x_g for finger 1, −x_g for finger 2). 0 on walls square to the grip.
  double obliquity_deg = 0.0;
  // Degrees: atan µ at the tips. A contact more oblique than it cannot be pushed without its tip
  // sliding along the wall, so the part moves while the jaw closes (docs/validation.md "The
  // close's split": every such grasp of the study lost a tip at F_req); validate's summary says so.
  double friction_angle_deg = 0.0;
};

struct GraspValidation {
  std::string role;                 // "chosen", "best_epsilon", "worst", "sample"
  std::string same_as;              // the earlier role with the same pose, else ""
  std::size_t same_index = 0;       // with same_as: that grasp's index in the part's grasps
  GraspPose pose;
  double q_net = 0.0, q_r = 0.0, epsilon = 0.0;  // the run's Q_net and Q_r (its contact_check)
  GraspMeasures measures;
  std::optional<GripForceResult> grip_force;      // with find_grip_force
  LoadPoint load_point;             // farthest from the contact triangle (frame O)
  TrialResult nominal;
  std::vector<PerturbedTrial> perturbed;
  int perturbed_successes = 0;
  double sim_robustness = 0.0;      // perturbed successes / k (0 when k = 0)
  double seconds = 0.0;             // wall time of its trials, summed (not in validation.json)
};

struct PartValidation {
  std::string name;
  std::string skipped;              // why the part was not simulated, else ""
  std::size_t prisms = 0, slabs = 0, geoms = 0;
  Decomposition collision;          // (without the pieces' polygons in the JSON)
  std::vector<GraspValidation> grasps;
  double model_seconds = 0.0;       // building and compiling the model (not in validation.json)
};

struct ValidationResult {
  std::int64_t run_id = 0;
  double d_f = 0.0;
  double grip_force = 0.0;          // N per finger, the force the trials gripped with
  std::string grip_force_from;      // "gripper.force" (the run's job settings) or "option"
  double load = 0.0;                // N, the load phase's load
  std::string load_from;            // "hold.load" (the run's job settings) or "option"
  int samples = 0;
  std::vector<PartValidation> parts;
  nlohmann::json json;              // validation.json: deterministic (no times)
  std::filesystem::path file;       // where it was written ("" when not)
  std::filesystem::path db;
  double seconds = 0.0;
};

// Validates the run whose result.json is in `result_dir`. InputError when the run has no
// chosen design, its store cannot be found (find_run_store) or is not this run's
// (check_store_holds_run), or a part file changed since the run (its volume or box
// differs). Point-cloud parts are skipped with a message. The same
// run, settings and seed give the same validation.json on any thread count.
[[nodiscard]] ValidationResult validate_run(const std::filesystem::path& result_dir,
                                            const ValidationOptions& options = {});

// The results store of the run in `result_dir` (docs/validation.md "Which store"): `db` when
// given; else result.json's provenance.db resolved against result_dir (not the working
// folder), then provenance.db_absolute; for a result.json written before db_absolute,
// result_dir/fingerforge.db. InputError when none exists, or when the store found is
// outside result_dir (a copied folder whose absolute path leads to the original's store):
// writing there takes an explicit `db`.
[[nodiscard]] std::filesystem::path find_run_store(const std::filesystem::path& result_dir,
                                                   const nlohmann::json& provenance,
                                                   const std::optional<std::filesystem::path>& db);
// InputError naming the result folder and the store unless the store has run `run_id` with
// result.json's `settings` (equal as JSON) and its `parts` by name, in order.
void check_store_holds_run(const store::ResultsStore& store, std::int64_t run_id,
                           const std::filesystem::path& result_dir, const nlohmann::json& settings,
                           const nlohmann::json& parts);

// One simulated grasp as the agreement of the measures with the trials sees it (read from
// validation.json's grasps, so that validations of several runs can be pooled).
struct AgreementGrasp {
  // q_fc, q_com, q_r_lines, q_r_contact_check, q_v, q_net, q_net_paper, epsilon, −F_req (−1e12
  // when none holds), q_hold: each oriented so that larger is better.
  std::vector<double> measures;
  double share_held = 0.0;          // of the k + 1 trials (sim_score)
  bool searched = false;            // validate --find-grip-force ran on it
  std::optional<double> least;      // N, the least holding force (nullopt: none up to the search's max)
  std::optional<double> least_rest; // N, the least resting force (nullopt: none, or not in the file)
  double censored = 0.0;            // where a grasp that never held ranks: the search's max + tolerance
  double f_req = 0.0;               // N, +∞ when no force holds
  double f_req_sim_model = 0.0;     // N, GraspMeasures::f_req_sim_model (+∞ when none holds)
  double f_req_close = 0.0;         // N, GraspMeasures::f_req_close (+∞ when none holds or not in the file)
  std::optional<double> every_tip_bears_from;  // N, GraspMeasures::every_tip_bears_from (nullopt: not in the file)
  // The nominal trial bore on every tip of both fingers when the load began (validation.json's
  // every_tip_bore; nullopt in files written before it): the grasp F_req is of.
  std::optional<bool> every_tip_bore;
  // The same in the least-force search's try nearest F_req (every_tip_bore_at_f_req; nullopt
  // without a search): whether the grasp at F_req is the one F_req takes.
  std::optional<bool> every_tip_bore_at_f_req;
  // For the hold-weight sweep: the run's Q_fc, Q_com, Q_r (its own variant), Q_v and Q_hold.
  double q_fc = 0.0, q_com = 0.0, q_r = 0.0, q_v = 0.0, q_hold = 0.0;
};
// The distinct simulated grasps of a validation.json (InputError naming `where` and the field).
[[nodiscard]] std::vector<AgreementGrasp> agreement_grasps(const nlohmann::json& validation, const std::string& where);
// validation.json's "agreement" block over `grasps` (docs/validation.md): Kendall's τ-b of each
// measure against the share held and (when every grasp was searched) the least holding force,
// each with a seeded percentile bootstrap 95 % interval; F_req against the least force (and,
// "rest", against the least force at which the part comes to rest); and
// "hold_weight": the same τ-b for Q_net with weights ((1 − w)/4 × 4, hold w), w = 0, 0.1, …, 1
// (SPEC §11.5: how much weight Q_hold should carry).
[[nodiscard]] nlohmann::json agreement_json(const std::vector<AgreementGrasp>& grasps, int resamples, std::uint64_t seed);
// The same over the validation.json files (or result folders holding one) of several runs, with
// "sources"; the seed defaults to the first file's bootstrap seed. `validate --agreement-of`.
[[nodiscard]] nlohmann::json pooled_agreement(const std::vector<std::filesystem::path>& files, int resamples = 2000,
                                              std::optional<std::uint64_t> seed = std::nullopt);

// The share of a grasp's k + 1 trials that held (nominal and perturbed).
[[nodiscard]] double sim_score(const GraspValidation& g);

// One line per part and grasp: success, slip, simulated robustness, run time; then the
// agreement of the measures with the trials (validation.json's "agreement").
[[nodiscard]] std::string validation_summary_text(const ValidationResult& result);
// The "agreement" block of validation.json as text ("" when it is not an object).
[[nodiscard]] std::string agreement_text(const nlohmann::json& agreement);


}  // namespace fingerforge::sim
