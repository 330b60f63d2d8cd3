// A job's part entries (issue 13 items 3–4): the scale key, and masses and friction
// coefficients beyond physical sense refused with the field, the value and the limit.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fingerforge/core/error.hpp"
#include "fingerforge/design/job.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/part/readers.hpp"
#include "support/job_error.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;

std::string part_yaml(const std::string& extra) {
  return "parts:\n  - name: a\n    file: a.stl\n    mass: 30\n" + extra;
}

std::string error_of(const std::string& yaml) { return test::job_error(yaml); }

std::string validate_error(const Job& job) {
  try {
    job.validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JobPart, ScaleIsReadAndDefaultsToOne) {
  EXPECT_EQ(parse_job(part_yaml(""), "job.yaml", "/jobs").parts[0].load.scale, 1.0);
  EXPECT_EQ(parse_job(part_yaml("    scale: 60\n"), "job.yaml", "/jobs").parts[0].load.scale, 60.0);
  EXPECT_EQ(parse_job(part_yaml("    scale: 2.5e-2\n"), "job.yaml", "/jobs").parts[0].load.scale, 0.025);
  // The printed defaults carry it, at its default.
  EXPECT_EQ(parse_job(default_job_yaml(), "defaults.yaml", "/d").parts[0].load.scale, 1.0);
  EXPECT_NE(default_job_yaml().find("    scale: 1 "), std::string::npos);
}

TEST(JobPart, ScaleMustBeAFiniteFactorAboveZero) {
  EXPECT_EQ(error_of(part_yaml("    scale: 0\n")), "job.yaml:5: parts[0].scale: expected a factor > 0, found 0");
  EXPECT_EQ(error_of(part_yaml("    scale: -2\n")), "job.yaml:5: parts[0].scale: expected a factor > 0, found -2");
  EXPECT_EQ(error_of(part_yaml("    scale: .inf\n")), "job.yaml:5: parts[0].scale: expected a number (factor), found '.inf'");
  EXPECT_EQ(error_of(part_yaml("    scale: big\n")), "job.yaml:5: parts[0].scale: expected a number (factor), found 'big'");
  EXPECT_EQ(error_of(part_yaml("    scael: 2\n")), "job.yaml:5: parts[0].scael: unknown key 'scael'; did you mean 'scale'?");
}

TEST(JobPart, MassBeyondTenTonnesIsRefused) {
  EXPECT_EQ(error_of("parts:\n  - name: a\n    file: a.stl\n    mass: 1e12\n"),
            "job.yaml:4: parts[0].mass: expected at most 10000000 g (10 t), found 1e12 g");
  // The limit itself is a mass (a 10 t casting); just above it is not.
  EXPECT_EQ(parse_job("parts:\n  - name: a\n    file: a.stl\n    mass: 1e7\n", "job.yaml", "/j").parts[0].mass_g, 1e7);
  EXPECT_EQ(error_of("parts:\n  - name: a\n    file: a.stl\n    mass: 10000001\n"),
            "job.yaml:4: parts[0].mass: expected at most 10000000 g (10 t), found 10000001 g");
}

TEST(JobPart, FrictionBeyondTenIsRefused) {
  EXPECT_EQ(error_of(part_yaml("    friction: 1e9\n")), "job.yaml:5: parts[0].friction: expected µ ≤ 10, found 1e9");
  EXPECT_EQ(error_of(part_yaml("    friction: 60\n")), "job.yaml:5: parts[0].friction: expected µ ≤ 10, found 60");
  EXPECT_EQ(parse_job(part_yaml("    friction: 10\n"), "job.yaml", "/j").parts[0].friction, 10.0);
}

TEST(JobPart, ValidateRefusesTheSameLimitsInAJobBuiltInCode) {
  Job job;
  PartSpec p;
  p.name = "a";
  p.file = "/j/a.stl";
  p.mass_g = 1e12;
  job.parts.push_back(p);
  EXPECT_EQ(validate_error(job), "parts[0].mass: expected at most 10000000 g (10 t), found 1e+12 g");
  job.parts[0].mass_g = 300;
  job.parts[0].friction = 1e9;
  EXPECT_EQ(validate_error(job), "parts[0].friction: expected µ ≤ 10, found 1e+09");
  job.parts[0].friction = 0.6;
  EXPECT_EQ(validate_error(job), "");
}

// The ε the summaries compute (a Qhull hull each) are kept in the store with the rows: a
// rerun takes them and computes none, with the same results; another grid of the same part
// takes the ones at its poses (issue 16).
TEST(JobPart, RerunTakesTheStoredEpsilons) {
  test::TempDir tmp("ff-eps");
  write_stl_binary(test::extrude_polygon(test::ellipse_polygon(45, 30, 400), 0, 20), tmp / "e.stl");
  auto job_of = [&](double y_step) {
    return parse_job("method: paper\ngrasp_space: {theta: {from: 0, to: 6.2, step: 0.1}, y_o: {from: -4, to: 4, step: " +
                         std::to_string(y_step) + "}}\nfinger: {d_f: [11, 21]}\nparts:\n  - name: e\n    file: e.stl\n    mass: 100\n",
                     "job.yaml", tmp.path());
  };
  DesignRunOptions o;
  o.threads = 2;
  o.out_dir = tmp / "out";
  const DesignRun first = run_design(job_of(2), o);
  ASSERT_TRUE(first.result.chosen.has_value());
  EXPECT_GT(first.epsilons_computed, 2u);
  const DesignRun again = run_design(job_of(2), o);
  EXPECT_EQ(again.computed_rows, 0u);
  EXPECT_EQ(again.epsilons_computed, 0u);
  for (std::size_t di = 0; di < first.result.summaries.size(); ++di) {
    EXPECT_EQ(again.result.summaries[di].parts[0].best_epsilon, first.result.summaries[di].parts[0].best_epsilon);
  }
  ASSERT_EQ(again.result.comparison.parts.size(), 1u);
  const auto& a = again.result.comparison.parts[0].by_epsilon;
  const auto& b = first.result.comparison.parts[0].by_epsilon;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].epsilon, b[i].epsilon);
    EXPECT_EQ(a[i].pose, b[i].pose);
  }
  // A finer y_o grid over the same part: the poses it shares keep their ε, the new ones are
  // computed, and every ε is what a store without any gives.
  const DesignRun finer = run_design(job_of(1), o);
  DesignRunOptions fresh = o;
  fresh.out_dir = tmp / "fresh";
  const DesignRun clean = run_design(job_of(1), fresh);
  EXPECT_LT(finer.epsilons_computed, clean.epsilons_computed);
  for (std::size_t di = 0; di < clean.result.summaries.size(); ++di) {
    EXPECT_EQ(finer.result.summaries[di].parts[0].best_epsilon, clean.result.summaries[di].parts[0].best_epsilon);
  }
  const auto& f = finer.result.comparison.parts[0].by_epsilon;
  const auto& c = clean.result.comparison.parts[0].by_epsilon;
  ASSERT_EQ(f.size(), c.size());
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_EQ(f[i].epsilon, c[i].epsilon);
}

