// design --verify end to end (issue 15 §6, pipeline/verify.hpp): a box job, two designs, the
// top two grasps each, one cycle and the load: the trials, the verified choice in result.json,
// verify.json in the folder and the store, the same on 1 and 2 threads, and a rerun that
// simulates nothing. The choice itself is tested without physics in tests/design.
#include "fingerforge/pipeline/verify.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <optional>

#include "fingerforge/part/readers.hpp"
#include "fingerforge/pipeline/pipeline.hpp"
#include "fingerforge/sim/executor.hpp"
#include "fingerforge/store/store.hpp"
#include "sim/sim_fixtures.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

using nlohmann::json;

std::filesystem::path box_job(const test::TempDir& dir) {
  write_stl_binary(test::box_mesh(40, 30, 20), dir.path() / "box.stl");
  const std::filesystem::path job = dir.path() / "job.yaml";
  test::write_text(job,
                   // Q_hold without weight (as before its default was set): the two designs
                   // lie within 5 % of each other, which is what --verify is tested on.
                   "gripper: {force: 40}\nfinger: {d_f: [11, 15]}\nquality: {weights: {hold: 0}}\n"
                   "grasp_space: {theta: {from: 0, to: 3.1, step: 0.5}, y_o: {from: -4, to: 4, step: 4}}\n"
                   "parts:\n  - name: box\n    file: box.stl\n    mass: 100\n    friction: 0.6\n");
  return job;
}

PipelineResult verify_box(const Job& job, const std::filesystem::path& out, int threads,
                          sim::TrialExecutor* executor = nullptr) {
  PipelineOptions po;
  po.design.out_dir = out;
  po.design.threads = threads;
  po.fingers = false;
  po.report = false;
  VerifyOptions vo;
  vo.settings.grasps = 2;
  vo.cycles = 1;
  vo.executor = executor;
  po.verify = vo;
  return run_job(job, po);
}

json read_json(const std::filesystem::path& p) { return json::parse(test::read_text(p)); }

TEST(SimVerify, BoxJobIsVerifiedTheSameOnOneAndTwoThreadsAndARerunSimulatesNothing) {
  test::TempDir dir("sim-verify");
  const Job job = read_job(box_job(dir));
  const std::filesystem::path one = dir.path() / "one", two = dir.path() / "two";
  const PipelineResult a = verify_box(job, one, 1);
  ASSERT_TRUE(a.run.verification.has_value());
  const Verification& v = *a.run.verification;
  // The two designs' FS lie within 5 % of each other (d_f 11 the higher): two grasps each.
  ASSERT_EQ(v.designs.size(), 2u);
  EXPECT_DOUBLE_EQ(v.designs[0].d_f, 11.0);
  EXPECT_DOUBLE_EQ(v.designs[1].d_f, 15.0);
  EXPECT_EQ(v.trials, 4u);
  EXPECT_EQ(v.simulated, 4u);
  EXPECT_EQ(v.reused, 0u);
  EXPECT_DOUBLE_EQ(v.grip_force, 40.0);  // the job's gripper.force
  EXPECT_DOUBLE_EQ(v.load, 5.0);         // its hold.load
  EXPECT_EQ(v.cycles, 1);
  // A 100 g box squeezed at 40 N holds on every grasp (the trial tests: 20 N suffices), so
  // the verified choice is the analytic one, its best grasp.
  for (const VerifiedDesign& d : v.designs) {
    for (const VerifiedGrasp& g : d.parts[0].grasps) {
      EXPECT_TRUE(g.simulated);
      EXPECT_TRUE(g.held) << d.d_f << " " << g.theta << " " << g.y_o << ": " << g.failed_phase;
      EXPECT_EQ(g.tip_contacts, 3);
      EXPECT_EQ(g.every_tip_bore, std::optional<bool>(true));  // each of the three tips bore
    }
  }
  EXPECT_EQ(v.chosen, v.analytic);
  EXPECT_EQ(a.run.result.chosen, v.chosen);
  // result.json and the store's copy: chosen by verify, both choices, the verified grasp.
  const json r = read_json(one / "result.json");
  EXPECT_EQ(r.at("chosen").at("by"), "verify");
  EXPECT_EQ(r.at("verify").at("verified").at("d_f"), 11.0);
  EXPECT_EQ(r.at("verify").at("analytic").at("d_f"), 11.0);
  EXPECT_EQ(r.at("verify").at("parts")[0].at("held"), true);
  EXPECT_EQ(r.at("verify").at("trials"), (json{{"total", 4}, {"simulated", 4}, {"reused", 0}}));
  const auto db = store::ResultsStore::open(one / "fingerforge.db");
  EXPECT_EQ(json::parse(db->run(a.run.run_id)->result_json), r);
  EXPECT_EQ(db->attachment(a.run.run_id, kVerifyFile), test::read_text(one / kVerifyFile));

  // Two threads: the same verify.json (both are run 1 of a new store).
  (void)verify_box(job, two, 2);
  EXPECT_EQ(test::read_text(two / kVerifyFile), test::read_text(one / kVerifyFile));

  // The rerun reuses every trial and comes to the same outcomes.
  const PipelineResult b = verify_box(job, one, 2);
  ASSERT_TRUE(b.run.verification.has_value());
  EXPECT_EQ(b.run.run_id, 2);
  EXPECT_EQ(b.run.verification->simulated, 0u);
  EXPECT_EQ(b.run.verification->reused, 4u);
  const json first = read_json(two / kVerifyFile), again = read_json(one / kVerifyFile);
  EXPECT_EQ(again.at("verification").at("designs"), first.at("verification").at("designs"));
  EXPECT_EQ(again.at("verification").at("verified"), first.at("verification").at("verified"));
  for (const VerifiedDesign& d : b.run.verification->designs) {  // reused with the trial's tips
    for (const VerifiedGrasp& g : d.parts[0].grasps) EXPECT_EQ(g.every_tip_bore, std::optional<bool>(true));
  }
  EXPECT_EQ(first.at("verification").at("designs")[0].at("parts")[0].at("grasps")[0].at("every_tip_bore"), true);

  // Another trial setting is another key: two cycles simulate again.
  PipelineOptions po;
  po.design.out_dir = one;
  po.design.threads = 2;
  po.fingers = po.report = false;
  VerifyOptions vo;
  vo.settings.grasps = 1;
  vo.settings.max_designs = 1;
  vo.cycles = 0;
  po.verify = vo;
  const PipelineResult c = run_job(job, po);
  EXPECT_EQ(c.run.verification->trials, 1u);
  EXPECT_EQ(c.run.verification->simulated, 1u);
}

