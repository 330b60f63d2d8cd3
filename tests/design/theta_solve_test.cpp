// Grasps solved in θ (issue 17 §2, grasp_space.theta_solve; docs/design.md "Grasps solved in
// θ"): a pose whose contacts exist but whose finger-2 tips do not both touch is evaluated at
// the nearest θ within half a θ step where they touch equally. Hand-derived on a turned box;
// the method defaults; the store keeping the solved θ; and the goal: a part set turned about z
// by 3.07° (no multiple of the 0.1 rad step) keeps its d_f* and its FS within 1 % with it, and
// does not without it (the demo set, and three corpus parts when the corpus is present).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "fingerforge/core/rules.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/design/search.hpp"
#include "fingerforge/part/readers.hpp"
#include "fingerforge/store/store.hpp"
#include "support/support.hpp"
#include "design/design_fixtures.hpp"

namespace fingerforge {
namespace {

constexpr double kTurnDeg = 3.07;  // no multiple of the grid's 0.1 rad (5.73°)
const double kTurn = kTurnDeg * std::numbers::pi / 180.0;

TriangleMesh turned_about_z(TriangleMesh m, double phi) {
  const Mat3 r = Eigen::AngleAxisd(phi, Vec3::UnitZ()).toRotationMatrix();
  for (Vec3& v : m.vertices) v = r * v;
  return m;
}

// The 60 × 50 × 18 mm box; in O it is [−30, 30] × [−25, 25] × [−9, 9] before it is turned.
TriangleMesh box() { return test::box_mesh(60, 50, 18, Vec3(3, -7, 1)); }

Job box_job(std::optional<bool> solve) {
  Job job;  // physical
  job.finger.d_f = {30};
  job.grasp_space.y_o = {0, 0, 1};
  job.grasp_space.theta_solve = solve;
  return job;
}

TEST(ThetaSolve, ATurnedBoxFaceIsSolvedToItsNormal) {
  // The box turned by α = 3.07° has its face normals at α + k·90°. At θ, finger 2's tips
  // (lateral ±15) meet the face x' = 30 at s = (30 ± 15·sin(θ − α))/cos(θ − α), so
  // |s_2 − s_3| = 30·|tan(θ − α)|: at the grid's θ = 0.1, 30·tan(0.0464) = 1.39 mm > τ = 0.1 mm.
  // θ = 0.1's window [0.05, 0.15) holds α = 0.05358 rad: solved there, to the micro-radian (the
  // root is rounded to the store's key resolution), so s_2 − s_3 is within 30·5e-7 mm of 0;
  // θ = 0's window [−0.05, 0.05) holds no face normal, so it stays rejected.
  const Job job = box_job(std::nullopt);
  ASSERT_TRUE(job.grasp_space.effective_theta_solve(job.method));  // physical's default
  const PreparedPart p = test::prepared_mesh("box", turned_about_z(box(), kTurn), job);
  const SearchResult r = run_search({p}, job);
  ASSERT_EQ(r.grid.y_o.size(), 1u);
  const PoseOutcome at0 = r.outcomes.at(0, 0, 0), at1 = r.outcomes.at(0, 0, 1);
  EXPECT_EQ(at0.check, Check::contact_feasibility);
  EXPECT_FALSE(at0.solved_theta);
  ASSERT_TRUE(at1.feasible()) << check_name(at1.check);
  ASSERT_TRUE(at1.solved_theta);
  EXPECT_EQ(quantize6(*at1.solved_theta), quantize6(kTurn));
  EXPECT_EQ(*at1.solved_theta, static_cast<double>(quantize6(kTurn)) * 1e-6);
  EXPECT_NEAR(at1.s[1], at1.s[2], 30 * 5e-7);
  EXPECT_NEAR(at1.s[1], 30.0, 1e-5);  // the face x' = 30, met square on
  EXPECT_NEAR(at1.s[0], -30.0, 1e-5);
  // Without solving the same pose is rejected, as on the grid before issue 17.
  const SearchResult off = run_search({test::prepared_mesh("box", turned_about_z(box(), kTurn), box_job(false))},
                                      box_job(false));
  EXPECT_EQ(off.outcomes.at(0, 0, 1).check, Check::contact_feasibility);
  // The solved pose is the unturned box's grasp at θ = 0 turned: the same contacts in the turned
  // frame, so the same Q_fc, Q_com and F_req (Q_r's draws are keyed on θ, Q_v on the box).
  const PreparedPart u = test::prepared_mesh("box", box(), job);
  const SearchResult ru = run_search({u}, job);
  const PoseOutcome ref = ru.outcomes.at(0, 0, 0);
  ASSERT_TRUE(ref.feasible());
  EXPECT_FALSE(ref.solved_theta);  // θ = 0 is square on: feasible on the grid
  // (to 1e-6: the solved θ is α to within half a micro-radian)
  EXPECT_NEAR(at1.m.q_fc, ref.m.q_fc, 1e-6);
  EXPECT_NEAR(at1.m.q_com, ref.m.q_com, 1e-6);
  EXPECT_NEAR(at1.m.f_req, ref.m.f_req, 1e-5 * ref.m.f_req);
  // Every solved pose of the whole default θ range lies in its window and touches equally.
  int solved = 0;
  for (std::size_t k = 0; k < r.outcomes.poses(); ++k) {
    const PoseOutcome o = r.outcomes.at(0, 0, k);
    if (!o.solved_theta) continue;
    ++solved;
    EXPECT_GE(*o.solved_theta, r.grid.theta_of(k) - 0.05);
    EXPECT_LT(*o.solved_theta, r.grid.theta_of(k) + 0.05);
    EXPECT_NEAR(o.s[1], o.s[2], 30 * 5e-7) << k;
  }
  // Four faces, one normal each in [−0.05, 6.25): α, α + π/2, α + π, α + 3π/2.
  EXPECT_EQ(solved, 4);
}

TEST(ThetaSolve, PaperNeverSolvesAndAnExplicitValueIsHonoured) {
  Job paper = box_job(std::nullopt);
  paper.method = Method::paper;
  EXPECT_FALSE(paper.grasp_space.effective_theta_solve(paper.method));
  const SearchResult a = run_search({test::prepared_mesh("box", turned_about_z(box(), kTurn), paper)}, paper);
  for (std::size_t k = 0; k < a.outcomes.poses(); ++k) EXPECT_FALSE(a.outcomes.at(0, 0, k).solved_theta) << k;
  paper.grasp_space.theta_solve = true;
  const SearchResult b = run_search({test::prepared_mesh("box", turned_about_z(box(), kTurn), paper)}, paper);
  ASSERT_TRUE(b.outcomes.at(0, 0, 1).solved_theta);
  EXPECT_EQ(quantize6(*b.outcomes.at(0, 0, 1).solved_theta), quantize6(kTurn));
}

TEST(ThetaSolve, TheStoreKeepsTheSolvedThetaAndARerunReusesIt) {
  test::TempDir dir("theta-solve-store");
  write_stl_binary(turned_about_z(box(), kTurn), dir.path() / "box.stl");
  const std::filesystem::path job_file = dir.path() / "job.yaml";
  // τ = 0.01 mm: no grid θ lies that close to a face normal (the nearest, θ = 3.2, is 0.0048 rad
  // off: 0.1 mm at d_f = 20), so every feasible pose is a solved one.
  test::write_text(job_file, "finger: {d_f: [20, 30], contact_tolerance: 0.01}\n"
                             "grasp_space: {y_o: {from: -2, to: 2, step: 1}}\n"
                             "parts:\n  - {name: box, file: box.stl, mass: 100}\n");
  const Job job = read_job(job_file);
  DesignRunOptions o;
  o.out_dir = dir.path() / "out";
  o.threads = 2;
  const DesignRun first = run_design(job, o);
  const std::string results = test::run_results(o.out_dir);
  const nlohmann::json rj = nlohmann::json::parse(test::read_text(o.out_dir / "result.json"));
  EXPECT_EQ(rj.at("settings").at("grasp_space").at("theta_solve"), true);
  // The chosen grasp is a solved one: its θ is a face normal, its grid θ the one beside it.
  const nlohmann::json& best = rj.at("designs").at(0).at("parts").at(0).at("best");
  ASSERT_TRUE(best.contains("theta_grid")) << best.dump();
  const double t = best.at("theta").get<double>();
  // (to 1e-6 rad: binary STL stores the turned vertices as floats)
  EXPECT_NEAR(std::remainder(t - kTurn, std::numbers::pi / 2), 0.0, 1e-6) << t;
  EXPECT_LT(std::abs(t - best.at("theta_grid").get<double>()), 0.05 + 1e-12);
  // The rerun reuses every row and gives the same bytes.
  const DesignRun again = run_design(job, o);
  EXPECT_EQ(again.reused_rows, first.computed_rows);
  EXPECT_EQ(again.computed_rows, 0u);
  EXPECT_EQ(test::run_results(o.out_dir), results);
  // The stored rows carry it: the feasible row at the best's grid pose has the same solved θ.
  const auto db = store::ResultsStore::open(o.out_dir / "fingerforge.db");
  int solved = 0;
  for (const store::PoseRow& row : db->rows(1, quantize6(20.0))) {
    if (!row.feasible() || !row.solved_theta) continue;
    ++solved;
    EXPECT_NEAR(std::remainder(*row.solved_theta - kTurn, std::numbers::pi / 2), 0.0, 1e-6);
  }
  EXPECT_GT(solved, 0);
}

// The chosen design of a part set and its FS, with weights r = v = 0 (Q_r's stream is keyed on
// θ and Q_v on the part's box: not rotation-invariant by definition), under physical.
struct Choice {
  std::optional<double> d_f;
  double fs = 0.0;
};

Choice choose(const std::string& parts_yaml, const std::filesystem::path& base, bool solve, double turn_deg) {
  std::ostringstream y;
  y << "gripper: {opening: {min: 0, max: 150}}\n"
    << "quality: {weights: {fc: 0.25, com: 0.25, r: 0, v: 0, hold: 0.5}}\n"
    << "grasp_space: {theta_solve: " << (solve ? "true" : "false") << "}\n"
    << parts_yaml;
  Job job = parse_job(y.str(), "turned.yaml", base);
  for (PartSpec& p : job.parts) p.load.rotate_deg = Vec3(0, 0, turn_deg);
  std::vector<PreparedPart> parts;
  for (const PartSpec& p : job.parts) parts.push_back(prepare_part(p, job));
  const SearchResult r = run_search(parts, job);
  Choice c;
  if (r.chosen) {
    c.d_f = r.designs[*r.chosen].d_f;
    c.fs = r.summaries[*r.chosen].score;
  }
  return c;
}

std::string text(const Choice& c) {
  char buf[64];
  if (!c.d_f) return "no design";
  std::snprintf(buf, sizeof buf, "d_f* %g mm, FS %.4f", *c.d_f, c.fs);
  return buf;
}

bool same(const Choice& a, const Choice& b) {
  return a.d_f && b.d_f && *a.d_f == *b.d_f && std::abs(b.fs / a.fs - 1) <= 0.01;
}

// The goal of issue 17 §2 on one part set: with solving, the turned set keeps d_f* and FS within
// 1 %; without, it does not. Prints all four.
void expect_rotation_invariance(const std::string& set, const std::string& parts_yaml,
                                const std::filesystem::path& base) {
  const Choice on0 = choose(parts_yaml, base, true, 0), on1 = choose(parts_yaml, base, true, kTurnDeg);
  const Choice off0 = choose(parts_yaml, base, false, 0), off1 = choose(parts_yaml, base, false, kTurnDeg);
  std::printf("[theta_solve] %s turned by %.2f deg: solved %s -> %s; grid %s -> %s\n", set.c_str(), kTurnDeg,
              text(on0).c_str(), text(on1).c_str(), text(off0).c_str(), text(off1).c_str());
  EXPECT_TRUE(same(on0, on1)) << set << ": " << text(on0) << " vs " << text(on1);
  EXPECT_FALSE(same(off0, off1)) << set << ": the grid alone kept " << text(off0) << " (this test shows nothing)";
}

TEST(ThetaSolve, TheDemoSetTurnedKeepsItsDesignOnlyWhenSolved) {
  test::TempDir dir("theta-solve-demo");
  const test::CommandResult c = test::run_fingerforge("parts --out '" + (dir.path() / "parts").string() + "'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json m = nlohmann::json::parse(test::read_text(dir.path() / "parts" / "manifest.json"));
  std::ostringstream y;
  y << "parts:\n";
  for (const nlohmann::json& p : m.at("parts")) {
    y << "  - {name: " << p.at("name").get<std::string>() << ", file: parts/" << p.at("stl").get<std::string>()
      << ", units: mm, mass: " << p.at("mass_g").get<double>() << ", friction: " << p.at("friction").get<double>()
      << "}\n";
  }
  expect_rotation_invariance("the demo set", y.str(), dir.path());
}

TEST(ThetaSolve, ThreeCorpusPartsTurnedKeepTheirDesignOnlyWhenSolved) {
  const auto corpus = test::corpus_dir();
  if (!corpus) GTEST_SKIP() << "the parts corpus (../shared/data/objects) is not here";
  for (const char* f : {"ycb-kwonathan-ycb_urdfs/036_wood_block.stl", "debian-occt-misc/Pump_Nut.step",
                        "ycb-kwonathan-ycb_urdfs/073-a_lego_duplo.ply"}) {
    const test::CorpusFile c = test::corpus_file(f);
    if (!c.missing.empty()) GTEST_SKIP() << c.missing;
  }
  expect_rotation_invariance("the wood block, pump nut and duplo",
                             test::corpus_parts_yaml(*corpus, {{"block", "ycb-kwonathan-ycb_urdfs/036_wood_block.stl",
                                                                "units: m, mass: 400"},
                                                               {"nut", "debian-occt-misc/Pump_Nut.step",
                                                                "up: +y, mass: 190"},
                                                               {"duplo", "ycb-kwonathan-ycb_urdfs/073-a_lego_duplo.ply",
                                                                "units: m, mass: 30"}}),
                             *corpus);
}

}  // namespace
}  // namespace fingerforge