// The run's settings name the scale only when it is not 1, so that the settings (and every
// output that shows them) of a job without it stay byte-identical.
TEST(JobPart, SettingsJsonNamesTheScaleOnlyWhenGiven) {
  Job job = parse_job(part_yaml(""), "job.yaml", "/jobs");
  EXPECT_FALSE(job_settings_json(job).at("parts").at(0).contains("scale"));
  job.parts[0].load.scale = 60;
  EXPECT_EQ(job_settings_json(job).at("parts").at(0).at("scale"), 60.0);
}

// A normalised mesh (a 1-unit plate) run with scale 64 is the 64 mm plate: the same result
// as the plate written at 64 mm (a power of 2, so the scaled mesh is the same to the bit).
TEST(JobPart, ScaledPartRunsLikeThePartAtFullSize) {
  test::TempDir tmp("ff-scale");
  write_stl_binary(test::extrude_polygon(test::rectangle_polygon(1, 0.5), 0, 0.25), tmp / "unit.stl");
  write_stl_binary(test::extrude_polygon(test::rectangle_polygon(64, 32), 0, 16), tmp / "full.stl");
  auto job_of = [&](const std::string& file, const std::string& extra) {
    return parse_job("grasp_space: {theta: {from: 0, to: 3.0, step: 0.5}, y_o: {from: -4, to: 4, step: 4}}\n"
                     "finger: {d_f: [11, 21]}\nparts:\n  - name: p\n    file: " + file + "\n    mass: 100\n" + extra,
                     "job.yaml", tmp.path());
  };
  DesignRunOptions o;
  o.threads = 1;
  o.out_dir = tmp / "scaled";
  const DesignRun scaled = run_design(job_of("unit.stl", "    scale: 64\n"), o);
  o.out_dir = tmp / "full";
  const DesignRun full = run_design(job_of("full.stl", ""), o);
  ASSERT_EQ(scaled.result.summaries.size(), 2u);
  for (std::size_t di = 0; di < 2; ++di) {
    const auto& a = scaled.result.summaries[di].parts[0];
    const auto& b = full.result.summaries[di].parts[0];
    EXPECT_EQ(a.feasible, b.feasible) << di;
    ASSERT_EQ(a.best.has_value(), b.best.has_value());
    if (!a.best) continue;
    EXPECT_EQ(*a.best, *b.best);
    EXPECT_EQ(scaled.result.outcomes.at(0, di, *a.best).m.q_net, full.result.outcomes.at(0, di, *b.best).m.q_net);
  }
  EXPECT_GT(full.result.summaries[0].parts[0].feasible, 0u);
}

}  // namespace
}  // namespace fingerforge