// Runs the first `n` trials here, then fails, as a run whose rank dies or that is stopped does.
class FailingAfter final : public sim::TrialExecutor {
 public:
  explicit FailingAfter(std::size_t n) : n_(n) {}
  std::vector<sim::TrialOutcome> run(const std::vector<sim::TrialModel>& models, const std::vector<sim::TrialTask>& tasks,
                                     const Finished& finished) override {
    const std::vector<sim::TrialTask> first(tasks.begin(), tasks.begin() + std::min(n_, tasks.size()));
    (void)sim::run_here(models, first, 1, finished);
    throw std::runtime_error("a rank died");
  }

 private:
  std::size_t n_;
};

// A verification that fails keeps the trials it simulated in the store (verify-partial.json);
// the next run reuses them, simulates only the rest and comes to the same outcomes; a finished
// verification leaves no checkpoint behind.
TEST(SimVerify, AFailedVerificationKeepsItsTrialsAndTheRerunReusesThem) {
  test::TempDir dir("sim-verify-resume");
  const Job job = read_job(box_job(dir));
  const std::filesystem::path whole = dir.path() / "whole", out = dir.path() / "resumed";
  (void)verify_box(job, whole, 1);
  FailingAfter failing(3);
  EXPECT_THROW((void)verify_box(job, out, 1, &failing), std::runtime_error);
  {
    const auto db = store::ResultsStore::open(out / "fingerforge.db");
    EXPECT_FALSE(db->attachment(1, kVerifyFile));
    const auto partial = db->attachment(1, kVerifyPartialFile);
    ASSERT_TRUE(partial) << "the failed run kept no checkpoint";
    const json p = json::parse(*partial);
    EXPECT_EQ(p.at("partial"), true);
    EXPECT_EQ(p.at("verification").at("designs")[0].at("parts")[0].at("grasps").size(), 3u);
  }
  const PipelineResult b = verify_box(job, out, 2);
  ASSERT_TRUE(b.run.verification.has_value());
  EXPECT_EQ(b.run.run_id, 2);
  EXPECT_EQ(b.run.verification->trials, 4u);
  EXPECT_EQ(b.run.verification->reused, 3u);
  EXPECT_EQ(b.run.verification->simulated, 1u);
  const json first = read_json(whole / kVerifyFile), again = read_json(out / kVerifyFile);
  EXPECT_EQ(again.at("verification").at("designs"), first.at("verification").at("designs"));
  EXPECT_EQ(again.at("verification").at("verified"), first.at("verification").at("verified"));
  const auto db = store::ResultsStore::open(out / "fingerforge.db");
  EXPECT_FALSE(db->attachment(2, kVerifyPartialFile)) << "a finished verification removes its checkpoint";
  EXPECT_TRUE(db->attachment(2, kVerifyFile));
}

