#pragma once
// A design job (issue 4): the grasp and design spaces, the quality settings and the parts,
// read from a YAML file a designer can read and version. Every key has SPEC's default;
// unknown keys are errors that name the key and the nearest valid one.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fingerforge/core/settings.hpp"
#include "fingerforge/part/part.hpp"

namespace fingerforge {

// The largest physical values a part may have (docs/job-file.md). Beyond them a value is a
// typo or a unit slip (mg for g, a percentage for µ) and the job is refused, naming the field,
// the value and the limit.
// 10 t: far beyond any part a parallel-jaw gripper holds, yet M_G stays finite.
inline constexpr double kMaxPartMassG = 1e7;
inline constexpr const char* kMaxPartMassText = "10000000 g (10 t)";
// Real contact pairs stay below µ ≈ 2 (rubber on rough steel); at µ = 10 the friction cone's
// half-angle is already 84°, so a larger µ changes no check or measure a gripper could rely on.
inline constexpr double kMaxFriction = 10;
inline constexpr const char* kMaxFrictionText = "10";

struct PartSpec {
  std::string name;              // unique in the job; keys the Q_r stream
  std::filesystem::path file;    // resolved against the job file's folder
  LoadOptions load;              // units, up, rotate_deg, com, tessellation
  double mass_g = 0.0;           // g, 0 < mass ≤ kMaxPartMassG
  double friction = 0.6;         // 0 < µ ≤ kMaxFriction
};

struct Job {
  std::filesystem::path path;    // the job file ("" for a job built in code)
  Method method = Method::physical;  // SPEC §11; `paper` is §§1–9 exactly
  GraspSpaceSettings grasp_space;
  FingerSettings finger;
  GripperSettings gripper;
  HoldSettings hold;             // physical: the hold check's test load (SPEC §11.3)
  QualitySettings quality;
  BaselineSettings baseline;
  OptimiserSettings optimiser;   // how the design space is searched (issue 17 §3)
  ReadOptions tessellation;      // CAD import defaults for every part
  std::vector<PartSpec> parts;

  // The job file's settings sections, in file order (method, tessellation and parts aside):
  // the reader, validate() and the run's settings JSON go through them (core/fields.hpp).
  template <class V>
  static void sections(V& v) {
    v("grasp_space", &Job::grasp_space, {});
    v("finger", &Job::finger, {});
    v("gripper", &Job::gripper, {.null_is_default = true});
    v("hold", &Job::hold, {.null_is_default = true});
    v("quality", &Job::quality, {});
    v("baseline", &Job::baseline, {});
    v("optimiser", &Job::optimiser, {.null_is_default = true});
  }

  // Every setting (and quality.weights.hold = 0 under paper), and the parts: unique names, 0 < µ ≤ kMaxFriction, 0 < mass ≤ kMaxPartMassG.
  void validate() const;
};

// Reads and validates a job file. InputError messages start "<file>:<line>: <field>: ".
[[nodiscard]] Job read_job(const std::filesystem::path& path);

// The same from text; relative part files resolve against `base_dir`.
[[nodiscard]] Job parse_job(std::string_view yaml, const std::string& source, const std::filesystem::path& base_dir);

// A complete job with every default spelled out and commented (`design --print-defaults`).
[[nodiscard]] std::string default_job_yaml();

// The valid key nearest to `key` by edit distance, or "" when none is close.
[[nodiscard]] std::string nearest_key(const std::string& key, const std::vector<std::string>& valid);

}  // namespace fingerforge
