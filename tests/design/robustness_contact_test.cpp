// Q_r with SPEC §11.4's contact check (quality.robustness.contact_check, issue 15 §4): a
// perturbed pose counts only if it also passes checks 1, 2, 3 (paper) or §11.2 (physical) and
// 4 there. Hand-derived counts on a box, the method defaults, both variants in result.json,
// the results store never reusing rows of the other value, and thread-count determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "fingerforge/core/random_stream.hpp"
#include "fingerforge/core/rules.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/design/search.hpp"
#include "fingerforge/part/readers.hpp"
#include "support/support.hpp"
#include "design/design_fixtures.hpp"

namespace fingerforge {
namespace {

PreparedPart prepared(const std::string& name, const TriangleMesh& mesh, const Job& job) {
  return test::prepared_mesh(name, mesh, job);
}

// The 60 × 50 × 18 mm box; in O it is [−30, 30] × [−25, 25] × [−9, 9], the contact plane z = 4.
TriangleMesh box() { return test::box_mesh(60, 50, 18, Vec3(3, -7, 1)); }

Job box_job(Method method, double tau) {
  Job job;
  job.method = method;
  job.finger.d_f = {30};
  job.finger.contact_tolerance = tau;
  return job;
}

// The draws of the pose (θ, y_o) = (0, 0) of part "box" (SPEC §6, seed 0) whose turn θ'
// keeps finger 2's tips within τ: at (θ', y'), both tips (lateral y' ± 15) meet the face
// x = 30 at s = (30 + l·sin θ')/cos θ', so |s_2 − s_3| = d_f·|tan θ'| = 30·|tan θ'|.
int draws_within(double tau) {
  const std::uint64_t key = pose_key(0, fnv1a64("box"), 0.0, 0.0);
  int n = 0;
  for (std::uint64_t j = 0; j < 10; ++j) {
    const PoseDraw d = pose_draw(key, j, 0.05, 0.5);
    // Every draw keeps the three lines on the faces x = ±30: a tip at lateral l meets the face
    // x = 30 while |l| < 25·cos θ' − 30·|sin θ'| (its corners' offsets), and |y'| + 15 stays below.
    EXPECT_LT(std::abs(d.d_y) + 15, 25 * std::cos(d.d_theta) - 30 * std::abs(std::sin(d.d_theta))) << j;
    if (30 * std::abs(std::tan(d.d_theta)) <= tau + 1e-9) ++n;
  }
  return n;
}

TEST(RobustnessContactCheck, TheDrawsOfTheBoxPoseByHand) {
  // 30·|tan θ'_j| for j = 0 … 9: 0.178, 1.009, 0.750, 1.360, 0.766, 0.632, 0.257, 3.568,
  // 0.884, 0.311 mm (θ'_7 = −0.118 rad). So 7 draws keep the tips within τ = 1 mm, none
  // within τ = 0.1 mm, 9 within τ = 1.5 mm.
  EXPECT_EQ(draws_within(1.0), 7);
  EXPECT_EQ(draws_within(0.1), 0);
  EXPECT_EQ(draws_within(1.5), 9);
}

TEST(RobustnessContactCheck, TurnedTipsThatFailContactFeasibilityDoNotCount) {
  // Without the check every perturbed pose counts: its three lines hit the faces x = ±30 and
  // the contacts (two on one face, one on the other, normals ±x_O) are in force closure with
  // Q_fc ≥ α. With it, only the draws that keep finger 2's tips within τ (above) count. The
  // box is far from finger collision (h_2 ≤ 7·|tan θ'| < 1 mm: the plate reaches 22 mm to each
  // side, the tips 15), the finger base (h = 0) and the stroke (opening 60 mm), so under either
  // method the difference is check 2 alone.
  for (const Method m : {Method::paper, Method::physical}) {
    for (const auto& [tau, want] : {std::pair{1.0, 0.7}, {0.1, 0.0}, {1.5, 0.9}}) {
      const Job job = box_job(m, tau);
      const PreparedPart p = prepared("box", box(), job);
      const FingerShape shape = finger_shape(job.finger, 30);
      SearchWorkspace ws;
      const std::string what = std::string(method_name(m)) + " tau " + std::to_string(tau);
      EXPECT_EQ(robustness(p, job, GraspPose{0, 0}, shape, ws, false), 1.0) << what;
      EXPECT_EQ(robustness(p, job, GraspPose{0, 0}, shape, ws, true), want) << what;
      // The same draws in the same order: every draw queried its three lines, either way.
      EXPECT_EQ(ws.line_queries, 60u) << what;
    }
  }
}

TEST(RobustnessContactCheck, TheMethodsDefaultsAndAnExplicitValue) {
  // In the search: under paper Q_r is SPEC §6's (lines), under physical §11.4's, and an
  // explicit value is honoured under either method; Q_net moves by w_r × ΔQ_r.
  for (const Method m : {Method::paper, Method::physical}) {
    for (const std::optional<bool> setting : {std::optional<bool>{}, std::optional<bool>{true}, std::optional<bool>{false}}) {
      Job job = box_job(m, 1.0);
      job.grasp_space.theta = {0.0, 0.0, 0.1};
      job.grasp_space.y_o = {0.0, 0.0, 1.0};
      job.quality.robustness.contact_check = setting;
      const bool on = setting.value_or(m == Method::physical);
      const PreparedPart p = prepared("box", box(), job);
      const SearchResult r = run_search({p}, job);
      const std::string what = std::string(method_name(m)) + (setting ? (*setting ? " true" : " false") : " null");
      ASSERT_TRUE(r.outcomes.feasible(0, 0, 0)) << what;
      const PoseOutcome o = r.outcomes.at(0, 0, 0);
      EXPECT_EQ(o.m.q_r, on ? 0.7 : 1.0) << what;
      const QualityWeights w = job.quality.weights.effective(m);  // physical: Q_hold's 0.5, the four 0.125
      EXPECT_NEAR(o.m.q_net, q_net(w, o.m.q_fc, o.m.q_com, on ? 0.7 : 1.0, o.m.q_v, o.m.q_hold), 1e-15) << what;
      // Both variants for the reported grasps, whichever is in Q_net.
      const PartDesignSummary& s = r.summaries[0].parts[0];
      ASSERT_TRUE(s.best_q_r && s.worst_q_r) << what;
      EXPECT_EQ(s.best_q_r->lines, 1.0) << what;
      EXPECT_EQ(s.best_q_r->contact_check, 0.7) << what;
    }
  }
}

TEST(RobustnessContactCheck, EveryFeasiblePoseUsesTheMethodsVariant) {
  // The whole default grid on the box (τ = 1 mm so that many poses are feasible): each
  // feasible pose's Q_r is robustness() with the method's default, and where the two variants
  // differ the contact check's is the lower (it only adds conditions).
  for (const Method m : {Method::paper, Method::physical}) {
    const Job job = box_job(m, 1.0);
    const PreparedPart p = prepared("box", box(), job);
    const SearchResult r = run_search({p}, job);
    const FingerShape shape = finger_shape(job.finger, 30);
    SearchWorkspace ws;
    std::size_t feasible = 0, lower = 0;
    r.outcomes.for_each_feasible(0, 0, [&](std::size_t k, const PoseOutcome& o) {
      ++feasible;
      const GraspPose pose = pose_of(r.grid, k, o);  // a solved θ under physical (issue 17 §2)
      const double lines = robustness(p, job, pose, shape, ws, false);
      const double checked = robustness(p, job, pose, shape, ws, true);
      EXPECT_EQ(o.m.q_r, m == Method::physical ? checked : lines) << k;
      EXPECT_LE(checked, lines) << k;
      lower += checked < lines;
    });
    std::printf("[contact_check] %s: %zu feasible poses, %zu with a lower Q_r under the check\n", method_name(m),
                feasible, lower);
    EXPECT_GT(feasible, 20u) << method_name(m);
    EXPECT_GT(lower, feasible / 2) << method_name(m);
  }
}

TEST(RobustnessContactCheck, TheSameOnOneThreadAndOnTwo) {
  // Two parts (the box and an ellipse prism), three designs, physical with the check and paper
  // with it on: every outcome and both reported variants bit for bit.
  for (const Method m : {Method::physical, Method::paper}) {
    Job job;
    job.method = m;
    job.finger.d_f = {5, 15, 25};
    job.finger.contact_tolerance = 0.5;
    job.quality.robustness.contact_check = true;
    const std::vector<PreparedPart> parts = {
        prepared("box", box(), job),
        prepared("ellipse", test::extrude_polygon(test::ellipse_polygon(30, 20, 90), -8, 8), job)};
    SearchOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const SearchResult a = run_search(parts, job, one);
    const SearchResult b = run_search(parts, job, two);
    std::size_t feasible = 0;
    for (std::size_t pi = 0; pi < parts.size(); ++pi) {
      for (std::size_t di = 0; di < job.finger.d_f.size(); ++di) {
        for (std::size_t k = 0; k < a.outcomes.poses(); ++k) {
          ASSERT_EQ(a.outcomes.check(pi, di, k), b.outcomes.check(pi, di, k));
          if (!a.outcomes.feasible(pi, di, k)) continue;
          ++feasible;
          EXPECT_EQ(a.outcomes.at(pi, di, k).m.q_r, b.outcomes.at(pi, di, k).m.q_r);
          EXPECT_EQ(a.outcomes.at(pi, di, k).m.q_net, b.outcomes.at(pi, di, k).m.q_net);
        }
        const PartDesignSummary& sa = a.summaries[di].parts[pi];
        const PartDesignSummary& sb = b.summaries[di].parts[pi];
        ASSERT_EQ(sa.best, sb.best);
        ASSERT_EQ(sa.best_q_r.has_value(), sb.best_q_r.has_value());
        if (sa.best_q_r) {
          EXPECT_EQ(sa.best_q_r->lines, sb.best_q_r->lines);
          EXPECT_EQ(sa.best_q_r->contact_check, sb.best_q_r->contact_check);
        }
      }
    }
    EXPECT_GT(feasible, 100u) << method_name(m);
  }
}

TEST(RobustnessContactCheck, TheStoreNeverReusesRowsOfTheOtherValue) {
  // part_cache_key: the value in force keys the rows; off keeps the keys rows always had.
  Job job = box_job(Method::physical, 1.0);
  const PreparedPart p = prepared("box", box(), job);
  const std::string physical_on = part_cache_key(p, job, grasp::LpBackend::in_house);
  job.quality.robustness.contact_check = true;
  EXPECT_EQ(part_cache_key(p, job, grasp::LpBackend::in_house), physical_on);
  job.quality.robustness.contact_check = false;
  EXPECT_NE(part_cache_key(p, job, grasp::LpBackend::in_house), physical_on);
  job.method = Method::paper;
  job.quality.robustness.contact_check = std::nullopt;
  const std::string paper_off = part_cache_key(p, job, grasp::LpBackend::in_house);
  job.quality.robustness.contact_check = false;
  EXPECT_EQ(part_cache_key(p, job, grasp::LpBackend::in_house), paper_off);
  job.quality.robustness.contact_check = true;
  EXPECT_NE(part_cache_key(p, job, grasp::LpBackend::in_house), paper_off);

  // And through a results store: a run with the other value computes every row again.
  test::TempDir tmp("ff-robust");
  write_stl_binary(box(), tmp / "box.stl");
  auto run = [&](const std::string& extra, const char* out) {
    const Job j = parse_job("grasp_space: {theta: {from: 0, to: 0.3, step: 0.1}, y_o: {from: 0, to: 0, step: 1}}\n"
                            "finger: {d_f: [30], contact_tolerance: 1}\n" + extra +
                                "parts:\n  - name: box\n    file: box.stl\n    units: mm\n    mass: 100\n",
                            "job.yaml", tmp.path());
    DesignRunOptions o;
    o.threads = 1;
    o.out_dir = tmp / out;
    o.db = tmp / "shared.db";
    return run_design(j, o);
  };
  const DesignRun on = run("", "a");
  EXPECT_EQ(on.reused_rows, 0u);
  EXPECT_EQ(on.computed_rows, 4u);
  const DesignRun off = run("quality: {robustness: {contact_check: false}}\n", "b");
  EXPECT_EQ(off.reused_rows, 0u);
  EXPECT_EQ(off.computed_rows, 4u);
  const DesignRun again = run("quality: {robustness: {contact_check: true}}\n", "c");
  EXPECT_EQ(again.reused_rows, 4u);
  EXPECT_EQ(again.computed_rows, 0u);

  // result.json: the grasps report both variants and "q_r" is the one in Q_net; the settings
  // hold the value in force.
  const nlohmann::json ja = result_json(on), jb = result_json(off);
  EXPECT_EQ(ja["settings"]["quality"]["robustness"]["contact_check"], true);
  EXPECT_EQ(jb["settings"]["quality"]["robustness"]["contact_check"], false);
  const nlohmann::json& ga = ja["designs"][0]["parts"][0]["best"];
  const nlohmann::json& gb = jb["designs"][0]["parts"][0]["best"];
  ASSERT_TRUE(ga.contains("q_r_variants"));
  EXPECT_EQ(ga["theta"], 0.0);
  EXPECT_EQ(ga["y_o"], 0.0);
  EXPECT_EQ(ga["q_r"], 0.7);
  EXPECT_EQ(gb["q_r"], 1.0);
  for (const nlohmann::json* g : {&ga, &gb}) {
    EXPECT_EQ((*g)["q_r_variants"]["lines"], 1.0);
    EXPECT_EQ((*g)["q_r_variants"]["contact_check"], 0.7);
  }
  EXPECT_TRUE(ja["designs"][0]["parts"][0]["worst"].contains("q_r_variants"));
}

}  // namespace
}  // namespace fingerforge