TEST(SimVerify, DesignVerifyPrintsBothChoicesAndTheReportHasTheTable) {
  test::TempDir dir("sim-verify-cli");
  const std::filesystem::path job = box_job(dir), out = dir.path() / "out";
  const test::CommandResult c = test::run_fingerforge("design '" + job.string() + "' --out '" + out.string() +
                                                      "' --verify 1 --verify-designs 1 --verify-cycles 0 --no-fingers "
                                                      "--threads 2 --quiet");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("verified design: d_f = 11 mm, FS = 0.6792, 1 of 1 part held by a simulated grasp (the analytic "
                       "choice); 1 design × the top 1 grasps per part, 40 N, 5 N load, 0 cycles: 1 trial, 1 simulated, "
                       "0 reused"),
            std::string::npos)
      << c.out;
  const std::string html = test::read_text(out / "report.html");
  EXPECT_NE(html.find("<section class=\"verify\" id=\"verify\">"), std::string::npos);
  EXPECT_NE(html.find("11 (chosen)"), std::string::npos);
  // validate's "chosen" role is the verified grasp verify.parts[] names: here made the design's
  // worst grasp (another stored pose), so that it differs from the analytic best.
  {
    json r = read_json(out / "result.json");
    ASSERT_EQ(r.at("chosen").at("by"), "verify");
    const double d_f = r.at("chosen").at("d_f").get<double>();
    json worst;
    for (const json& d : r.at("designs")) {
      if (d.at("d_f").get<double>() == d_f) worst = d.at("parts").at(0).at("worst");
    }
    ASSERT_TRUE(worst.is_object());
    const json best_pose = r.at("verify").at("parts").at(0);
    ASSERT_FALSE(worst.at("theta") == best_pose.at("theta") && worst.at("y_o") == best_pose.at("y_o"));
    r["verify"]["parts"][0]["theta"] = worst.at("theta");
    r["verify"]["parts"][0]["y_o"] = worst.at("y_o");
    test::write_text(out / "result.json", r.dump(2) + "\n");
    const test::CommandResult v = test::run_fingerforge("validate '" + out.string() +
                                                        "' --chosen-only --samples 0 --cycles 0 --load 0 --no-report --quiet");
    ASSERT_EQ(v.exit_code, 0) << v.err;
    const json g = read_json(out / "validation.json").at("parts").at(0).at("grasps").at(0);
    EXPECT_EQ(g.at("role"), "chosen");
    EXPECT_EQ(g.at("theta"), worst.at("theta"));
    EXPECT_EQ(g.at("y_o"), worst.at("y_o"));
  }
  // A run without --verify removes the earlier verify.json.
  const test::CommandResult d = test::run_fingerforge("design '" + job.string() + "' --out '" + out.string() +
                                                      "' --no-fingers --no-report --threads 2");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_FALSE(std::filesystem::exists(out / kVerifyFile));
  EXPECT_NE(d.err.find("verify.json"), std::string::npos) << d.err;
  EXPECT_FALSE(read_json(out / "result.json").contains("verify"));
}

TEST(SimVerify, BadOptionValuesAreNamed) {
  test::TempDir dir("sim-verify-bad");
  const std::filesystem::path job = box_job(dir), out = dir.path() / "out";
  const auto err = [&](const std::string& opts) {
    const test::CommandResult c = test::run_fingerforge("design " + opts + " --out '" + out.string() + "'");
    EXPECT_EQ(c.exit_code, 2) << opts << ": " << c.err;
    return c.err;
  };
  const std::string j = "'" + job.string() + "'";
  EXPECT_NE(err(j + " --verify 0").find("--verify: expected a number of grasps per part ≥ 1, found '0'"), std::string::npos);
  EXPECT_NE(err("--verify " + j).find("give the job file before --verify, or write --verify=K"), std::string::npos);
  EXPECT_NE(err(j + " --verify --verify-within 100").find("--verify-within: expected a percentage in [0, 100), found 100"),
            std::string::npos);
  EXPECT_NE(err(j + " --verify --verify-designs 0").find("--verify-designs: expected a whole number ≥ 1, found 0"),
            std::string::npos);
  EXPECT_NE(err(j + " --verify --verify-cycles -1").find("--verify-cycles: expected a whole number ≥ 0, found -1"),
            std::string::npos);
  EXPECT_NE(err(j + " --verify-cycles 1").find("--verify-cycles requires --verify"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out / "result.json"));
}

}  // namespace
}  // namespace fingerforge
