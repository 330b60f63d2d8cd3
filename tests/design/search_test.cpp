// The search on analytic prisms (issue 4 item 10) and its determinism (item 11).
#include <gtest/gtest.h>

#include <cmath>

#include "fingerforge/contact/ray_mesh.hpp"
#include "fingerforge/design/search.hpp"
#include "fingerforge/grasp/lp.hpp"
#include "support/support.hpp"
#include "design/design_fixtures.hpp"

namespace fingerforge {
namespace {

Job job_with(std::vector<double> d_f, double mu = 0.6) {
  Job job;
  job.method = Method::paper;  // SPEC §§1–9
  job.finger.d_f = std::move(d_f);
  (void)mu;
  return job;
}

PreparedPart prism_part(const std::string& name, const TriangleMesh& mesh, const Job& job, double mu = 0.6,
                        double mass = 100) {
  return test::prepared_mesh(name, mesh, job, mass, mu);
}

std::size_t feasible_count(const SearchResult& r, std::size_t part, std::size_t design) {
  return r.summaries[design].parts[part].feasible;
}

TEST(Search, DiscMeasuresHardlyDependOnTheta) {
  Job job = job_with({11});
  job.grasp_space.y_o = {0, 0, 1};
  const PreparedPart disc = prism_part("disc", test::extrude_polygon(test::ellipse_polygon(40, 40, 720), 0, 20), job);
  const SearchResult r = run_search({disc}, job);
  ASSERT_EQ(r.outcomes.poses(), 63u);
  double lo_fc = 1, hi_fc = 0, lo_com = 1, hi_com = 0;
  for (std::size_t k = 0; k < r.outcomes.poses(); ++k) {
    const PoseOutcome o = r.outcomes.at(0, 0, k);
    ASSERT_TRUE(o.feasible()) << check_name(o.check);
    lo_fc = std::min(lo_fc, o.m.q_fc), hi_fc = std::max(hi_fc, o.m.q_fc);
    lo_com = std::min(lo_com, o.m.q_com), hi_com = std::max(hi_com, o.m.q_com);
  }
  // 720 facets: the normals wander by at most half a facet angle (0.25°).
  EXPECT_LT(hi_fc - lo_fc, 0.01);
  EXPECT_LT(hi_com - lo_com, 0.01);
  EXPECT_GT(lo_fc, 0.5);
}

// SPEC §4 checks 1–4 by a slow, independent route: brute-force ray casting over the whole
// mesh and a base check sampled every 0.01 mm.
Check slow_checks(const PreparedPart& p, const Job& job, double theta, double y, double d_f) {
  const Vec3 x_g(std::cos(theta), std::sin(theta), 0), y_g(-std::sin(theta), std::cos(theta), 0);
  auto line = [&](double l) { return extreme_hits_bruteforce(p.part.mesh_O, l * y_g + Vec3(0, 0, p.z_c), x_g, 1e-12); };
  const LineHits a = line(y), b = line(y + d_f / 2), c = line(y - d_f / 2);
  if (!a.first.hit || !b.last.hit || !c.last.hit) return Check::no_contact;
  if (std::abs(b.last.s - c.last.s) > job.finger.contact_tolerance + 1e-9) return Check::contact_feasibility;
  double sup = -INFINITY;
  for (double l = y - d_f / 2 + 0.005; l < y + d_f / 2; l += 0.01) {
    const LineHits h = line(l);
    if (h.last.hit) sup = std::max(sup, h.last.s);
  }
  if (sup - std::max(b.last.s, c.last.s) > job.finger.tip_depth.front() + 1e-9) return Check::base_collision;
  return Check::feasible;
}

TEST(Search, RectangleTipsTouchTogetherOnlyOnSquareFlatsOrLowCorners) {
  Job job = job_with({5, 11, 21, 33});
  const PreparedPart rect = prism_part("rect", test::extrude_polygon(test::rectangle_polygon(60, 40), 0, 20), job);
  const SearchResult r = run_search({rect}, job);
  const PoseGrid& g = r.grid;
  for (std::size_t di = 0; di < r.designs.size(); ++di) {
    const double d_f = r.designs[di].d_f;
    std::size_t at_zero = 0;
    for (std::size_t k = 0; k < g.size(); ++k) {
      const PoseOutcome& o = r.outcomes.at(0, di, k);
      // Everything the fast path passes to force closure, the slow path passes too, and
      // the other way round.
      const Check slow = slow_checks(rect, job, g.theta_of(k), g.y_o_of(k), d_f);
      const Check fast = o.check == Check::force_closure || o.check == Check::feasible ? Check::feasible : o.check;
      ASSERT_EQ(fast, slow) << "d_f " << d_f << " theta " << g.theta_of(k) << " y_o " << g.y_o_of(k);
      if (o.feasible() && g.theta_of(k) == 0.0) ++at_zero;
    }
    // At θ = 0 both tips are on the x = 30 face: |y_o ± d_f/2| ≤ 20.
    std::size_t expected = 0;
    for (double y : g.y_o) expected += std::abs(y) + d_f / 2 <= 20 ? 1 : 0;
    EXPECT_EQ(at_zero, expected) << "d_f " << d_f;
  }
  // More feasible grasps at d_f = 5 than at 33 (Table 4's trend).
  EXPECT_GT(feasible_count(r, 0, 0), feasible_count(r, 0, 3));
}

TEST(Search, EllipseIsRobustAcrossItsMinorAxisNotItsMajor) {
  // 100 × 30 mm ellipse, µ = 0.3, d_f = 10 (Fig. 7); grasps at y_o = 0 evaluated directly.
  Job job = job_with({10});
  const PreparedPart e =
      prism_part("ellipse", test::extrude_polygon(test::ellipse_polygon(50, 15, 2000), 0, 20), job, 0.3);
  SearchWorkspace ws;
  double minor = 0, major = 0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    job.quality.seed = seed;
    minor += robustness(e, job, GraspPose{M_PI / 2, 0.0}, with_three_contacts(FingerShape{}, 10.0), ws);
    major += robustness(e, job, GraspPose{0.0, 0.0}, with_three_contacts(FingerShape{}, 10.0), ws);
  }
  EXPECT_GE(minor / 100, 0.99);
  EXPECT_LE(major / 100, 0.3);
}

TEST(Search, FeasibleCountsFallWithDf) {
  Job job;  // the default design space 5 … 33
  job.method = Method::paper;  // SPEC §§1–9
  const PreparedPart e = prism_part("e", test::extrude_polygon(test::ellipse_polygon(45, 30, 400), 0, 20), job);
  const SearchResult r = run_search({e}, job);
  const std::size_t first = feasible_count(r, 0, 0), last = feasible_count(r, 0, r.designs.size() - 1);
  EXPECT_GT(first, last);
  // Overall trend: the first half of the designs has more feasible grasps than the second.
  std::size_t a = 0, b = 0;
  for (std::size_t d = 0; d < r.designs.size(); ++d) (d < r.designs.size() / 2 ? a : b) += feasible_count(r, 0, d);
  EXPECT_GT(a, b);
}

TEST(Search, ASmallPartCapsTheDesign) {
  Job job;
  job.method = Method::paper;  // SPEC §§1–9
  const PreparedPart big = prism_part("big", test::extrude_polygon(test::ellipse_polygon(50, 35, 400), 0, 25), job);
  const PreparedPart small = prism_part("small", test::extrude_polygon(test::ellipse_polygon(9, 6, 200), 0, 10), job);
  const SearchResult alone = run_search({big}, job);
  const SearchResult both = run_search({big, small}, job);
  std::size_t last_alone = 0, last_both = 0;
  for (std::size_t d = 0; d < both.designs.size(); ++d) {
    if (alone.summaries[d].feasible_for_set) last_alone = d;
    if (both.summaries[d].feasible_for_set) last_both = d;
  }
  EXPECT_LT(last_both, last_alone);
  ASSERT_TRUE(both.chosen.has_value());
  EXPECT_LE(*both.chosen, last_both);
  // Beyond the cap the set is infeasible and the reason names the small part.
  const DesignSummary& over = both.summaries.back();
  EXPECT_FALSE(over.feasible_for_set);
  EXPECT_NE(over.why_infeasible.find("part 'small' has no feasible grasp"), std::string::npos) << over.why_infeasible;
  // FS is the mean of the per-part best Q_net.
  const DesignSummary& c = both.summaries[*both.chosen];
  const double mean = (both.outcomes.at(0, *both.chosen, *c.parts[0].best).m.q_net +
                       both.outcomes.at(1, *both.chosen, *c.parts[1].best).m.q_net) / 2;
  EXPECT_DOUBLE_EQ(c.score, mean);
}

// An LP that always ends in numerical trouble (grasp/lp.hpp promises such statuses are
// reported): every pose that reaches check 5 is rejected by force closure, and the workspace
// counts each such solve, Q_r's included.
class TroubledLp final : public grasp::LpSolver {
 public:
  grasp::LpStatus solve(const grasp::ForceClosureLp&, grasp::LpResult& r) override {
    r = grasp::LpResult{};
    r.status = grasp::LpStatus::numerical_trouble;
    return r.status;
  }
  grasp::LpStatus solve(const grasp::ForceClosureLp4&, grasp::LpResult4& r) override {
    r = grasp::LpResult4{};
    r.status = grasp::LpStatus::numerical_trouble;
    return r.status;
  }
  [[nodiscard]] grasp::LpBackend backend() const override { return grasp::LpBackend::in_house; }
};

TEST(Search, NumericalTroubleIsCountedAndRejectsByForceClosure) {
  Job job = job_with({11});
  job.grasp_space.theta = {0, 0.2, 0.1};
  job.grasp_space.y_o = {-2, 2, 1};
  const PreparedPart disc = prism_part("disc", test::extrude_polygon(test::ellipse_polygon(40, 40, 720), 0, 20), job);
  const PoseGrid grid = make_grid(job.grasp_space);
  SearchWorkspace ok;
  SearchWorkspace troubled(grasp::QualityWorkspace(std::make_unique<TroubledLp>()));
  std::uint64_t reach_check_5 = 0, feasible = 0;
  for (std::size_t ti = 0; ti < grid.theta.size(); ++ti) {
    std::vector<std::vector<PoseOutcome>> good, bad;
    evaluate_theta(disc, job, grid, ti, ok, good);
    evaluate_theta(disc, job, grid, ti, troubled, bad);
    for (std::size_t yi = 0; yi < grid.y_o.size(); ++yi) {
      const Check g = good[0][yi].check;
      if (g == Check::feasible || g == Check::force_closure) {
        ++reach_check_5;
        feasible += g == Check::feasible;
        EXPECT_EQ(bad[0][yi].check, Check::force_closure);
      } else {
        EXPECT_EQ(bad[0][yi].check, g);  // checks 1–4 do not use the LP
      }
    }
  }
  ASSERT_GT(feasible, 0u);
  EXPECT_EQ(ok.lp_numerical_trouble, 0u);
  EXPECT_EQ(troubled.lp_numerical_trouble, troubled.lp_solves);
  EXPECT_EQ(troubled.lp_solves, reach_check_5);  // no feasible pose, so no Q_r solves
  // A whole search sums the workspaces' counts; with a sound LP the count is 0.
  const SearchResult r = run_search({disc}, job);
  EXPECT_EQ(r.stats.lp_numerical_trouble, 0u);
  EXPECT_EQ(r.stats.lp_solves, ok.lp_solves);
}

TEST(Search, IdenticalOnOneAndTwoThreads) {
  Job job;
  job.method = Method::paper;  // SPEC §§1–9
  job.finger.d_f = {7, 13, 21};
  const PreparedPart a = prism_part("a", test::extrude_polygon(test::ellipse_polygon(40, 25, 300), 0, 20), job);
  const PreparedPart b = prism_part("b", test::extrude_polygon(test::rectangle_polygon(50, 30), 0, 15), job);
  SearchOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const SearchResult r1 = run_search({a, b}, job, one);
  const SearchResult r2 = run_search({a, b}, job, two);
  for (std::size_t p = 0; p < 2; ++p) {
    for (std::size_t d = 0; d < 3; ++d) {
      for (std::size_t k = 0; k < r1.grid.size(); ++k) {
        const PoseOutcome& x = r1.outcomes.at(p, d, k);
        const PoseOutcome& y = r2.outcomes.at(p, d, k);
        ASSERT_EQ(x.check, y.check);
        ASSERT_EQ(x.s, y.s);
        ASSERT_EQ(x.m.q_net, y.m.q_net);
        ASSERT_EQ(x.m.q_r, y.m.q_r);
      }
    }
  }
  ASSERT_EQ(r1.chosen, r2.chosen);
  EXPECT_EQ(r1.stats.lp_solves, r2.stats.lp_solves);
}


// The outcome table (issue 16): its counts are the tallies of the rows' checks, a row never set
// counts as no contact, the feasible poses keep their whole outcome, and without pose checks it
// holds no byte per pose: the same table with them is larger by exactly one byte per pose.
TEST(OutcomeTable, CountsAreTheRowsTalliesAndPoseChecksCostOneBytePerPose) {
  const std::size_t nt = 4, ny = 5;
  for (const bool keep : {true, false}) {
    OutcomeTable t(2, 3, nt, ny, keep);
    EXPECT_EQ(t.has_pose_checks(), keep);
    std::vector<PoseOutcome> row(ny);
    const Check pattern[] = {Check::feasible, Check::stroke, Check::feasible, Check::force_closure, Check::hold};
    for (std::size_t y = 0; y < ny; ++y) {
      row[y].check = pattern[y];
      row[y].m.q_net = 0.1 * static_cast<double>(y);
    }
    t.set_row(1, 2, 0, row.data());  // θ 0 and 3 of (1, 2); θ 1 and 2 never set
    std::vector<Check> checks(ny, Check::contact_feasibility);
    checks[4] = Check::feasible;
    PoseOutcome f;
    f.check = Check::feasible;
    f.m.q_net = 0.7;
    t.set_row(1, 2, 3, checks.data(), {{4u, f}});
    const RejectionCounts r = t.rejected(1, 2);
    EXPECT_EQ(at(r, Check::stroke), 1u);
    EXPECT_EQ(at(r, Check::force_closure), 1u);
    EXPECT_EQ(at(r, Check::hold), 1u);
    EXPECT_EQ(at(r, Check::contact_feasibility), 4u);
    EXPECT_EQ(at(r, Check::no_contact), 2 * ny);  // the two rows never set
    EXPECT_EQ(t.feasible_count(1, 2), 3u);
    EXPECT_EQ(at(t.rejected(0, 0), Check::no_contact), nt * ny);
    EXPECT_TRUE(t.feasible(1, 2, 0));
    EXPECT_FALSE(t.feasible(1, 2, 1));
    EXPECT_TRUE(t.feasible(1, 2, 3 * ny + 4));
    EXPECT_EQ(t.at(1, 2, 2).m.q_net, 0.2);
    EXPECT_EQ(t.at(1, 2, 3 * ny + 4).m.q_net, 0.7);
    std::vector<std::size_t> seen;
    t.for_each_feasible(1, 2, [&](std::size_t k, const PoseOutcome&) { seen.push_back(k); });
    EXPECT_EQ(seen, (std::vector<std::size_t>{0, 2, 3 * ny + 4}));
    if (keep) {
      EXPECT_EQ(t.check(1, 2, 1), Check::stroke);
      EXPECT_EQ(t.check(1, 2, 3 * ny), Check::contact_feasibility);
      EXPECT_EQ(t.check(1, 2, ny), Check::no_contact);
      EXPECT_EQ(t.at(1, 2, 4).check, Check::hold);
    }
    // A design copied keeps its counts and outcomes.
    OutcomeTable u(2, 1, nt, ny, keep);
    u.copy_design(t, 2, 0);
    EXPECT_EQ(u.rejected(1, 0), r);
    EXPECT_EQ(u.feasible_count(1, 0), 3u);
    EXPECT_EQ(u.at(1, 0, 3 * ny + 4).m.q_net, 0.7);
  }
  const std::size_t big_t = 100, big_y = 1000;
  EXPECT_EQ(OutcomeTable(2, 3, big_t, big_y, true).bytes() - OutcomeTable(2, 3, big_t, big_y, false).bytes(),
            2 * 3 * big_t * big_y);
  EXPECT_LT(OutcomeTable(2, 3, big_t, big_y, false).bytes(), 2 * 3 * big_t * big_y / 10);
}

// run_search keeps every pose's check (it has no store); its counts are those checks' tallies.
TEST(Search, TheCountsOfTheSummariesAreThePoseChecksTallies) {
  Job job = job_with({7, 13, 21});
  const PreparedPart a = prism_part("a", test::extrude_polygon(test::ellipse_polygon(40, 25, 300), 0, 20), job);
  const SearchResult r = run_search({a}, job);
  ASSERT_TRUE(r.outcomes.has_pose_checks());
  for (std::size_t d = 0; d < 3; ++d) {
    RejectionCounts tally{};
    std::size_t feasible = 0;
    for (std::size_t k = 0; k < r.outcomes.poses(); ++k) {
      const Check c = r.outcomes.check(0, d, k);
      EXPECT_EQ(r.outcomes.feasible(0, d, k), c == Check::feasible);
      if (c == Check::feasible) {
        ++feasible;
      } else {
        ++at(tally, c);
      }
    }
    EXPECT_GT(feasible, 0u);
    EXPECT_EQ(r.summaries[d].parts[0].rejected, tally) << d;
    EXPECT_EQ(r.summaries[d].parts[0].feasible, feasible) << d;
    EXPECT_EQ(r.outcomes.feasible_count(0, d), feasible) << d;
  }
}

}  // namespace
}  // namespace fingerforge
