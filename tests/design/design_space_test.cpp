// The design space beyond d_f (issue 17 §1): the job keys, the designs they span, each design's
// search being that of a job with only that design, a box's closed form with finger 1's tip off
// centre, and the tie rule over the design vector.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fingerforge/core/design_json.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/fields_json.hpp"
#include "fingerforge/design/job.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/design/search.hpp"
#include "fingerforge/grasp/quality.hpp"
#include "support/support.hpp"
#include "design/design_fixtures.hpp"

namespace fingerforge {
namespace {

const char* kParts = "parts:\n  - {name: a, file: a.stl, mass: 30}\n";

Job job_of(const std::string& finger) {
  return parse_job("finger:\n" + finger + kParts, "job.yaml", "/tmp");
}

std::string error_of(const std::string& finger) {
  try {
    (void)job_of(finger);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DesignSpace, TheDefaultJobSearchesDfAloneAsBefore) {
  const FingerSettings f;
  EXPECT_FALSE(f.beyond_d_f());
  const std::vector<Design> d = design_space(f);
  ASSERT_EQ(d.size(), f.d_f.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(d[i], (Design{f.d_f[i], 0.0, 1, 0.0, 3.0}));
    EXPECT_TRUE(d[i].paper_layout());
    EXPECT_EQ(design_tips(d[i])[0].size(), 1u);
    EXPECT_EQ(design_key(d[i], f), "");  // the store keys it as it always did
  }
  EXPECT_EQ(design_space_size(f), static_cast<double>(d.size()));
  EXPECT_EQ(design_label(d[0], f), "d_f = 5 mm");
  // Its settings JSON has no key the earlier runs' had not, and h_t is one number.
  Job job = job_of("  d_f: [11, 21]\n");
  const auto j = job_settings_json(job);
  EXPECT_FALSE(j.at("finger").contains("offset"));
  EXPECT_FALSE(j.at("finger").contains("tips_1"));
  EXPECT_FALSE(j.at("finger").contains("d_1"));
  EXPECT_EQ(j.at("finger").at("tip_depth").dump(), "3.0");
}

// result.json's DESIGN: the one writer and reader every module uses (outputs, report, validate).
TEST(DesignSpace, TheDesignJsonReadsBackAndNamesWhatIsWrong) {
  for (const Design& d : {Design{31, 0, 1, 0, 3}, Design{17.25, -4.5, 2, 10, 2.5}}) {
    const nlohmann::json j = design_to_json(d);
    EXPECT_EQ(design_from_json(j, "chosen.design"), d);
    EXPECT_EQ(j.at("d_1").is_null(), d.tips_1 == 1);
  }
  auto error = [](const std::string& text) {
    try {
      (void)design_from_json(nlohmann::json::parse(text), "result.json: chosen.design");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error(R"({"d_f": 21, "offset": 0, "tip_depth": 3})"), "result.json: chosen.design: missing key \"tips_1\"");
  EXPECT_EQ(error(R"({"d_f": 21, "offset": 0, "tip_depth": 3, "tips_1": 3})"),
            "result.json: chosen.design: \"tips_1\": expected 1 or 2, found 3");
  EXPECT_EQ(error(R"({"d_f": "21", "offset": 0, "tip_depth": 3, "tips_1": 1})"),
            "result.json: chosen.design: \"d_f\": expected a number, found \"21\"");
  EXPECT_EQ(error(R"({"d_f": 21, "offset": 0, "tip_depth": 3, "tips_1": 2, "d_1": null})"),
            "result.json: chosen.design: \"d_1\": expected a number, found null");
}

TEST(DesignSpace, EveryParameterIsAValueAListOrARange) {
  const Job job = job_of(
      "  d_f: [11, 21]\n  offset: {from: -2, to: 2, step: 2}\n  tip_depth: [2, 3]\n  tips_1: [1, 2]\n"
      "  d_1: 8\n");
  const FingerSettings& f = job.finger;
  EXPECT_TRUE(f.beyond_d_f());
  EXPECT_EQ(f.offset.values, (std::vector<double>{-2, 0, 2}));
  EXPECT_EQ(f.d_1.values, (std::vector<double>{8}));
  const std::vector<Design> d = design_space(f);
  // tips_1 = 1: 3 offsets × 2 depths × 2 d_f; tips_1 = 2: × one d_1 more.
  ASSERT_EQ(d.size(), 24u);
  EXPECT_EQ(design_space_size(f), 24.0);
  EXPECT_EQ(d[0], (Design{11, -2, 1, 0, 2}));
  EXPECT_EQ(d[1], (Design{21, -2, 1, 0, 2}));   // d_f innermost
  EXPECT_EQ(d[2], (Design{11, -2, 1, 0, 3}));   // then h_t
  EXPECT_EQ(d[4], (Design{11, 0, 1, 0, 2}));    // then the offset
  EXPECT_EQ(d[12], (Design{11, -2, 2, 8, 2}));  // then finger 1's tips and d_1
  EXPECT_EQ(design_label(d[12], f), "d_f = 11 mm, offset = -2 mm, finger 1 with 2 tips at d_1 = 8 mm, h_t = 2 mm");
  EXPECT_EQ(design_label(d[4], f), "d_f = 11 mm, offset = 0 mm, finger 1 with 1 tip, h_t = 2 mm");
  // Finger 1's two tips straddle the offset; finger 2's are SPEC §2's.
  const TipRows t = design_tips(d[12]);
  ASSERT_EQ(t[0].size(), 2u);
  EXPECT_EQ(t[0][0].offset, 2.0);
  EXPECT_EQ(t[0][1].offset, -6.0);
  EXPECT_EQ(t[1][0].offset, 5.5);
  EXPECT_EQ(t[1][1].offset, -5.5);
  EXPECT_EQ(t[0][0].depth, 2.0);
  EXPECT_EQ(finger_shape(f, d[12]).tip_depth, 2.0);
  // Each design has its own store key; h_t is in it because the job searches h_t.
  EXPECT_EQ(design_key(d[0], f), "o=-2000000;t=1;h=2000000");
  EXPECT_EQ(design_key(d[12], f), "o=-2000000;t=2;d1=8000000;h=2000000");
  // A null d_1 is each design's own d_f.
  const Job same = job_of("  d_f: [11, 21]\n  tips_1: 2\n  d_1: null\n");
  const std::vector<Design> s = design_space(same.finger);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1], (Design{21, 0, 2, 21, 3}));
  EXPECT_EQ(design_key(s[1], same.finger), "o=0;t=2;d1=21000000");
  // The settings JSON names them, and reads back.
  const auto j = job_settings_json(job);
  EXPECT_EQ(j.at("finger").at("offset").dump(), "[-2.0,0.0,2.0]");
  EXPECT_EQ(j.at("finger").at("tips_1").dump(), "[1.0,2.0]");
  EXPECT_EQ(j.at("finger").at("d_1").dump(), "8.0");
  FingerSettings back;
  fields_from_json(j.at("finger"), back, "settings.finger");
  EXPECT_EQ(design_space(back), d);
}

TEST(DesignSpace, AParameterThatCannotBeBuiltIsRefusedWhenTheJobIsRead) {
  EXPECT_NE(error_of("  tips_1: 3\n").find("finger.tips_1: expected 1 or 2 tips on finger 1, found 3"),
            std::string::npos);
  EXPECT_NE(error_of("  offset: 21\n").find("finger.offset: 21 mm puts finger 1's tip off its base"),
            std::string::npos)
      << error_of("  offset: 21\n");
  EXPECT_EQ(error_of("  offset: 20\n"), "(no error)");  // 20 + 1 + 1 = 22 = 44/2
  EXPECT_NE(error_of("  d_1: 8\n").find("finger.d_1: finger 1's tip spacing needs finger 1 with two tips"),
            std::string::npos);
  EXPECT_NE(error_of("  tips_1: 2\n  d_1: 30\n  offset: 10\n").find("finger.d_1: finger 1's two tips 30 mm apart at "
                                                                   "offset 10 mm do not fit"),
            std::string::npos)
      << error_of("  tips_1: 2\n  d_1: 30\n  offset: 10\n");
  // With d_1 null, each d_f is finger 1's spacing too: the widest at the farthest offset.
  EXPECT_NE(error_of("  d_f: [11, 33]\n  tips_1: 2\n  offset: [-4, 2]\n").find("finger.d_f: finger 1's two tips 33 mm "
                                                                               "apart at offset -4 mm"),
            std::string::npos);
  EXPECT_NE(error_of("  tips_1: 2\n  d_1: 2\n").find("finger.d_1: 2 mm is too narrow"), std::string::npos);
  EXPECT_NE(error_of("  tip_depth: [3, 3]\n").find("finger.tip_depth: the same value is listed twice"),
            std::string::npos);
  EXPECT_NE(error_of("  tip_depth: []\n").find("finger.tip_depth"), std::string::npos);
  // Every h_t must be printable: tips that stand proud, in front of the Franka mount's block
  // (the CAD's limits, docs/fingers.md).
  EXPECT_NE(error_of("  tip_depth: 0\n").find("finger.tip_depth: expected a depth in mm > 0, found 0"), std::string::npos)
      << error_of("  tip_depth: 0\n");
  EXPECT_NE(error_of("  tip_depth: {from: 3, to: 11, step: 4}\n").find("finger.tip_depth: 11 mm is too deep for the Franka mount"),
            std::string::npos);
  EXPECT_EQ(error_of("  tip_depth: {from: 3, to: 11, step: 4}\n  mount: flat\n"), "(no error)");
  EXPECT_NE(error_of("  offset: fast\n").find("finger.offset"), std::string::npos);
}

TEST(DesignSpace, DesignsOfEqualScoreGoToTheSimplerFinger) {
  const Design paper{21, 0, 1, 0, 3};
  EXPECT_TRUE(design_precedes(paper, Design{21, 0, 2, 8, 3}));    // one tip on finger 1 first
  EXPECT_TRUE(design_precedes(Design{11, 5, 1, 0, 4}, paper));    // then the smaller d_f (SPEC §7)
  EXPECT_TRUE(design_precedes(Design{21, -1, 1, 0, 3}, Design{21, 2, 1, 0, 3}));  // the smaller |offset|
  EXPECT_TRUE(design_precedes(Design{21, -2, 1, 0, 3}, Design{21, 2, 1, 0, 3}));  // then the smaller offset
  EXPECT_TRUE(design_precedes(Design{21, 0, 1, 0, 2}, paper));    // then the shallower tips
  EXPECT_FALSE(design_precedes(paper, paper));
}

PreparedPart box(const Job& job) {
  return test::prepared_mesh("box", test::extrude_polygon(test::rectangle_polygon(60, 36), 0, 18), job);
}

// Each design of a run is evaluated as a job with that design alone would evaluate it (with
// the run's d_f,max, Q_v's standard grasp): the same check, contacts and measures at every
// pose, the same best grasp and score. On a box
// with θ solving under physical, and under paper.
TEST(DesignSpace, EachDesignIsTheSearchOfAJobWithThatDesignAlone) {
  for (const Method m : {Method::paper, Method::physical}) {
    Job job;
    job.method = m;
    job.gripper.opening_max = 150;
    job.grasp_space.theta = {0.0, 1.6, 0.1};
    job.grasp_space.y_o = {-4, 4, 2};
    job.finger.d_f = {11, 21};
    job.finger.offset = {-3, 0, 4};
    job.finger.tip_depth = {2, 3};
    job.finger.validate("finger");
    const PreparedPart p = box(job);
    const SearchResult all = run_search({p}, job);
    ASSERT_EQ(all.designs.size(), 12u);
    std::size_t feasible = 0;
    for (std::size_t di = 0; di < all.designs.size(); ++di) {
      const Design& d = all.designs[di];
      Job one = job;
      one.finger.d_f = {d.d_f};
      one.finger.offset = {d.offset};
      one.finger.tip_depth = {d.tip_depth};
      one.finger.d_f_max = job.finger.effective_d_f_max();  // Q_v's standard grasp: the run's (SPEC §6)
      const SearchResult r = run_search({box(one)}, one);
      ASSERT_EQ(r.designs.size(), 1u);
      EXPECT_EQ(r.designs[0], d);
      const std::string where = std::string(method_name(m)) + " " + design_label(d, job.finger);
      for (std::size_t k = 0; k < r.outcomes.poses(); ++k) {
        const PoseOutcome a = all.outcomes.at(0, di, k), b = r.outcomes.at(0, 0, k);
        ASSERT_EQ(a.check, b.check) << where << " pose " << k;
        if (!a.feasible()) continue;
        ++feasible;
        EXPECT_EQ(a.s, b.s) << where;
        EXPECT_EQ(a.m.q_net, b.m.q_net) << where;
        EXPECT_EQ(a.m.q_com, b.m.q_com) << where;
        EXPECT_EQ(a.solved_theta, b.solved_theta) << where;
      }
      EXPECT_EQ(all.summaries[di].score, r.summaries[0].score) << where;
      EXPECT_EQ(all.summaries[di].parts[0].best, r.summaries[0].parts[0].best) << where;
    }
    EXPECT_GT(feasible, 0u) << method_name(m);
  }
}

// SPEC §6's Q_com on a box at θ = 0 with finger 1's tip at y_o + o (the closed form of
// robustness_test's box, moved): the tips' projections (−a, y + o), (a, y ± d_f/2) hold the
// COM (0, 0) with barycentric coordinates 1/2 and 1/4 ∓ (y + o/2)/d_f, so Q_com = 2/3 while
// |y + o/2| ≤ d_f/4 and 1/(3(1/4 + |y + o/2|/d_f)) beyond (Q_fc is the box's 0.75 at o = 0; off
// centre it depends on the triangle, with no closed form here).
TEST(DesignSpace, AnOffsetTipOnABoxMatchesTheClosedForm) {
  Job job;
  job.method = Method::paper;
  job.grasp_space.theta = {0.0, 0.0, 0.1};
  job.grasp_space.y_o = {-10, 10, 1};
  job.finger.d_f = {11, 26};
  job.finger.offset = {-6, -1.5, 0, 4, 9};
  job.finger.validate("finger");
  const PreparedPart p = box(job);
  const SearchResult r = run_search({p}, job);
  const double a = 30, b = 18;
  std::size_t checked = 0;
  for (std::size_t di = 0; di < r.designs.size(); ++di) {
    const Design& d = r.designs[di];
    for (std::size_t yi = 0; yi < r.grid.y_o.size(); ++yi) {
      const double y = r.grid.y_o[yi];
      const PoseOutcome o = r.outcomes.at(0, di, yi);
      const std::string where = design_label(d, job.finger) + " y_o " + std::to_string(y);
      const bool touches = std::abs(y) + d.d_f / 2 <= b && std::abs(y + d.offset) <= b;  // a corner touches
      if (!touches) {
        EXPECT_NE(o.check, Check::feasible) << where;
        continue;
      }
      ASSERT_EQ(o.check, Check::feasible) << where << " " << check_name(o.check);
      ++checked;
      EXPECT_NEAR(o.s[0], -a, 1e-9) << where;
      EXPECT_NEAR(o.s[1], a, 1e-9) << where;
      if (d.offset == 0.0) {
        EXPECT_NEAR(o.m.q_fc, 0.75, 1e-9) << where;  // the centred box's (robustness_test)
      }
      EXPECT_NEAR(o.m.q_com, 1 / (3 * std::max(0.5, 0.25 + std::abs(y + d.offset / 2) / d.d_f)), 1e-9) << where;
      // The contacts are where the design puts its tips.
      const auto c = pose_contacts(p, GraspPose{0.0, y}, finger_shape(job.finger, d), o);
      EXPECT_NEAR(c[0].p_O.y(), y + d.offset, 1e-12) << where;
      EXPECT_NEAR(c[1].p_O.y(), y + d.d_f / 2, 1e-12) << where;
    }
  }
  EXPECT_GT(checked, 100u);
}

// A 2 + 2 finger (issue 17 §1): finger 1's two tips at y_o + o ± d_1/2 on a box's −x face,
// finger 2's at y_o ± d_f/2 on its +x face, at θ = 0. The search's measures are those of the
// grasp module's four-contact evaluation of the same contacts built by hand, and its F_req
// the four-contact hold LP's with the load point farthest from their hull.
TEST(DesignSpace, ATwoPlusTwoFingerIsMeasuredOnItsFourContacts) {
  Job job;
  job.method = Method::physical;
  job.gripper.opening_max = 150;
  job.grasp_space.theta = {0.0, 0.0, 0.1};
  job.grasp_space.y_o = {-6, 6, 1};
  job.finger.d_f = {11, 21};
  job.finger.offset = {0, 3};
  job.finger.tips_1 = {1, 2};
  job.finger.d_1 = {8};
  job.finger.validate("finger");
  const PreparedPart p = box(job);
  const SearchResult r = run_search({p}, job);
  ASSERT_EQ(r.designs.size(), 8u);
  const double a = 30;
  std::size_t four = 0;
  grasp::QualityWorkspace qws;
  SearchWorkspace ws;
  for (std::size_t di = 0; di < r.designs.size(); ++di) {
    const Design& d = r.designs[di];
    for (std::size_t yi = 0; yi < r.grid.y_o.size(); ++yi) {
      const double y = r.grid.y_o[yi];
      const PoseOutcome o = r.outcomes.at(0, di, yi);
      const std::string where = design_label(d, job.finger) + " y_o " + std::to_string(y);
      ASSERT_EQ(o.check, Check::feasible) << where << " " << check_name(o.check);  // every tip on a face
      ASSERT_EQ(o.n_contacts, d.contacts()) << where;
      if (d.tips_1 != 2) continue;
      ++four;
      EXPECT_NEAR(o.s[0], -a, 1e-9) << where;
      EXPECT_NEAR(o.s[1], -a, 1e-9) << where;
      EXPECT_NEAR(o.s[2], a, 1e-9) << where;
      EXPECT_NEAR(o.s[3], a, 1e-9) << where;
      const std::vector<Contact> c = pose_contacts(p, GraspPose{0.0, y}, finger_shape(job.finger, d), o);
      ASSERT_EQ(c.size(), 4u);
      const double ys[4] = {y + d.offset + d.d_1 / 2, y + d.offset - d.d_1 / 2, y + d.d_f / 2, y - d.d_f / 2};
      grasp::QualityRequest4 req;
      for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_NEAR(c[i].p_O.y(), ys[i], 1e-12) << where << " contact " << i;
        EXPECT_NEAR(c[i].n_O.x(), i < 2 ? 1.0 : -1.0, 1e-12) << where;  // inward
        req.contacts[i] = c[i];
      }
      grasp::QualityResult4 qr;
      ASSERT_EQ(grasp::evaluate(*p.model, qws, req, qr), grasp::LpStatus::optimal) << where;
      EXPECT_EQ(o.m.q_fc, qr.q_fc) << where;
      EXPECT_EQ(o.m.q_com, qr.q_com) << where;
      EXPECT_EQ(o.m.q_v, qr.q_v.value_or(0.0)) << where;
      EXPECT_EQ(o.m.f_req, hold_force(p, job, Vec3::UnitX(), req.contacts, ws)) << where;
      EXPECT_GT(o.m.q_fc, 0.0) << where;
    }
  }
  EXPECT_EQ(four, 4u * r.grid.y_o.size());
  // Under paper (SPEC §§1-9 exactly: three contacts) finger 1's two tips are refused.
  std::string error = "(no error)";
  try {
    Job paper = job_of("  tips_1: [1, 2]\n");
    paper.method = Method::paper;
    paper.validate();
  } catch (const InputError& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("finger.tips_1: two tips on finger 1 (four contacts) need method: physical"), std::string::npos)
      << error;
}

// Finger 1's two tips must both touch (contact feasibility for each finger's pair), and its
// apex is the tip that touches first. A 60 × 36 box whose −x face has a recess 2 mm deep for
// |y| < 3 (symmetric, so the COM stays on y = 0): a tip inside it meets the part 2 mm further in.
// Finger 1's tips at y_o ± 1.2: both inside for |y_o| ≤ 1, one each side for 2 ≤ |y_o| ≤ 4,
// both outside beyond.
TEST(DesignSpace, FingerOnesTwoTipsMustBothTouch) {
  const std::vector<Vec2> recess = {{-30, -18}, {30, -18}, {30, 18}, {-30, 18},
                                    {-30, 3},   {-28, 3},  {-28, -3}, {-30, -3}};
  for (const double h_t : {3.0, 1.5}) {
    Job job;
    job.method = Method::physical;
    job.gripper.opening_max = 150;
    job.grasp_space.theta = {0.0, 0.0, 0.1};
    job.grasp_space.y_o = {-7, 7, 1};  // finger 2's tips on the +x face: |y_o| + 10.5 ≤ 18
    job.finger.d_f = {21};
    job.finger.tips_1 = {2};
    job.finger.d_1 = {2.4};
    job.finger.tip_depth = {h_t};
    job.finger.validate("finger");
    const PreparedPart p = test::prepared_mesh("recess", test::extrude_polygon(recess, 0, 18), job);
    const SearchResult r = run_search({p}, job);
    std::size_t inside = 0, straddling = 0, outside = 0;
    for (std::size_t yi = 0; yi < r.grid.y_o.size(); ++yi) {
      const double y = r.grid.y_o[yi];
      const PoseOutcome o = r.outcomes.at(0, 0, yi);
      const std::string where = "h_t " + std::to_string(h_t) + " y_o " + std::to_string(y);
      const bool in1 = std::abs(y + 1.2) < 3, in2 = std::abs(y - 1.2) < 3;  // finger 1's tips
      if (in1 != in2) {
        ++straddling;
        EXPECT_EQ(o.check, Check::contact_feasibility) << where << " " << check_name(o.check);
      } else if (in1) {
        ++inside;
        // Both tips 2 mm in: finger 1's plate meets the face around the recess 2 mm behind them.
        EXPECT_EQ(o.check, h_t >= 2 ? Check::feasible : Check::finger_collision) << where << " " << check_name(o.check);
      } else {
        ++outside;
        EXPECT_EQ(o.check, Check::feasible) << where << " " << check_name(o.check);
      }
    }
    EXPECT_GT(inside, 0u);
    EXPECT_GT(straddling, 0u);
    EXPECT_GT(outside, 0u);
  }
}

}  // namespace
}  // namespace fingerforge
