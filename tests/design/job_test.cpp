// The job file: defaults, every kind of bad input named with file, line and field.
#include <gtest/gtest.h>

#include "fingerforge/core/error.hpp"
#include "fingerforge/design/job.hpp"
#include "support/job_error.hpp"

namespace fingerforge {
namespace {

const char* kMinimal = R"(parts:
  - name: housing
    file: parts/housing.step
    mass: 300
)";

std::string error_of(const std::string& yaml) { return test::job_error(yaml); }

TEST(Job, MinimalJobTakesSpecDefaults) {
  const Job job = parse_job(kMinimal, "job.yaml", "/jobs");
  EXPECT_EQ(job.grasp_space.depth, 5.0);
  const auto theta = job.grasp_space.theta.values();
  ASSERT_EQ(theta.size(), 63u);
  EXPECT_DOUBLE_EQ(theta.back(), 6.2);
  EXPECT_EQ(job.grasp_space.y_o.values().size(), 21u);
  ASSERT_EQ(job.finger.d_f.size(), 15u);
  EXPECT_EQ(job.finger.d_f.front(), 5.0);
  EXPECT_EQ(job.finger.d_f.back(), 33.0);
  EXPECT_EQ(job.finger.effective_d_f_max(), 33.0);
  EXPECT_EQ(job.finger.tip_depth, 3.0);
  EXPECT_EQ(job.finger.contact_tolerance, 0.1);
  EXPECT_EQ(job.method, Method::physical);
  EXPECT_EQ(job.gripper.force, 70.0);
  EXPECT_FALSE(job.gripper.opening_min.has_value());  // unset: the method's default
  EXPECT_EQ(job.gripper.effective_opening_min(Method::physical), 0.0);
  EXPECT_EQ(job.gripper.effective_opening_max(Method::physical), 80.0);
  EXPECT_FALSE(job.gripper.effective_opening_max(Method::paper).has_value());
  EXPECT_EQ(job.quality.robustness.samples, 10);
  EXPECT_EQ(job.quality.robustness.alpha, 0.4);
  EXPECT_EQ(job.quality.seed, 0u);
  EXPECT_EQ(job.baseline.cone_edges, 8);
  EXPECT_FALSE(job.baseline.torque_scale.has_value());
  ASSERT_EQ(job.parts.size(), 1u);
  EXPECT_EQ(job.parts[0].file, std::filesystem::path("/jobs/parts/housing.step"));
  EXPECT_EQ(job.parts[0].friction, 0.6);
  EXPECT_EQ(job.parts[0].mass_g, 300.0);
}

TEST(Job, PrintedDefaultsAreAValidCompleteJob) {
  const Job job = parse_job(default_job_yaml(), "defaults.yaml", "/d");
  const Job min = parse_job(kMinimal, "job.yaml", "/d");
  EXPECT_EQ(job.finger.d_f, min.finger.d_f);
  EXPECT_EQ(job.grasp_space.theta.values(), min.grasp_space.theta.values());
  EXPECT_EQ(job.quality.weights.fc, 0.25);
  EXPECT_EQ(job.tessellation.chordal_deflection_mm, 0.05);
  EXPECT_EQ(job.parts[0].load.up, UpAxis::pos_z);
}

TEST(Job, MethodAndGripperKeys) {
  const Job paper = parse_job(std::string("method: paper\ngripper: {force: 40, opening: {max: 60}}\n") + kMinimal, "j", "/");
  EXPECT_EQ(paper.method, Method::paper);
  EXPECT_EQ(paper.gripper.force, 40.0);
  EXPECT_EQ(paper.gripper.effective_opening_max(Method::paper), 60.0);
  EXPECT_FALSE(paper.gripper.effective_opening_min(Method::paper).has_value());
  EXPECT_EQ(error_of(std::string("method: exact\n") + kMinimal),
            "job.yaml:1: method: expected 'physical' (the default: the paper's method with the gripper's stroke and "
            "the finger collision, SPEC §11) or 'paper' (SPEC §§1–9 exactly), found 'exact'");
  EXPECT_EQ(error_of(std::string("gripper: {force: 0}\n") + kMinimal),
            "job.yaml:1: gripper.force: expected a grip force in N > 0, found 0");
  EXPECT_EQ(error_of(std::string("gripper: {force: 1e6}\n") + kMinimal),
            "job.yaml:1: gripper.force: 1000000 N per finger is beyond any parallel-jaw gripper; expected at most "
            "10000 N (the Franka Hand holds 70 N)");
}

// Issue 13 defect 4: a design the finger cannot carry is refused when the job is read, naming
// finger.d_f, the limit and the key that sets it (today d_f = 60 was chosen, and the fingers
// were then not written).
TEST(Job, Defect4_UnbuildableDesignSpaceIsRefusedWhenRead) {
  EXPECT_EQ(error_of(std::string("finger: {d_f: [20, 60]}\n") + kMinimal),
            "job.yaml:1: finger.d_f: 60 mm is wider than the finger can carry: two tips of finger.tip_radius 1 mm with "
            "1 mm of base beyond each fit on finger.base_length 44 mm only up to d_f = 40 mm; raise "
            "finger.base_length to at least 64 mm or leave out the wider spacings");
  EXPECT_EQ(error_of(std::string("finger: {d_f: {from: 2, to: 10, step: 2}}\n") + kMinimal),
            "job.yaml:1: finger.d_f: 2 mm is too narrow for the finger: two tips of finger.tip_radius 1 mm need d_f "
            "of at least 2.4 mm to leave a 0.4 mm gap; lower finger.tip_radius or leave out the narrower spacings");
  // The limit follows the shape: a 70 mm plate carries d_f = 60.
  const Job wide = parse_job(std::string("finger: {d_f: [20, 60], base_length: 70}\n") + kMinimal, "j", "/");
  EXPECT_EQ(wide.finger.d_f.back(), 60.0);
  EXPECT_DOUBLE_EQ(wide.finger.shape.max_d_f(), 66.0);
}

TEST(Job, RangeValuesAreComputedNotAccumulated) {
  const RangeSpec r{0.0, 6.2, 0.1};
  const auto v = r.values();
  EXPECT_EQ(v[37], 37 * 0.1);
  EXPECT_EQ((RangeSpec{-10, 10, 1}.values().size()), 21u);
  EXPECT_EQ((RangeSpec{0, 0.3, 0.1}.values().size()), 4u);  // 0.3/0.1 = 2.9999999999999996
}

TEST(Job, DesignSpaceAsAList) {
  const Job job = parse_job(std::string("finger: {d_f: [7, 11, 33], d_f_max: 40}\n") + kMinimal, "j", "/");
  EXPECT_EQ(job.finger.d_f, (std::vector<double>{7, 11, 33}));
  EXPECT_EQ(job.finger.effective_d_f_max(), 40.0);
}

TEST(Job, UnknownKeySuggestsTheNearest) {
  EXPECT_EQ(error_of(std::string("finger:\n  tip_dept: 3\n") + kMinimal),
            "job.yaml:2: finger.tip_dept: unknown key 'tip_dept'; did you mean 'tip_depth'?");
  EXPECT_EQ(error_of(std::string("qualty: {}\n") + kMinimal),
            "job.yaml:1: qualty: unknown key 'qualty'; did you mean 'quality'?");
  const std::string far = error_of(std::string("zzzzzzzz: 1\n") + kMinimal);
  EXPECT_NE(far.find("unknown key 'zzzzzzzz'; valid keys here: method grasp_space finger"), std::string::npos) << far;
}

TEST(Job, WrongTypeNamesTheFieldAndTheValue) {
  EXPECT_EQ(error_of("parts:\n  - name: a\n    file: a.stl\n    mass: heavy\n"),
            "job.yaml:4: parts[0].mass: expected a number (g), found 'heavy'");
  EXPECT_EQ(error_of(std::string("quality: {robustness: {samples: 2.5}}\n") + kMinimal),
            "job.yaml:1: quality.robustness.samples: expected a whole number, found '2.5'");
}

TEST(Job, BadRanges) {
  EXPECT_EQ(error_of(std::string("grasp_space:\n  theta: {from: 0, to: 1, step: -0.1}\n") + kMinimal),
            "job.yaml:2: grasp_space.theta.step: expected a positive step, found -0.1");
  EXPECT_EQ(error_of(std::string("grasp_space:\n  y_o: {from: 5, to: -5, step: 1}\n") + kMinimal),
            "job.yaml:2: grasp_space.y_o: 'from' (5) is greater than 'to' (-5); the range would be empty");
  EXPECT_EQ(error_of(std::string("grasp_space:\n  y_o: {from: 5, step: 1}\n") + kMinimal),
            "job.yaml:2: grasp_space.y_o.to: missing; a range needs from, to and step (mm)");
  EXPECT_EQ(error_of(std::string("finger: {d_f: []}\n") + kMinimal),
            "job.yaml:1: finger.d_f: the list is empty; expected at least one spacing (mm)");
}

// SPEC §11.5's default: with quality.weights.hold unset, physical gives Q_hold 0.5 and the four
// the rest in their proportions; paper gives it none; a given hold is kept as it is.
TEST(Job, HoldWeightDefaultsByMethod) {
  QualityWeights w;
  const QualityWeights phys = w.effective(Method::physical), paper = w.effective(Method::paper);
  EXPECT_EQ(phys.hold, 0.5);
  for (double x : {phys.fc, phys.com, phys.r, phys.v}) EXPECT_EQ(x, 0.125);
  EXPECT_EQ(paper.hold, 0.0);
  for (double x : {paper.fc, paper.com, paper.r, paper.v}) EXPECT_EQ(x, 0.25);
  w = {.fc = 0.4, .com = 0.2, .r = 0.2, .v = 0.2, .hold = std::nullopt};
  const QualityWeights scaled = w.effective(Method::physical);
  EXPECT_DOUBLE_EQ(scaled.fc, 0.2);
  EXPECT_DOUBLE_EQ(scaled.com, 0.1);
  EXPECT_DOUBLE_EQ(scaled.fc + scaled.com + scaled.r + scaled.v + *scaled.hold, 1.0);
  w.hold = 0.0;
  EXPECT_EQ(w.effective(Method::physical).fc, 0.4);
  EXPECT_EQ(w.effective(Method::physical).hold, 0.0);
  // From the job file: unset, and given.
  EXPECT_EQ(parse_job(kMinimal, "job.yaml", "/jobs").quality.weights.effective(Method::physical).hold, 0.5);
  const Job given = parse_job(std::string("quality:\n  weights: {fc: 0.2, com: 0.2, r: 0.2, v: 0.2, hold: 0.2}\n") + kMinimal, "job.yaml", "/jobs");
  EXPECT_EQ(given.quality.weights.effective(given.method).hold, 0.2);
  EXPECT_EQ(given.quality.weights.effective(given.method).fc, 0.2);
  const Job paper_job = parse_job(
      std::string("method: paper\nquality:\n  weights: {fc: 0.2, com: 0.2, r: 0.2, v: 0.2, hold: 0.2}\n") + kMinimal,
      "job.yaml", "/jobs");
  try {
    paper_job.validate();
    ADD_FAILURE() << "a hold weight under paper was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("quality.weights.hold: Q_hold is method physical's measure"), std::string::npos)
        << e.what();
  }
}

TEST(Job, WeightsMustSumToOne) {
  const std::string e = error_of(std::string("quality:\n  weights: {fc: 0.5, com: 0.25, r: 0.25, v: 0.25}\n") + kMinimal);
  EXPECT_EQ(e, "job.yaml:2: quality.weights: the weights fc 0.5, com 0.25, r 0.25, v 0.25 sum to 1.25; they must sum "
               "to 1 (they are not rescaled; with hold unset, method physical gives Q_hold 0.5 and these four the rest "
               "in their proportions)");
  // Given, hold is one of the five that sum to 1: the four's defaults and hold 0.3 make 1.3.
  const std::string five = error_of(std::string("quality:\n  weights: {hold: 0.3}\n") + kMinimal);
  EXPECT_NE(five.find("the weights fc 0.25, com 0.25, r 0.25, v 0.25, hold 0.3 sum to 1.3; they must sum to 1 (they "
                      "are not rescaled)"),
            std::string::npos)
      << five;
  const std::string neg = error_of(std::string("quality:\n  weights: {fc: -0.25, com: 0.75, r: 0.25, v: 0.25}\n") + kMinimal);
  EXPECT_NE(neg.find("quality.weights.fc: expected a weight ≥ 0, found -0.25"), std::string::npos) << neg;
}

TEST(Job, PartErrors) {
  EXPECT_EQ(error_of("parts:\n  - name: a\n    file: a.stl\n    mass: 1\n  - name: a\n    file: b.stl\n    mass: 1\n"),
            "job.yaml:5: parts[1].name: 'a' is used by an earlier part; names must be unique (they key the Q_r stream)");
  EXPECT_EQ(error_of("parts:\n  - name: a\n    file: a.stl\n    mass: 1\n    friction: 0\n"),
            "job.yaml:5: parts[0].friction: expected µ > 0, found 0");
  EXPECT_EQ(error_of("parts:\n  - name: a\n    file: a.stl\n"), "job.yaml:2: parts[0].mass: missing; give the part's mass in g");
  EXPECT_EQ(error_of("parts:\n  - name: a\n    file: a.stl\n    mass: 1\n    units: inch\n"),
            "job.yaml:5: parts[0].units: expected one of mm, cm, m, in; found 'inch'");
  EXPECT_EQ(error_of("parts:\n  - name: a\n    file: a.stl\n    mass: 1\n    frction: 0.5\n"),
            "job.yaml:5: parts[0].frction: unknown key 'frction'; did you mean 'friction'?");
  EXPECT_EQ(error_of("grasp_space: {}\n"), "job.yaml:1: parts: missing; a job needs at least one part");
  EXPECT_EQ(error_of(""), "job.yaml: job: the job file is empty; expected a mapping with 'parts'");
  const std::string yaml_err = error_of("parts: [\n");
  EXPECT_NE(yaml_err.find("job.yaml:"), std::string::npos);
  EXPECT_NE(yaml_err.find("not valid YAML"), std::string::npos) << yaml_err;
}

TEST(Job, PartOptions) {
  const Job job = parse_job(
      "parts:\n  - name: a\n    file: /abs/a.stl\n    mass: 30\n    units: cm\n    up: -y\n    rotate_deg: [0, 0, 45]\n"
      "    com: [1, 2, 3]\n    friction: 0.3\n",
      "j", "/jobs");
  const PartSpec& p = job.parts[0];
  EXPECT_EQ(p.file, std::filesystem::path("/abs/a.stl"));
  EXPECT_EQ(p.load.units, LengthUnit::cm);
  EXPECT_TRUE(p.load.units_given);
  EXPECT_EQ(p.load.up, UpAxis::neg_y);
  EXPECT_EQ(p.load.rotate_deg, Vec3(0, 0, 45));
  ASSERT_TRUE(p.load.com_file.has_value());
  EXPECT_EQ(*p.load.com_file, Vec3(1, 2, 3));
  EXPECT_EQ(p.friction, 0.3);
}

TEST(Job, NearestKey) {
  EXPECT_EQ(nearest_key("wieghts", {"weights", "robustness"}), "weights");
  EXPECT_EQ(nearest_key("xyz", {"weights", "robustness"}), "");
}

}  // namespace
}  // namespace fingerforge

namespace fingerforge {
namespace {

TEST(Job, FingerShapeKeys) {
  const Job job = parse_job(std::string("finger:\n  tip_radius: 1.5\n  mount: flat\n  flat: {bolts_lateral: 3}\n") + kMinimal,
                            "j", "/");
  EXPECT_EQ(job.finger.shape.tip_radius, 1.5);
  EXPECT_EQ(job.finger.shape.mount, "flat");
  EXPECT_EQ(job.finger.shape.flat.bolts_lateral, 3);
  EXPECT_EQ(error_of(std::string("finger: {mount: gecko}\n") + kMinimal),
            "job.yaml:1: finger.mount: expected 'franka' or 'flat', found 'gecko'");
}

}  // namespace
}  // namespace fingerforge
