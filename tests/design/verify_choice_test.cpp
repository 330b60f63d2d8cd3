// design --verify's plan and choice without physics (design/verify.hpp): which designs and
// grasps are tried, and the choice from injected trial outcomes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fingerforge/core/error.hpp"
#include "fingerforge/design/verify.hpp"

namespace fingerforge {
namespace {

// A search result of `scores.size()` designs (d_f 10, 12, …; a negative score: infeasible for
// the set) and one part, on a grid of 1 θ × 4 y_o (−3, −1, 1, 3) whose feasible poses have the
// given Q_net (design-independent). Chosen as SPEC §7 chooses: the best FS, ties to the smaller d_f.
SearchResult result_of(const std::vector<double>& scores, const std::vector<double>& q_nets) {
  SearchResult r;
  r.grid.theta = {0.5};
  r.grid.y_o = {-3, -1, 1, 3};
  r.outcomes = OutcomeTable(1, scores.size(), 1, 4);
  for (std::size_t di = 0; di < scores.size(); ++di) {
    r.designs.push_back(Design{.d_f = 10.0 + 2.0 * static_cast<double>(di)});
    DesignSummary ds;
    ds.design = r.designs.back();
    ds.feasible_for_set = scores[di] >= 0;
    ds.score = ds.feasible_for_set ? scores[di] : 0.0;
    r.summaries.push_back(ds);
    std::vector<PoseOutcome> row(4);
    for (std::size_t k = 0; k < 4; ++k) {
      if (q_nets[k] < 0) continue;  // not feasible
      row[k].check = Check::feasible;
      row[k].m.q_net = q_nets[k];
      row[k].m.q_fc = 0.5;
    }
    r.outcomes.set_row(0, di, 0, row.data());
    if (ds.feasible_for_set && (!r.chosen || round(ds.score * 1e9) > round(r.summaries[*r.chosen].score * 1e9))) {
      r.chosen = di;
    }
  }
  return r;
}

TEST(VerifyPlan, CandidatesAreTheDesignsWithinTheShareOfTheBestFsBestFirstAtMostTheLimit) {
  // FS 0.80, 0.78 (within 5 %: ≥ 0.76), infeasible, 0.76 (exactly at the bound), 0.75, 0.79.
  const SearchResult r = result_of({0.80, 0.78, -1, 0.76, 0.75, 0.79}, {0.5, 0.6, 0.7, -1});
  VerifySettings s;
  EXPECT_EQ(verify_candidates(r, s), (std::vector<std::size_t>{0, 5, 1, 3}));
  s.max_designs = 2;
  EXPECT_EQ(verify_candidates(r, s), (std::vector<std::size_t>{0, 5}));
  s.max_designs = 5;
  s.within = 0.0;  // only designs that tie with the best
  EXPECT_EQ(verify_candidates(r, s), (std::vector<std::size_t>{0}));
  // Equal FS: the smaller d_f first (SPEC §7), and it is the analytic choice.
  const SearchResult t = result_of({0.7, 0.7}, {0.5, -1, -1, -1});
  EXPECT_EQ(verify_candidates(t, VerifySettings{}), (std::vector<std::size_t>{0, 1}));
  // No chosen design: nothing to try.
  EXPECT_TRUE(verify_candidates(result_of({-1, -1}, {0.5, 0.5, 0.5, 0.5}), VerifySettings{}).empty());
}

TEST(VerifyPlan, TopGraspsFollowSpec7sRanking) {
  // Q_net 0.5, 0.6, 0.6, infeasible: the two 0.6 tie and SPEC §7 puts |y_o| = 1 first (pose 1,
  // y_o −1, before pose 2, y_o +1: equal |y_o| and θ, the smaller signed y_o).
  const SearchResult r = result_of({0.8}, {0.5, 0.6, 0.6, -1});
  EXPECT_EQ(top_grasps(r, 0, 0, 3), (std::vector<std::size_t>{1, 2, 0}));
  EXPECT_EQ(top_grasps(r, 0, 0, 2), (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(top_grasps(r, 0, 0, 10).size(), 3u);  // only the feasible ones
  const Verification v = plan_verification(r, {"box"}, VerifySettings{});
  ASSERT_EQ(v.designs.size(), 1u);
  ASSERT_EQ(v.designs[0].parts.size(), 1u);
  const VerifiedPart& p = v.designs[0].parts[0];
  EXPECT_EQ(p.name, "box");
  ASSERT_EQ(p.grasps.size(), 3u);
  EXPECT_DOUBLE_EQ(p.grasps[0].y_o, -1.0);
  EXPECT_DOUBLE_EQ(p.grasps[0].q_net, 0.6);
  EXPECT_DOUBLE_EQ(p.grasps[2].y_o, -3.0);
  EXPECT_FALSE(p.grasps[0].simulated);
}

// Outcomes injected: held[d][p][g].
Verification injected(const std::vector<std::vector<std::vector<int>>>& held, const std::vector<double>& fs) {
  Verification v;
  v.analytic = 0;
  for (std::size_t d = 0; d < held.size(); ++d) {
    VerifiedDesign vd;
    vd.design = d;
    vd.d_f = 10.0 + static_cast<double>(d);
    vd.fs = fs[d];
    for (std::size_t p = 0; p < held[d].size(); ++p) {
      VerifiedPart vp;
      vp.name = "part" + std::to_string(p);
      for (std::size_t g = 0; g < held[d][p].size(); ++g) {
        VerifiedGrasp vg;
        vg.pose = g;
        vg.q_net = 0.9 - 0.1 * static_cast<double>(g);
        vg.simulated = held[d][p][g] >= 0;
        vg.held = held[d][p][g] == 1;
        vg.failed_phase = vg.held ? "" : "load";
        vp.grasps.push_back(vg);
      }
      vd.parts.push_back(vp);
    }
    v.designs.push_back(vd);
  }
  return v;
}

TEST(VerifyChoice, MostPartsHeldThenFs) {
  // Design 0 (the analytic best, FS 0.8): part 1 holds with no grasp. Design 1 (FS 0.7): both
  // parts hold. Design 2 (FS 0.75): both hold too, and its FS is higher than design 1's.
  Verification v = injected({{{1, 0, 0}, {0, 0, 0}}, {{0, 1, 0}, {0, 0, 1}}, {{1, 1, 1}, {0, 1, 0}}}, {0.8, 0.7, 0.75});
  choose_verified(v);
  EXPECT_EQ(v.chosen, 2u);
  EXPECT_EQ(v.designs[0].parts_held, 1);
  EXPECT_EQ(v.designs[1].parts_held, 2);
  EXPECT_EQ(v.designs[2].parts_held, 2);
  // Each part's verified grasp: the best Q_net of those that held.
  EXPECT_EQ(v.designs[2].parts[0].chosen, 0u);
  EXPECT_EQ(v.designs[2].parts[1].chosen, 1u);
  EXPECT_EQ(v.designs[1].parts[0].chosen, 1u);
  EXPECT_EQ(v.designs[1].parts[1].chosen, 2u);
  // A part with none held keeps its analytic best and says so.
  EXPECT_FALSE(v.designs[0].parts[1].held);
  EXPECT_EQ(v.designs[0].parts[1].chosen, 0u);

  // Equal parts held and equal FS: the smaller d_f.
  Verification t = injected({{{0}}, {{1}}, {{1}}}, {0.8, 0.7, 0.7});
  choose_verified(t);
  EXPECT_EQ(t.chosen, 1u);
  // Nothing holds anywhere: the analytic order stands (FS), so the analytic choice.
  Verification n = injected({{{0, 0}}, {{0, 0}}}, {0.8, 0.7});
  choose_verified(n);
  EXPECT_EQ(n.chosen, 0u);
  EXPECT_FALSE(n.chosen_design().parts[0].held);
  // A grasp that was not simulated (a point cloud) never counts as held.
  Verification c = injected({{{-1}}, {{1}}}, {0.8, 0.7});
  choose_verified(c);
  EXPECT_EQ(c.chosen, 1u);
}

TEST(VerifyChoice, JsonAndTextNameBothChoicesAndTheFailingPhase) {
  Verification v = injected({{{0, 0}, {1, 0}}, {{0, 1}, {1, 1}}}, {0.8, 0.7});
  v.settings.grasps = 2;
  v.grip_force = 70;
  v.load = 5;
  v.cycles = 5;
  choose_verified(v);
  ASSERT_EQ(v.chosen, 1u);
  const nlohmann::json j = verification_json(v);
  EXPECT_EQ(j.at("analytic"), (nlohmann::json{{"d_f", 10.0}, {"fs", 0.8}, {"parts_held", 1}}));
  EXPECT_EQ(j.at("verified"), (nlohmann::json{{"d_f", 11.0}, {"fs", 0.7}, {"parts_held", 2}}));
  ASSERT_EQ(j.at("parts").size(), 2u);
  EXPECT_EQ(j.at("parts")[0].at("rank"), 2);
  EXPECT_DOUBLE_EQ(j.at("parts")[0].at("q_net").get<double>(), 0.8);
  EXPECT_TRUE(j.at("parts")[0].at("note").is_null());
  EXPECT_EQ(j.at("settings").at("grasps"), 2);
  const std::string text = verification_text(v);
  EXPECT_NE(text.find("verified design: d_f = 11 mm, FS = 0.7000, 2 of 2 parts held by a simulated grasp (the analytic "
                      "choice d_f = 10 mm, FS = 0.8000, 1 of 2)"),
            std::string::npos)
      << text;
  // The analytic design alone: its part 0 held with no grasp.
  Verification a = injected({{{0, 0}}}, {0.8});
  choose_verified(a);
  const nlohmann::json ja = verification_json(a);
  EXPECT_EQ(ja.at("parts")[0].at("note"), "no simulated grasp held");
  EXPECT_EQ(ja.at("parts")[0].at("failed_phase"), "load");
  EXPECT_NE(verification_text(a).find("no simulated grasp held (the best failed in load)"), std::string::npos)
      << verification_text(a);
  // A verified grasp that held on fewer tips than planned says so; one that bore on every tip,
  // or was reused without the field, does not.
  VerifiedPart& part0 = v.designs[v.chosen].parts[0];
  VerifiedGrasp& held = part0.grasps[part0.chosen];
  ASSERT_TRUE(v.chosen_design().parts[0].held);
  EXPECT_EQ(verification_text(v).find("fewer tips"), std::string::npos);
  held.every_tip_bore = true;
  EXPECT_EQ(verification_text(v).find("fewer tips"), std::string::npos);
  EXPECT_EQ(verification_json(v).at("designs")[v.chosen].at("parts")[0].at("grasps")[part0.chosen].at("every_tip_bore"),
            true);
  held.every_tip_bore = false;
  EXPECT_NE(verification_text(v).find("; on fewer tips than planned: one bore nothing)"), std::string::npos)
      << verification_text(v);
}

TEST(VerifyChoice, BadSettingsNameTheField) {
  VerifySettings s;
  s.grasps = 0;
  try {
    s.validate("verify");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "verify.grasps: expected a whole number ≥ 1 (grasps per part), found 0");
  }
  s = {};
  s.within = 1.0;
  EXPECT_THROW(s.validate("verify"), InputError);
  s = {};
  s.max_designs = 0;
  EXPECT_THROW(s.validate("verify"), InputError);
}

}  // namespace
}  // namespace fingerforge
