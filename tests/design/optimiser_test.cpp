// The design optimiser (issue 17 §3): NLopt over the design parameters given ranges, finger 1's
// tip counts enumerated outside, each evaluated design searched through the results store.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "fingerforge/core/error.hpp"
#include "fingerforge/design/job.hpp"
#include "fingerforge/design/optimise.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/part/readers.hpp"
#include "support/support.hpp"
#include "design/design_fixtures.hpp"

namespace fingerforge {
namespace {

FingerSettings finger_of(const std::string& yaml) {
  return parse_job("finger:\n" + yaml + "parts:\n  - {name: a, file: a.stl, mass: 30}\n", "job.yaml", "/tmp").finger;
}

// A smooth objective with its maximum at d_f = 21.3, offset = 3.7 (off every 1 mm step), feasible
// for the set everywhere but below d_f 8 (where 2 of 3 parts are).
DesignScore smooth(const Design& d) {
  DesignScore s;
  s.parts = 3;
  if (d.d_f < 8) {
    s.feasible_parts = 2;
    return s;
  }
  s.feasible_for_set = true;
  s.feasible_parts = 3;
  s.score = 0.9 - std::pow((d.d_f - 21.3) / 28.0, 2) - std::pow((d.offset - 3.7) / 20.0, 2) -
            (d.tips_1 == 2 ? 0.05 : 0.0) - 0.01 * std::abs(d.tip_depth - 3.0);
  return s;
}

const char* kTwoParams = "  d_f: {from: 5, to: 33, step: 1}\n  offset: {from: -10, to: 10, step: 1}\n";

TEST(Optimiser, TheObjectiveIsFsOrBelowZeroRisingWithTheFeasibleParts) {
  EXPECT_EQ(objective_of({true, 0.7, 5, 5}), 0.7);
  EXPECT_DOUBLE_EQ(objective_of({false, 0.0, 3, 5}), -0.4);
  EXPECT_DOUBLE_EQ(objective_of({false, 0.0, 0, 5}), -1.0);
  EXPECT_LT(objective_of({false, 0.0, 4, 5}), objective_of({true, 0.0, 5, 5}));
}

TEST(Optimiser, TheParametersWithMoreThanOneValueAreSearchedBetweenTheirExtremes) {
  const FingerSettings f =
      finger_of("  d_f: [31, 9, 17]\n  offset: 2\n  tip_depth: {from: 2, to: 4, step: 0.5}\n  tips_1: [1, 2]\n"
                "  d_1: [8, 12]\n");
  const auto one = continuous_parameters(f, 1);
  ASSERT_EQ(one.size(), 2u);
  EXPECT_EQ(one[0].name, "d_f");
  EXPECT_EQ(one[0].lo, 9);
  EXPECT_EQ(one[0].hi, 31);
  EXPECT_EQ(one[0].step, 8);
  EXPECT_EQ(one[1].name, "tip_depth");
  EXPECT_EQ(one[1].step, 0.5);
  const auto two = continuous_parameters(f, 2);  // d_1 only for finger 1 with two tips
  ASSERT_EQ(two.size(), 3u);
  EXPECT_EQ(two[2].name, "d_1");
  EXPECT_EQ(two[2].lo, 8);
  EXPECT_EQ(two[2].hi, 12);
}

TEST(Optimiser, OffTheStepsItFindsTheMaximumBetweenGridValues) {
  const FingerSettings f = finger_of(kTwoParams);
  OptimiserSettings o;
  o.method = "nlopt";
  o.on_steps = false;
  o.max_evaluations = 150;
  const OptimiserTrace t = optimise_designs(f, o, smooth);
  ASSERT_FALSE(t.evaluations.empty());
  EXPECT_LE(t.evaluations.size(), 150u);
  const OptimiserEvaluation* best = best_evaluation(t);
  ASSERT_NE(best, nullptr);
  // The grid's best (21, 4) scores 0.9 − (0.3/28)² − (0.3/20)² = 0.89966; the optimum is 0.9.
  EXPECT_GT(best->objective, 0.8999);
  EXPECT_NEAR(best->design.d_f, 21.3, 0.3);
  EXPECT_NEAR(best->design.offset, 3.7, 0.6);
  std::set<std::tuple<double, double>> seen;
  for (const OptimiserEvaluation& e : t.evaluations) {
    EXPECT_TRUE(seen.emplace(e.design.d_f, e.design.offset).second) << "each design is evaluated once";
    EXPECT_GE(e.design.d_f, 5);
    EXPECT_LE(e.design.d_f, 33);
    EXPECT_NEAR(e.design.d_f * 100, std::round(e.design.d_f * 100), 1e-6) << "to 0.01 mm";
    EXPECT_EQ(e.objective, objective_of(e.score));
  }
  EXPECT_GE(t.requests, t.evaluations.size());
}

TEST(Optimiser, OnTheStepsItEvaluatesOnlyTheJobsValuesAndFindsTheGridsBest) {
  const FingerSettings f = finger_of(kTwoParams);
  OptimiserSettings o;
  o.method = "nlopt";
  o.max_evaluations = 60;  // of the grid's 29 × 21 = 609
  const OptimiserTrace t = optimise_designs(f, o, smooth);
  EXPECT_LE(t.evaluations.size(), 60u);
  for (const OptimiserEvaluation& e : t.evaluations) {
    EXPECT_TRUE(std::find(f.d_f.begin(), f.d_f.end(), e.design.d_f) != f.d_f.end()) << e.design.d_f;
    EXPECT_TRUE(std::find(f.offset.values.begin(), f.offset.values.end(), e.design.offset) != f.offset.values.end());
  }
  // The grid's best, by brute force over every design.
  double grid_best = -2;
  for (const Design& d : design_space(f)) grid_best = std::max(grid_best, objective_of(smooth(d)));
  ASSERT_NE(best_evaluation(t), nullptr);
  EXPECT_EQ(best_evaluation(t)->objective, grid_best);
  EXPECT_EQ(best_evaluation(t)->design.d_f, 21);
  EXPECT_EQ(best_evaluation(t)->design.offset, 4);
}

TEST(Optimiser, EveryAlgorithmAndPolishKeepsItsBudgetAndIsDeterministic) {
  const FingerSettings f = finger_of(std::string(kTwoParams) + "  tip_depth: {from: 2, to: 5, step: 0.5}\n");
  for (const char* algorithm : {"direct_l", "crs2", "esch"}) {
    for (const char* polish : {"bobyqa", "neldermead", "none"}) {
      OptimiserSettings o;
      o.method = "nlopt";
      o.algorithm = algorithm;
      o.polish = polish;
      o.max_evaluations = 40;
      o.seed = 7;
      const std::string where = std::string(algorithm) + " + " + polish;
      const OptimiserTrace a = optimise_designs(f, o, smooth);
      const OptimiserTrace b = optimise_designs(f, o, smooth);
      ASSERT_EQ(a.evaluations.size(), b.evaluations.size()) << where;
      EXPECT_LE(a.evaluations.size(), 40u) << where;
      EXPECT_GE(a.evaluations.size(), 10u) << where;
      for (std::size_t i = 0; i < a.evaluations.size(); ++i) {
        EXPECT_EQ(a.evaluations[i].design, b.evaluations[i].design) << where << " evaluation " << i;
      }
      bool polished = false;
      for (const OptimiserEvaluation& e : a.evaluations) polished = polished || e.stage == "polish";
      EXPECT_EQ(polished, std::string(polish) != "none") << where;
      EXPECT_GT(best_evaluation(a)->objective, 0.85) << where;
    }
  }
  // The stochastic algorithms follow their seed.
  OptimiserSettings o;
  o.method = "nlopt";
  o.algorithm = "crs2";
  o.max_evaluations = 40;
  o.seed = 1;
  const OptimiserTrace s1 = optimise_designs(f, o, smooth);
  o.seed = 2;
  const OptimiserTrace s2 = optimise_designs(f, o, smooth);
  bool differ = s1.evaluations.size() != s2.evaluations.size();
  for (std::size_t i = 0; !differ && i < s1.evaluations.size(); ++i) {
    differ = !(s1.evaluations[i].design == s2.evaluations[i].design);
  }
  EXPECT_TRUE(differ);
}

TEST(Optimiser, FingerOnesTipCountsAreEnumeratedAndShareTheBudget) {
  const FingerSettings f = finger_of(std::string(kTwoParams) + "  tips_1: [1, 2]\n  d_1: 10\n");
  OptimiserSettings o;
  o.method = "nlopt";
  o.max_evaluations = 41;
  const OptimiserTrace t = optimise_designs(f, o, smooth);
  std::size_t ones = 0, twos = 0;
  for (const OptimiserEvaluation& e : t.evaluations) {
    (e.design.tips_1 == 1 ? ones : twos) += 1;
    EXPECT_EQ(e.design.d_1, e.design.tips_1 == 2 ? 10.0 : 0.0);
  }
  EXPECT_LE(ones, 21u);  // the first count takes the odd one
  EXPECT_LE(twos, 20u);
  EXPECT_GT(ones, 5u);
  EXPECT_GT(twos, 5u);
  EXPECT_EQ(best_evaluation(t)->design.tips_1, 1);  // two tips score 0.05 less here
}

TEST(Optimiser, AnEvaluationsErrorReachesTheCallerUnchanged) {
  const FingerSettings f = finger_of(kTwoParams);
  OptimiserSettings o;
  o.method = "nlopt";
  int calls = 0;
  try {
    (void)optimise_designs(f, o, [&](const Design& d) -> DesignScore {
      if (++calls == 3) throw InputError("part 'a': the store is full");
      return smooth(d);
    });
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "part 'a': the store is full");
  }
  EXPECT_EQ(calls, 3);
}

TEST(Optimiser, TheJobKeysAreReadAndCheckedWithTheirNames) {
  const auto job = [](const std::string& optimiser, const std::string& finger = kTwoParams) {
    return parse_job("finger:\n" + finger + "optimiser:\n" + optimiser + "parts:\n  - {name: a, file: a.stl, mass: 30}\n",
                     "job.yaml", "/tmp");
  };
  const Job j = job("  method: nlopt\n  algorithm: crs2\n  polish: none\n  max_evaluations: 90\n  seed: 4\n"
                    "  on_steps: false\n");
  EXPECT_TRUE(j.optimiser.nlopt());
  EXPECT_EQ(j.optimiser.algorithm, "crs2");
  EXPECT_EQ(j.optimiser.polish, "none");
  EXPECT_EQ(j.optimiser.max_evaluations, 90);
  EXPECT_EQ(j.optimiser.seed, 4u);
  EXPECT_FALSE(j.optimiser.effective_on_steps());
  auto error = [&](const std::string& optimiser, const std::string& finger = kTwoParams) {
    try {
      job(optimiser, finger).validate();  // the file's keys when read; across sections when run
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error("  method: simplex\n").find("optimiser.method: expected 'grid' or 'nlopt'"), std::string::npos)
      << error("  method: simplex\n");
  EXPECT_NE(error("  method: nlopt\n  algorithm: cobyla\n").find("optimiser.algorithm"), std::string::npos);
  EXPECT_NE(error("  method: nlopt\n  max_evaluations: 0\n").find("optimiser.max_evaluations"), std::string::npos);
  EXPECT_NE(error("  method: nlopt\n", "  d_f: [21]\n").find("optimiser.method: nlopt searches the parameters"),
            std::string::npos)
      << error("  method: nlopt\n", "  d_f: [21]\n");
  // A grid run's settings JSON is as it was; an nlopt run's records the optimiser.
  EXPECT_FALSE(job_settings_json(job("  method: grid\n")).contains("optimiser"));
  EXPECT_EQ(job_settings_json(j).at("optimiser").at("algorithm"), "crs2");
}

// The memo of each (part, θ) kept between one-design searches (ThetaMemo) is memoisation only:
// designs searched one at a time through it, in an order that revisits lateral offsets and
// solved θs, give every pose's outcome bit for bit as the search of all designs at once.
TEST(Optimiser, TheThetaMemoBetweenSearchesChangesNoOutcome) {
  Job job;
  job.method = Method::physical;
  job.gripper.opening_max = 150;
  job.grasp_space.theta = {0.0, 3.1, 0.1};
  job.grasp_space.y_o = {-4, 4, 2};
  job.finger.d_f = {9, 17, 25, 31};
  job.finger.offset = {-3, 0, 2};
  job.finger.tips_1 = {1, 2};
  job.finger.d_1 = {8};
  job.finger.validate("finger");
  const std::vector<PreparedPart> parts = {
      test::prepared_mesh("e", test::extrude_polygon(test::ellipse_polygon(40, 26, 160), 0, 20), job),
      test::prepared_mesh("b", test::box_mesh(60, 40, 20, Vec3(-30, -20, 0)), job)};
  const SearchResult all = run_search(parts, job);
  const std::size_t nt = all.grid.theta.size();
  std::vector<SearchTask> tasks;
  for (std::size_t pi = 0; pi < parts.size(); ++pi) {
    for (std::size_t ti = 0; ti < nt; ++ti) tasks.push_back({pi, ti});
  }
  std::vector<ThetaMemo> memos(parts.size() * nt);
  std::size_t feasible = 0;
  for (int pass = 0; pass < 2; ++pass) {  // the second pass finds every query in the memos
    for (std::size_t k = 0; k < all.designs.size(); ++k) {
      const std::size_t di = (k * 7 + static_cast<std::size_t>(pass)) % all.designs.size();
      const std::vector<Design> one{all.designs[di]};
      SearchResult r;
      SearchLoop loop(parts, job, grasp::LpBackend::in_house, r, &one);
      loop.set_memos(&memos);
      loop.run(tasks);
      for (std::size_t pi = 0; pi < parts.size(); ++pi) {
        for (std::size_t pose = 0; pose < r.outcomes.poses(); ++pose) {
          const PoseOutcome a = all.outcomes.at(pi, di, pose), b = r.outcomes.at(pi, 0, pose);
          ASSERT_EQ(a.check, b.check) << di << " " << pose;
          if (!a.feasible()) continue;
          feasible += pass == 0;
          EXPECT_EQ(a.s, b.s);
          EXPECT_EQ(a.m.q_net, b.m.q_net);
          EXPECT_EQ(a.m.q_r, b.m.q_r);
          EXPECT_EQ(a.solved_theta, b.solved_theta);
        }
      }
    }
  }
  EXPECT_GT(feasible, 100u);
  EXPECT_FALSE(memos.front().line_hits.empty());
}

// The whole run: each evaluated design is a grid design (on_steps) whose FS is the grid run's,
// through the store; a rerun computes nothing; the result is the same on 1 and 2 threads.
TEST(Optimiser, ARunEvaluatesGridDesignsThroughTheStore) {
  test::TempDir tmp("ff-opt");
  write_stl_binary(test::extrude_polygon(test::ellipse_polygon(45, 30, 200), 0, 20), tmp / "e.stl");
  write_stl_binary(test::box_mesh(60, 40, 20), tmp / "b.stl");
  const std::string base =
      "method: physical\ngripper: {opening: {max: 150}}\n"
      "grasp_space: {theta: {from: 0, to: 3.1, step: 0.1}, y_o: {from: -4, to: 4, step: 2}}\n"
      "finger: {d_f: {from: 9, to: 31, step: 2}, offset: {from: -4, to: 4, step: 1}}\n"
      "parts:\n  - {name: e, file: e.stl, mass: 100}\n  - {name: b, file: b.stl, mass: 100}\n";
  DesignRunOptions o;
  o.threads = 2;
  o.write_outputs = false;
  o.out_dir = tmp / "grid";
  o.db = tmp / "ff.db";
  const DesignRun grid = run_design(parse_job(base, "job.yaml", tmp.path()), o);
  ASSERT_EQ(grid.result.designs.size(), 12u * 9u);
  o.out_dir = tmp / "opt";
  const Job job = parse_job(base + "optimiser: {method: nlopt, max_evaluations: 20}\n", "job.yaml", tmp.path());
  const DesignRun opt = run_design(job, o);
  ASSERT_TRUE(opt.optimiser.has_value());
  const OptimiserTrace& t = *opt.optimiser;
  ASSERT_GT(t.evaluations.size(), 5u);
  EXPECT_LE(t.evaluations.size(), 20u);
  ASSERT_EQ(opt.result.designs.size(), t.evaluations.size());
  EXPECT_TRUE(std::is_sorted(opt.result.designs.begin(), opt.result.designs.end(), [](const Design& a, const Design& b) {
    return std::tuple(a.offset, a.d_f) < std::tuple(b.offset, b.d_f);
  }));
  for (const OptimiserEvaluation& e : t.evaluations) {
    const auto g = std::find(grid.result.designs.begin(), grid.result.designs.end(), e.design);
    ASSERT_NE(g, grid.result.designs.end()) << design_label(e.design, job.finger);
    const DesignSummary& gs = grid.result.summaries[static_cast<std::size_t>(g - grid.result.designs.begin())];
    EXPECT_EQ(e.score.feasible_for_set, gs.feasible_for_set);
    EXPECT_EQ(e.score.score, gs.score);
    const auto r = std::find(opt.result.designs.begin(), opt.result.designs.end(), e.design);
    EXPECT_EQ(opt.result.summaries[static_cast<std::size_t>(r - opt.result.designs.begin())].score, gs.score);
  }
  // Every row came from the grid run's store.
  EXPECT_EQ(opt.computed_rows, 0u);
  EXPECT_EQ(opt.reused_rows, 2u * t.evaluations.size() * opt.result.grid.size());
  // The chosen design is the trace's best.
  ASSERT_TRUE(opt.result.chosen.has_value());
  EXPECT_EQ(opt.result.designs[*opt.result.chosen], best_evaluation(t)->design);
  // On a fresh store and one thread: the same designs, the same result.
  DesignRunOptions one = o;
  one.threads = 1;
  one.out_dir = tmp / "one";
  one.db = tmp / "one.db";
  const DesignRun single = run_design(job, one);
  EXPECT_GT(single.computed_rows, 0u);
  ASSERT_EQ(single.optimiser->evaluations.size(), t.evaluations.size());
  for (std::size_t i = 0; i < t.evaluations.size(); ++i) {
    EXPECT_EQ(single.optimiser->evaluations[i].design, t.evaluations[i].design) << i;
    EXPECT_EQ(single.optimiser->evaluations[i].objective, t.evaluations[i].objective) << i;
  }
  auto body = [](const DesignRun& r) {
    nlohmann::json j = result_json(r);
    j.erase("provenance");
    return j.dump();
  };
  EXPECT_EQ(body(single), body(opt));
  // A larger budget keeps the first evaluations of the global stage, and reuses their rows.
  const Job more = parse_job(base + "optimiser: {method: nlopt, max_evaluations: 40}\n", "job.yaml", tmp.path());
  one.out_dir = tmp / "one";
  const DesignRun larger = run_design(more, one);
  EXPECT_GT(larger.optimiser->evaluations.size(), t.evaluations.size());
  EXPECT_GT(larger.reused_rows, 0u);
  EXPECT_EQ(larger.optimiser->evaluations[0].design, t.evaluations[0].design);
}

}  // namespace
}  // namespace fingerforge
