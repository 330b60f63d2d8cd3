#pragma once
// Everything the report shows, read back from the results store alone (issue 5 item 1):
// the run's record and its stored result.json, each part's record (cross-section, load
// warnings) and its pose rows. Nothing here knows the search (CONVENTIONS: report ↛
// design); a run is re-drawn without recomputing anything.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fingerforge/core/finger_shape.hpp"
#include "fingerforge/core/outcome.hpp"
#include "fingerforge/core/settings.hpp"
#include "fingerforge/core/types.hpp"
#include "fingerforge/store/store.hpp"

namespace fingerforge::report {

struct GraspRecord {
  double theta = 0, y_o = 0;                          // rad, mm
  double q_fc = 0, q_com = 0, q_r = 0, q_v = 0, q_net = 0, v = 0;
  // s along x_g (mm) and the contacts (frame O, inward unit normals) in tip order: s_1..s_3, or
  // a 2 + 2 finger's s_1a, s_1b, s_2, s_3 (issue 17 §1); the first n_contacts are used.
  std::size_t n_contacts = 3;
  std::array<double, 4> s{};
  double h = 0;                                       // finger-base depth (mm)
  std::optional<double> epsilon;                      // ε (best grasps only)
  double m_g = 0;                                     // N·mm
  std::array<Contact, 4> contacts{};
  std::optional<double> f_req, q_hold;                // physical: the hold check (N; SPEC §11.3)
};

struct PartDesignRecord {
  std::size_t feasible = 0;
  RejectionCounts rejected{};                         // indexed by Check (core/outcome.hpp)
  std::optional<GraspRecord> best, worst;
};

struct DesignRecord {
  double d_f = 0;                                     // mm
  Design params;                                      // the design's parameters (issue 17 §1)
  std::string stem;                                   // its figures' stem: "df31" (design_stem)
  std::string label;                                  // "d_f = 31 mm" (design_label)
  bool feasible_for_set = false;
  std::optional<double> score;  // FS, the fingertip score
  std::string why_infeasible;
  std::vector<PartDesignRecord> parts;                // job order
};

struct WarningRecord {
  std::string code, message;
};

// One pose of the map: what the store holds for (part, design, θ, y_o).
struct PoseCell {
  bool present = false;                               // a row exists in the store
  Check check = Check::no_contact;
  double q_net = 0;
};

struct PartData {
  std::string name, file;                             // file as the job named it, relative to the job's folder
  double mass_g = 0, friction = 0;
  std::string units, up;                              // as the job loads the file ("mm", "+z")
  double scale = 1.0;                                 // the job's scale, after the units
  Vec3 rotate_deg = Vec3::Zero();                     // the job's rotate_deg
  double volume = 0, z_top = 0, z_c = 0;              // mm³, mm (frame O)
  Vec3 bbox_min = Vec3::Zero(), bbox_max = Vec3::Zero();
  std::optional<double> v_std;
  std::vector<WarningRecord> warnings;
  std::vector<std::array<double, 4>> section;         // segments x0, y0, x1, y1 at z_c (frame O, mm)
  std::vector<std::vector<PoseCell>> poses;           // [design][pose], pose θ-major as in the grid
};

struct RankedRow {
  double theta = 0, y_o = 0, q_net = 0, epsilon = 0, m_g = 0;
};
struct ComparisonPart {
  std::vector<RankedRow> by_q_net, by_epsilon;
};
struct ComparisonData {
  std::vector<ComparisonPart> parts;                  // job order
  double mean_m_g_q_net = 0, mean_m_g_epsilon = 0;
};

using Weights = QualityWeights;  // the job's Q_net weights (core/settings.hpp)

struct SensitivityPartRecord {
  double theta = 0, y_o = 0, q_net = 0;
  bool moved = false;                                 // differs from the base weights' best on that design
};
struct SensitivityVariantRecord {
  std::string weight;                                 // "fc", "com", "r", "v"
  double delta = 0;
  Weights weights;
  std::vector<std::optional<double>> score;           // FS per design
  std::optional<std::size_t> chosen;                  // design index
  std::vector<SensitivityPartRecord> parts;
};
struct SkippedVariantRecord {
  std::string weight;
  double delta = 0;
  std::string reason;
};
struct SensitivityData {
  double step = 0.1;
  Weights base;
  std::vector<SensitivityVariantRecord> variants;
  std::vector<SkippedVariantRecord> skipped;
};

// The printable fingers written for the run (issue 6), from the store's attachments
// "fingers/preview.png" and "fingers/fingers.json"; absent with --no-fingers.
struct FingerFilesRecord {
  std::string preview_png;                            // the PNG bytes
  double d_f = 0, tip_depth = 0;                      // mm
  std::string mount;
  std::array<double, 2> volume{};                     // mm³, finger 1 and 2 (the solids)
  double measured_tip_distance = 0;                   // mm, on finger 2's mesh
  double measured_tip_depth = 0;                      // mm
};

// optimiser: nlopt (issue 17 §3): the designs in the order the optimiser evaluated them.
struct OptimiserEvaluationRecord {
  Design design;
  std::optional<double> fs;                           // when feasible for the set
  double objective = 0;                               // FS, or below 0 (docs/design.md "The optimiser")
  std::string stage;                                  // "global" or "polish"
};
struct OptimiserData {
  std::string algorithm, polish;
  int max_evaluations = 0;
  double grid_designs = 0;                            // the designs of the grid the ranges define
  std::vector<OptimiserEvaluationRecord> trace;
};

struct ReportData {
  store::RunRecord run;                               // provenance, settings, result text
  std::uint64_t computed_rows = 0, reused_rows = 0;
  std::string db_path;
  std::vector<double> theta, y_o;                     // the pose grid (rad, mm)
  std::vector<PartData> parts;                        // job order
  std::vector<DesignRecord> designs;                  // job order
  std::optional<std::size_t> chosen;                  // design index
  std::string why_none;
  std::optional<ComparisonData> comparison;
  std::optional<SensitivityData> sensitivity;         // absent in runs stored before it existed
  std::optional<OptimiserData> optimiser;             // optimiser: nlopt runs only
  Weights weights;
  // The finger as drawn (top view at the contact plane): the job's tip depth and the default
  // printable finger of docs/fingers.md unless the settings name other values; each design is
  // drawn with its own tips (with_three_contacts for its d_f).
  FingerShape finger;
  FingerSettings finger_settings;                     // the run's finger keys (its design space)
  std::optional<FingerFilesRecord> finger_files;
  std::optional<std::string> validation_json;         // the run's validation.json (fingerforge validate)
  std::optional<std::string> verify_json;             // the run's verify.json (design --verify)
  double gravity = 9.81;
  // Every job setting but the parts, flattened: ("quality.weights.fc", "0.25").
  std::vector<std::pair<std::string, std::string>> settings;
  // The check ids the run's method applies, in their order (settings.method; a run stored
  // before the key existed is the paper's).
  std::vector<Check> checks = method_checks(Method::paper);
  [[nodiscard]] std::size_t pose_count() const { return theta.size() * y_o.size(); }
};

// The run `run_id`, or the latest finished one. InputError when the store has no finished
// run, the run does not exist or did not finish, or its stored result cannot be read —
// naming the store and the run.
[[nodiscard]] ReportData load_report_data(const store::ResultsStore& db, std::optional<std::int64_t> run_id = {});
// The fingers the run wrote (d.finger_files) read again from the store's attachments: for a
// report whose figures were drawn while the fingers were being written.
void read_finger_files(const store::ResultsStore& db, std::int64_t run_id, ReportData& d);

}  // namespace fingerforge::report
