// The demo job's chosen grasps validated end to end (issue 8 items 4–5): the demo parts, the
// demo design run, then validate_run on its folder, in-process and through the CLI; the same
// run and seed give the same validation.json on 1 and 2 threads; the results are stored with
// the run and the report's table shows every part.
#include "fingerforge/sim/validate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "fingerforge/core/error.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/part/readers.hpp"
#include "fingerforge/report/report.hpp"
#include "fingerforge/sim/statistics.hpp"
#include "fingerforge/store/store.hpp"
#include "sim/sim_fixtures.hpp"
#include "support/support.hpp"

#ifdef FINGERFORGE_HAVE_OCCT
#include "fingerforge/cad/demo_parts.hpp"
#endif

namespace fingerforge::sim {
namespace {

#ifdef FINGERFORGE_HAVE_OCCT
// One demo run for the whole suite (generating the parts and the search take ~20 s).
class SimDemo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("sim-demo");
    const auto files = write_demo_parts(dir_->path() / "parts", DemoPartOptions{});
    std::ostringstream y;
    // The demo's long-stroke gripper (docs/demo-parts.md): the housing and cover are wider than 80 mm.
    // Q_r without SPEC §11.4's contact check (physical's default since issue 15): with it the
    // housing's chosen grasp is (4.90, −5), where MuJoCo's fingers close on two tips only, and
    // the tests below are about the validation's path on grasps that close on three.
    y << "gripper: {opening: {min: 0, max: 150}}\nquality: {robustness: {contact_check: false}}\nparts:\n";
    for (const DemoPartFiles& f : files) {
      y << "  - name: " << f.part.name << "\n    file: parts/" << f.stl.filename().string() << "\n    units: mm\n"
        << "    mass: " << f.mass_g << "\n    friction: " << f.part.friction << "\n";
    }
    test::write_text(dir_->path() / "demo.yaml", y.str());
    DesignRunOptions o;
    o.out_dir = dir_->path();
    o.threads = 2;
    run_ = new DesignRun(run_design(read_job(dir_->path() / "demo.yaml"), o));
  }
  static void TearDownTestSuite() {
    delete run_;
    delete dir_;
  }
  // The chosen grasps, one cycle, one perturbed pose: the whole path at a test's cost.
  static ValidationOptions quick(int threads) {
    ValidationOptions o;
    o.threads = threads;
    o.settings.chosen_only = true;
    o.settings.samples = 1;
    o.settings.trial.cycles = 1;
    return o;
  }
  static test::TempDir* dir_;
  static DesignRun* run_;
};
test::TempDir* SimDemo::dir_ = nullptr;
DesignRun* SimDemo::run_ = nullptr;

TEST_F(SimDemo, ChosenGraspsAreValidatedAndStoredWithTheRun) {
  ASSERT_TRUE(run_->result.chosen.has_value());
  ValidationOptions o = quick(2);
  const ValidationResult r = validate_run(dir_->path(), o);
  std::printf("%s", validation_summary_text(r).c_str());
  EXPECT_EQ(r.run_id, run_->run_id);
  EXPECT_EQ(r.d_f, run_->result.designs[*run_->result.chosen].d_f);
  ASSERT_EQ(r.parts.size(), run_->parts.size());
  for (std::size_t j = 0; j < r.parts.size(); ++j) {
    const PartValidation& p = r.parts[j];
    EXPECT_EQ(p.name, run_->job.parts[j].name);
    EXPECT_TRUE(p.skipped.empty()) << p.skipped;
    EXPECT_GE(p.prisms, 1u);
    ASSERT_EQ(p.grasps.size(), 1u);
    const GraspValidation& g = p.grasps[0];
    EXPECT_EQ(g.role, "chosen");
    const PoseOutcome& best = run_->result.outcomes.at(j, *run_->result.chosen, *run_->result.summaries[*run_->result.chosen].parts[j].best);
    EXPECT_DOUBLE_EQ(g.q_net, best.m.q_net);
    EXPECT_DOUBLE_EQ(g.q_r, best.m.q_r);
    // The fingers close on the part's three contacts: finger 1's tip, and both of finger 2's
    // (their contacts d_f apart along y_g). MuJoCo makes one contact per tip and convex piece,
    // so a tip over a piece boundary counts twice (the housing's chosen grasp: 4).
    EXPECT_GE(g.nominal.tip_contacts, 3) << p.name;
    double lo2 = 1e9, hi2 = -1e9;
    int on1 = 0;
    for (const TrialContact& c : g.nominal.held.contacts) {
      if (c.plate) continue;  // a plate may touch too (the skew plate's slope), besides the tips
      if (c.finger == 1) {
        ++on1;
      } else {
        lo2 = std::min(lo2, c.p_O.dot(g.pose.y_g()));
        hi2 = std::max(hi2, c.p_O.dot(g.pose.y_g()));
      }
    }
    EXPECT_GE(on1, 1) << p.name << ": finger 1 touched";
    EXPECT_GT(hi2 - lo2, 0.5 * r.d_f) << p.name << ": both of finger 2's tips touched";
    // … as each contact's tip says: every tip bore, so the trial's grasp is the planned one.
    EXPECT_TRUE(every_tip_bears(g.nominal.held.contacts, g.nominal.held.finger_tips)) << p.name;
    EXPECT_GT(g.nominal.steps, 0);
    ASSERT_EQ(g.perturbed.size(), 1u);
    EXPECT_GT(g.load_point.distance, 0.0);
  }
  // validation.json, and the same text with the run in the store.
  const std::string text = test::read_text(dir_->path() / kValidationFile);
  EXPECT_EQ(text, r.json.dump(2) + "\n");
  // Each trial's contacts as the hold LP sees them: a chosen grasp that held did so on contacts
  // the LP says hold at the trial's grip force (docs/validation.md "Trials against the hold LP").
  for (const nlohmann::json& p : r.json.at("parts")) {
    for (const nlohmann::json& g : p.at("grasps")) {
      const nlohmann::json& hc = g.at("nominal").at("held_contacts");
      EXPECT_EQ(hc.at("at"), "load") << p.at("name");
      EXPECT_GE(hc.at("tips").get<int>(), 3) << p.at("name");
      EXPECT_EQ(hc.at("tips_bearing"), nlohmann::json::parse("[[true], [true, true]]")) << p.at("name");
      EXPECT_TRUE(g.at("every_tip_bore").get<bool>()) << p.at("name");
      if (!g.at("nominal").at("success").get<bool>()) continue;
      ASSERT_TRUE(hc.at("f_req").is_number()) << p.at("name");
      EXPECT_LE(hc.at("f_req").get<double>(), r.grip_force) << p.at("name");
    }
  }
  auto store = store::ResultsStore::open(run_->db_path);
  const auto stored = store->attachment(run_->run_id, kValidationFile);
  ASSERT_TRUE(stored.has_value());
  EXPECT_EQ(*stored, text);
  // The report, drawn from the store alone, has the table with every part.
  const report::ReportData rd = report::load_report_data(*store, run_->run_id);
  ASSERT_TRUE(rd.validation_json.has_value());
  EXPECT_EQ(*rd.validation_json, text);
  const std::string page = report::report_html(rd, {}, {});
  const std::size_t at = page.find("<section class=\"validation\" id=\"validation\">");
  ASSERT_NE(at, std::string::npos);
  const std::string html = page.substr(at, page.find("</section>", at) - at);
  EXPECT_NE(page.find("<a href=\"#validation\">Validation</a>"), std::string::npos);
  for (const PartValidation& p : r.parts) EXPECT_NE(html.find("<td>" + p.name + "</td>"), std::string::npos) << p.name;
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"" + std::string(r.parts[0].grasps[0].nominal.success ? "pass\">yes" : "fail\">no")),
            std::string::npos);
}

TEST_F(SimDemo, SameSeedGivesTheSameValidationOnOneAndTwoThreads) {
  ValidationOptions one = quick(1), two = quick(2);
  one.write_file = two.write_file = false;
  one.store = two.store = false;
  one.settings.trial.load = two.settings.trial.load = 0;  // half the simulated time
  const ValidationResult a = validate_run(dir_->path(), one);
  const ValidationResult b = validate_run(dir_->path(), two);
  EXPECT_EQ(a.json.dump(), b.json.dump());
}

// Issue 15 §1: halving the time step, and doubling the solver's iterations (main and no-slip),
// changes no verdict on the demo's chosen grasps (nominal trials at the defaults, the run's
// gripper.force and the derived tip torsion, with one cycle and the 5 N load to keep it cheap;
// docs/validation.md has the five-cycle check). At the earlier 0.5 ms step the rosette's changed.
TEST_F(SimDemo, HalfTheTimeStepOrTwiceTheIterationsChangesNoChosenVerdict) {
  auto run = [&](const char* what, const std::function<void(PhysicsSettings&)>& change) {
    ValidationOptions o;
    o.threads = 2;
    o.settings.chosen_only = true;
    o.settings.samples = 0;
    o.settings.trial.cycles = 1;
    o.write_file = o.store = false;
    change(o.settings.physics);
    const auto t0 = std::chrono::steady_clock::now();
    const ValidationResult r = validate_run(dir_->path(), o);
    std::string line = std::string(what) + ":";
    for (const PartValidation& p : r.parts) {
      const TrialResult& n = p.grasps.at(0).nominal;
      char b[160];
      std::snprintf(b, sizeof b, " %s %s (%.2f mm, %.2f deg%s%s)", p.name.c_str(), n.success ? "holds" : "fails",
                    n.max.slip_mm, n.max.rotation_deg, n.success ? "" : ", ", n.failed_phase.c_str());
      line += b;
    }
    std::printf("%s; %.1f s\n", line.c_str(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return r;
  };
  const ValidationResult base = run("defaults", [](PhysicsSettings&) {});
  EXPECT_EQ(base.grip_force, 70.0);
  const ValidationResult half = run("half the time step", [](PhysicsSettings& p) { p.timestep /= 2; });
  const ValidationResult iters = run("200 + 20 iterations", [](PhysicsSettings& p) {
    p.solver_iterations *= 2;
    p.noslip_iterations *= 2;
  });
  for (const ValidationResult* v : {&half, &iters}) {
    ASSERT_EQ(v->parts.size(), base.parts.size());
    for (std::size_t j = 0; j < base.parts.size(); ++j) {
      EXPECT_EQ(v->parts[j].grasps.at(0).nominal.success, base.parts[j].grasps.at(0).nominal.success)
          << base.parts[j].name << (v == &half ? " at half the time step" : " at twice the iterations");
    }
  }
}

TEST_F(SimDemo, CommandPrintsEveryPartAndStoresTheResults) {
  const test::CommandResult c = test::run_fingerforge("validate " + dir_->path().string() +
                                                      " --chosen-only --samples 0 --cycles 1 --load 0 --threads 2");
  EXPECT_EQ(c.exit_code, 0) << c.err;
  for (const PartSpec& p : run_->job.parts) {
    EXPECT_NE(c.out.find("  " + p.name + " ("), std::string::npos) << c.out;
  }
  EXPECT_NE(c.out.find("chosen"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("slip"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("stored with run"), std::string::npos) << c.out;
}

// design --validate: the design, then the validation of its chosen, best-ε and worst grasps,
// stored with the run and in its report (a box, so that it stays quick).
TEST(SimCli, DesignValidateRunsTheTrialsAndTheReportShowsThem) {
  test::TempDir dir("sim-design");
  write_stl_binary(test::box_mesh(40, 30, 20), dir.path() / "box.stl");
  test::write_text(dir.path() / "job.yaml",
                   "gripper: {force: 40}\nfinger: {d_f: [11]}\n"
                   "grasp_space: {theta: {from: 0, to: 3.1, step: 0.5}, y_o: {from: -4, to: 4, step: 4}}\n"
                   "parts:\n  - name: box\n    file: box.stl\n    mass: 100\n    friction: 0.6\n");
  const test::CommandResult c = test::run_fingerforge("design " + (dir.path() / "job.yaml").string() + " --out " +
                                                      (dir.path() / "out").string() + " --validate --no-fingers --threads 2");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("validation of run 1"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("  box ("), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("chosen"), std::string::npos) << c.out;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / kValidationFile));
  // It grips with the job's gripper.force (SPEC §11.1).
  EXPECT_EQ(nlohmann::json::parse(test::read_text(dir.path() / "out" / kValidationFile)).at("grip_force"),
            (nlohmann::json{{"newtons", 40.0}, {"from", "gripper.force"}}));
  const std::string html = test::read_text(dir.path() / "out" / "report.html");
  EXPECT_NE(html.find("<section class=\"validation\" id=\"validation\">"), std::string::npos);
  EXPECT_NE(html.find("<td>box</td>"), std::string::npos);
}

TEST_F(SimDemo, MissingStoreAndUnchosenRunsAreNamed) {
  test::TempDir empty("sim-empty");
  EXPECT_THROW((void)validate_run(empty.path()), InputError);
  const test::CommandResult c = test::run_fingerforge("validate " + empty.path().string());
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("result.json"), std::string::npos) << c.err;
}
#endif

// --- Issue 15 §2 (SPEC §11.1): validate grips with the run's gripper.force unless
// --grip-force overrides it for one validation; validation.json says which.
// … and loads with the run's hold.load (SPEC §11.3) unless --load overrides it.
TEST(SimCli, ValidateGripsWithTheRunsGripperForceUnlessOverridden) {
  test::TempDir dir("sim-force");
  write_stl_binary(test::box_mesh(40, 30, 20), dir.path() / "box.stl");
  test::write_text(dir.path() / "job.yaml",
                   "gripper: {force: 40}\nhold: {load: 2}\nfinger: {d_f: [11]}\ngrasp_space: {theta: {from: 0, to: 3.1, step: 0.5}, "
                   "y_o: {from: -4, to: 4, step: 4}}\nparts:\n  - name: box\n    file: box.stl\n    mass: 100\n");
  const std::filesystem::path out = dir.path() / "out";
  const auto d = test::run_fingerforge("design '" + (dir.path() / "job.yaml").string() + "' --out '" + out.string() +
                                       "' --no-fingers --no-report --threads 2");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const std::string quick = " --chosen-only --samples 0 --cycles 1 --threads 2";
  auto validation = [&] { return nlohmann::json::parse(test::read_text(out / kValidationFile)); };
  const auto c = test::run_fingerforge("validate '" + out.string() + "'" + quick);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("grip force 40 N per finger (the run's gripper.force), load 2 N (the run's hold.load)"),
            std::string::npos)
      << c.out;
  nlohmann::json v = validation();
  EXPECT_EQ(v.at("load"), (nlohmann::json{{"newtons", 2.0}, {"from", "hold.load"}}));
  EXPECT_EQ(v.at("settings").at("trial").at("load"), 2.0);
  EXPECT_EQ(v.at("grip_force"), (nlohmann::json{{"newtons", 40.0}, {"from", "gripper.force"}}));
  EXPECT_EQ(v.at("settings").at("physics").at("grip_force"), 40.0);
  EXPECT_EQ(v.at("settings").at("physics").at("finger_damping"), 800.0);  // 40 N at 50 mm/s
  const auto o = test::run_fingerforge("validate '" + out.string() + "'" + quick + " --grip-force 25 --load 0");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("grip force 25 N per finger (given for this validation), load 0 N (given for this validation)"),
            std::string::npos)
      << o.out;
  v = validation();
  EXPECT_EQ(v.at("load"), (nlohmann::json{{"newtons", 0.0}, {"from", "option"}}));
  EXPECT_EQ(v.at("grip_force"), (nlohmann::json{{"newtons", 25.0}, {"from", "option"}}));
  EXPECT_EQ(v.at("settings").at("physics").at("grip_force"), 25.0);
  // The model's knobs, each into validation.json's settings; a bad value is named.
  EXPECT_EQ(v.at("settings").at("physics").at("held_step_factor"), 4);
  EXPECT_EQ(v.at("settings").at("collision").at("min_slab"), 0.25);
  const auto k = test::run_fingerforge("validate '" + out.string() + "'" + quick +
                                       " --held-step-factor 1 --noslip-iterations 0 --impratio 10 --min-slab 3"
                                       " --dent-tolerance 0.05");
  ASSERT_EQ(k.exit_code, 0) << k.err;
  v = validation();
  EXPECT_EQ(v.at("settings").at("physics").at("held_step_factor"), 1);
  EXPECT_EQ(v.at("settings").at("physics").at("noslip_iterations"), 0);
  EXPECT_EQ(v.at("settings").at("physics").at("friction_impedance_ratio"), 10.0);
  EXPECT_EQ(v.at("settings").at("collision").at("min_slab"), 3.0);
  EXPECT_EQ(v.at("settings").at("collision").at("max_slab"), 3.0);  // raised to it: no slab thinner
  EXPECT_EQ(v.at("settings").at("collision").at("dent_tolerance"), 0.05);
  const auto bad = test::run_fingerforge("validate '" + out.string() + "'" + quick + " --impratio 0");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("friction_impedance_ratio"), std::string::npos) << bad.err;
  const auto bad_dent = test::run_fingerforge("validate '" + out.string() + "'" + quick + " --dent-tolerance -1");
  EXPECT_EQ(bad_dent.exit_code, 2);
  EXPECT_NE(bad_dent.err.find("dent_tolerance"), std::string::npos) << bad_dent.err;
  const auto bad_step = test::run_fingerforge("validate '" + out.string() + "'" + quick + " --held-step-factor 0");
  EXPECT_EQ(bad_step.exit_code, 2);
  EXPECT_NE(bad_step.err.find("held_step_factor"), std::string::npos) << bad_step.err;
  // The library: the same without the command line.
  ValidationOptions lib;
  lib.settings.chosen_only = true;
  lib.settings.samples = 0;
  lib.settings.trial.cycles = 1;
  lib.settings.load = 0.0;
  lib.write_file = lib.store = false;
  lib.threads = 2;
  EXPECT_EQ(validate_run(out, lib).grip_force, 40.0);
  EXPECT_EQ(validate_run(out, lib).load_from, "option");
  lib.settings.grip_force = 30.0;
  const ValidationResult r = validate_run(out, lib);
  EXPECT_EQ(r.grip_force, 30.0);
  EXPECT_EQ(r.grip_force_from, "option");
  lib.settings.grip_force = -1.0;
  EXPECT_THROW((void)validate_run(out, lib), InputError);
}

// --- Issue 15 §3 and §5: validate --sample draws grasps from the chosen design's feasible ones
// (seeded), records every measure, --find-grip-force the least holding force, and the
// F_req against the least forces, split by the nominal trial's tips (hand-made grasps): the
// every_tip_bore half has the three whose tips all bore, the other the two that lost one, and
// a grasp from a file written before the field is in neither half but in the whole.
TEST(SimAgreement, FreqAgainstTheLeastForceIsSplitByTheTipsThatBore) {
  std::vector<AgreementGrasp> gs;
  auto grasp = [&](double f_req, double least, double rest, std::optional<bool> tips) {
    AgreementGrasp g;
    g.measures.assign(10, 0.5);
    g.measures[8] = -f_req;
    g.share_held = 1.0;
    g.searched = true;
    g.least = least;
    g.least_rest = rest;
    g.f_req = f_req;
    g.f_req_sim_model = f_req;
    g.every_tip_bore = tips;
    g.every_tip_bore_at_f_req = tips;
    gs.push_back(g);
  };
  grasp(20, 21, 20, true);
  grasp(30, 29, 30, true);
  grasp(40, 44, 41, true);
  grasp(25, 90, 70, false);
  grasp(35, 60, 40, false);
  grasp(50, 52, 50, std::nullopt);
  gs[2].every_tip_bore_at_f_req = false;  // at F_req it lost a tip: it moves to the other half there
  const nlohmann::json fr = agreement_json(gs, 200, 1).at("f_req_vs_least_force");
  EXPECT_EQ(fr.at("n").get<std::size_t>(), 6u);
  const nlohmann::json& at = fr.at("tips").at("at_f_req");
  EXPECT_EQ(at.at("every_tip_bore").at("holding").at("n").get<std::size_t>(), 2u);
  EXPECT_EQ(at.at("a_tip_off").at("holding").at("n").get<std::size_t>(), 3u);
  EXPECT_NEAR(at.at("every_tip_bore").at("holding").at("median_ratio").get<double>(), (21.0 / 20 + 29.0 / 30) / 2, 1e-12);
  const nlohmann::json& bore = fr.at("tips").at("nominal").at("every_tip_bore");
  EXPECT_EQ(bore.at("holding").at("n").get<std::size_t>(), 3u);
  EXPECT_EQ(bore.at("holding").at("left_out").get<std::size_t>(), 0u);
  EXPECT_NEAR(bore.at("holding").at("pearson").get<double>(), *pearson({20, 30, 40}, {21, 29, 44}), 1e-12);
  EXPECT_NEAR(bore.at("resting").at("pearson").get<double>(), *pearson({20, 30, 40}, {20, 30, 41}), 1e-12);
  EXPECT_NEAR(bore.at("holding").at("median_ratio").get<double>(), 1.05, 1e-12);  // 21/20, 29/30, 44/40
  const nlohmann::json& off = fr.at("tips").at("nominal").at("a_tip_off");
  EXPECT_EQ(off.at("holding").at("n").get<std::size_t>(), 2u);
  EXPECT_NEAR(off.at("holding").at("median_ratio").get<double>(), (90.0 / 25 + 60.0 / 35) / 2, 1e-12);
  EXPECT_NEAR(off.at("resting").at("ratio_p10").get<double>(), 40.0 / 35 + 0.1 * (70.0 / 25 - 40.0 / 35), 1e-12);
  // The text names both halves.
  nlohmann::json block;
  block["grasps"] = gs.size();
  block["f_req_vs_least_force"] = fr;
  block["measures"] = nlohmann::json::array();
  const std::string text = agreement_text(block);
  EXPECT_NE(text.find("resting, where every tip bore in the nominal trial, over 3 grasps"), std::string::npos) << text;
  EXPECT_NE(text.find("holding, where a tip bore nothing in the nominal trial, over 2 grasps"), std::string::npos) << text;
  EXPECT_NE(text.find("holding, where every tip bore at F_req (the search's try nearest it), over 2 grasps"),
            std::string::npos)
      << text;
}

// The summary line says where a tip bore nothing: in the grip, and at the search's try nearest
// F_req (23 N, nearer 23.4 N than 30 N), but not of a grasp whose every tip bore.
TEST(SimAgreement, TheSummarySaysWhereATipBoreNothing) {
  auto contact = [](int finger, int tip) {
    TrialContact c;
    c.finger = finger;
    c.tip = tip;
    return c;
  };
  TrialResult two;  // finger 2's second tip off
  two.held.finger_tips = {1, 2};
  two.held.contacts = {contact(1, 0), contact(2, 0)};
  TrialResult three = two;
  three.held.contacts.push_back(contact(2, 1));
  ValidationResult r;
  r.json = nlohmann::json::object();  // no agreement block
  r.parts.resize(1);
  r.parts[0].name = "nut";
  GraspValidation g;
  g.role = "chosen";
  g.measures.f_req = 23.4;
  g.measures.obliquity_deg = 57.6;  // past atan 0.6
  g.measures.friction_angle_deg = 30.96;
  g.nominal = two;
  g.grip_force = GripForceResult{};
  g.grip_force->least = 54;
  g.grip_force->tries = {GripForceTry{30.0, three}, GripForceTry{23.0, two}};
  r.parts[0].grasps.push_back(g);
  g.role = "sample";
  g.nominal = three;
  g.measures.obliquity_deg = 30.9;
  g.grip_force->tries = {GripForceTry{23.0, three}};
  r.parts[0].grasps.push_back(g);
  const std::string text = validation_summary_text(r);
  const std::size_t second = text.find("sample");
  ASSERT_NE(second, std::string::npos) << text;
  const std::string first_line = text.substr(0, second), second_line = text.substr(second);
  EXPECT_NE(first_line.find("(F_req 23.4 N), a tip bore nothing at 23 N; a tip bore nothing in the grip"), std::string::npos)
      << text;
  EXPECT_EQ(second_line.find("a tip bore nothing"), std::string::npos) << text;
  EXPECT_NE(first_line.find("; a contact 58 deg from its finger's push, past the friction angle (31 deg): its tip slides as "
                            "the jaw closes"),
            std::string::npos)
      << text;
  EXPECT_EQ(second_line.find("friction angle"), std::string::npos) << text;
}

// "agreement" block ranks the measures against the trials (a box, one short cycle).
TEST(SimCli, SampleAndLeastHoldingForceAndAgreement) {
  test::TempDir dir("sim-sample");
  write_stl_binary(test::box_mesh(40, 30, 20), dir.path() / "box.stl");
  test::write_text(dir.path() / "job.yaml",
                   "hold: {load: 2}\nfinger: {d_f: [11]}\ngrasp_space: {theta: {from: 0, to: 3.1, step: 0.5}, "
                   "y_o: {from: -4, to: 4, step: 4}}\nparts:\n  - name: box\n    file: box.stl\n    mass: 100\n");
  const std::filesystem::path out = dir.path() / "out";
  const auto d = test::run_fingerforge("design '" + (dir.path() / "job.yaml").string() + "' --out '" + out.string() +
                                       "' --no-fingers --threads 2");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const auto c = test::run_fingerforge("validate '" + out.string() +
                                       "' --chosen-only --samples 1 --cycles 1 --threads 2 --sample 2 --seed 5 "
                                       "--find-grip-force");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  std::printf("%s", c.out.c_str());
  EXPECT_NE(c.out.find("least holding force "), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("agreement over "), std::string::npos) << c.out;
  const nlohmann::json v = nlohmann::json::parse(test::read_text(out / kValidationFile));
  const nlohmann::json& gs = v.at("parts").at(0).at("grasps");
  ASSERT_EQ(gs.size(), 3u);  // chosen and two drawn
  EXPECT_EQ(gs[0].at("role"), "chosen");
  std::vector<double> q_fc, held, least;
  for (const nlohmann::json& g : gs) {
    const nlohmann::json& m = g.at("measures");
    // The run is physical with the contact check: its Q_r is that variant, recomputed here.
    EXPECT_DOUBLE_EQ(g.at("q_r").get<double>(), m.at("q_r_contact_check").get<double>()) << g.dump();
    EXPECT_GE(m.at("q_r_lines").get<double>(), m.at("q_r_contact_check").get<double>());
    EXPECT_NEAR(m.at("q_net_paper").get<double>(),
                0.25 * (m.at("q_fc").get<double>() + m.at("q_com").get<double>() + m.at("q_r_lines").get<double>() +
                        m.at("q_v").get<double>()),
                1e-12);
    ASSERT_TRUE(m.at("f_req").is_number());
    EXPECT_NEAR(m.at("q_hold").get<double>(), std::clamp(1 - m.at("f_req").get<double>() / 70.0, 0.0, 1.0), 1e-12);
    // The hold LP with the simulator's contacts (their torsion, a finer cone; the same load):
    // more capacity, so no more force.
    ASSERT_TRUE(m.at("f_req_sim_model").is_number());
    EXPECT_LE(m.at("f_req_sim_model").get<double>(), m.at("f_req").get<double>() * (1 + 1e-9));
    EXPECT_GT(m.at("f_req_sim_model").get<double>(), 0.5 * m.at("f_req").get<double>());
    // The same LP with the close's split: a restriction of it, so never less force; the gap of
    // finger 2's tips within the contact tolerance τ, and the force from which both bear k·δ.
    ASSERT_TRUE(m.at("f_req_close").is_number());
    EXPECT_GE(m.at("f_req_close").get<double>(), m.at("f_req_sim_model").get<double>() * (1 - 1e-7));
    EXPECT_EQ(m.at("tip_gap_mm").at(0).get<double>(), 0.0);  // finger 1 has one tip
    EXPECT_GE(m.at("tip_gap_mm").at(1).get<double>(), 0.0);
    EXPECT_LE(m.at("tip_gap_mm").at(1).get<double>(), 0.1 + 1e-9);
    EXPECT_NEAR(m.at("friction_angle_deg").get<double>(), std::atan(0.6) * 180 / std::numbers::pi, 1e-12);
    EXPECT_NEAR(m.at("every_tip_bears_from").get<double>(),
                m.at("tip_stiffness").get<double>() * m.at("tip_gap_mm").at(1).get<double>(), 1e-9);
    if (!g.at("same_as").is_null()) continue;
    // The least holding force: a whole number of newtons that held, 1 N above one that did not.
    const nlohmann::json& s = g.at("grip_force_search");
    ASSERT_TRUE(s.is_object());
    ASSERT_TRUE(g.at("least_holding_force").is_number());
    const double l = g.at("least_holding_force").get<double>();
    EXPECT_EQ(l, std::round(l));
    if (l > 1) {
      EXPECT_EQ(s.at("below").get<double>(), l - 1);
    }
    bool tried = false;
    for (const nlohmann::json& t : s.at("tries")) {
      EXPECT_EQ(t.at("success").get<bool>(), t.at("force").get<double>() >= l) << t.dump();
      tried = tried || t.at("force").get<double>() == l || l == 70.0;
    }
    EXPECT_TRUE(tried);
    // The least resting force: the same bracket on at_rest over the same tries (and more).
    ASSERT_TRUE(g.at("least_resting_force").is_number()) << g.dump();
    const double rest = g.at("least_resting_force").get<double>();
    EXPECT_EQ(rest, s.at("rest_least").get<double>());
    for (const nlohmann::json& t : s.at("tries")) {
      EXPECT_EQ(t.at("at_rest").get<bool>(), t.at("force").get<double>() >= rest) << t.dump();
      const nlohmann::json& rc = t.at("rest_contacts");
      EXPECT_EQ(rc.at("tips").get<int>(), rc.at("tips_per_finger")[0].get<int>() + rc.at("tips_per_finger")[1].get<int>());
      if (t.at("at_rest").get<bool>()) {
        EXPECT_LE(t.at("rest_motion").at("slip_mm").get<double>(), 0.1);
        EXPECT_LE(t.at("rest_motion").at("rotation_deg").get<double>(), 0.1);
        EXPECT_EQ(rc.at("at"), "load end");
        // A box at rest on its three tips: the LP on them holds it at the force it rested at.
        if (rc.at("tips_per_finger") == nlohmann::json::array({1, 2}) && rc.at("plates") == 0) {
          ASSERT_TRUE(rc.at("f_req").is_number()) << rc.dump();
          EXPECT_LE(rc.at("f_req").get<double>(), t.at("force").get<double>() * 1.1) << t.dump();
        }
      }
    }
    EXPECT_LE(s.at("tries").size(), 10u) << "the brackets start at F_req";
    q_fc.push_back(static_cast<double>(round9(m.at("q_fc").get<double>())));
    held.push_back(static_cast<double>(round9(g.at("sim_score").get<double>())));
    least.push_back(-l);
  }
  const nlohmann::json& a = v.at("agreement");
  EXPECT_EQ(a.at("grasps").get<std::size_t>(), q_fc.size());
  ASSERT_EQ(a.at("measures").size(), 10u);
  const nlohmann::json& fc = a.at("measures").at(0);
  EXPECT_EQ(fc.at("measure"), "q_fc");
  const auto t = kendall_tau_b_pairs(q_fc, least);
  EXPECT_EQ(fc.at("least_force").at("tau_b").is_null(), !t.has_value());
  if (t) {
    EXPECT_NEAR(fc.at("least_force").at("tau_b").get<double>(), *t, 1e-12);
  }
  EXPECT_TRUE(a.at("f_req_vs_least_force").is_object());
  EXPECT_EQ(a.at("f_req_vs_least_force").at("rest").at("n").get<std::size_t>(), q_fc.size());
  // Split by the nominal trial's tips: a grasp's every_tip_bore is its held contacts' tips_bearing
  // all true (finger 1's one tip, finger 2's two), and the two halves share out the grasps.
  std::size_t bore = 0, off = 0;
  for (const nlohmann::json& g : gs) {
    if (!g.at("same_as").is_null()) continue;
    const nlohmann::json& tb = g.at("nominal").at("held_contacts").at("tips_bearing");
    ASSERT_EQ(tb.size(), 2u);
    EXPECT_EQ(tb[0].size(), 1u);
    EXPECT_EQ(tb[1].size(), 2u);
    bool all = true;
    for (const nlohmann::json& finger : tb) {
      for (const nlohmann::json& b : finger) all = all && b.get<bool>();
    }
    EXPECT_EQ(g.at("every_tip_bore").get<bool>(), all) << g.dump();
    ++(all ? bore : off);
  }
  const nlohmann::json& split = a.at("f_req_vs_least_force").at("tips");
  EXPECT_EQ(split.at("nominal").at("every_tip_bore").at("resting").at("n").get<std::size_t>(), bore);
  EXPECT_EQ(split.at("nominal").at("a_tip_off").at("resting").at("n").get<std::size_t>(), off);
  if (off == 0) {
    EXPECT_EQ(split.at("nominal").at("every_tip_bore").at("resting"), a.at("f_req_vs_least_force").at("rest"));
  }
  // At F_req: the search's try nearest F_req (ties to the lower force), its tips as above.
  std::size_t bore_at = 0, off_at = 0;
  for (const nlohmann::json& g : gs) {
    if (!g.at("same_as").is_null()) continue;
    const double f_req = g.at("measures").at("f_req").get<double>();
    const nlohmann::json* near = nullptr;
    for (const nlohmann::json& t : g.at("grip_force_search").at("tries")) {
      const double d = std::abs(t.at("force").get<double>() - f_req);
      if (near == nullptr || d < std::abs(near->at("force").get<double>() - f_req) ||
          (d == std::abs(near->at("force").get<double>() - f_req) && t.at("force") < near->at("force"))) {
        near = &t;
      }
    }
    ASSERT_NE(near, nullptr);
    bool all = true;
    for (const nlohmann::json& finger : near->at("held_contacts").at("tips_bearing")) {
      for (const nlohmann::json& b : finger) all = all && b.get<bool>();
    }
    EXPECT_EQ(g.at("every_tip_bore_at_f_req").get<bool>(), all) << g.dump();
    ++(all ? bore_at : off_at);
  }
  EXPECT_EQ(split.at("at_f_req").at("every_tip_bore").at("holding").at("n").get<std::size_t>(), bore_at);
  EXPECT_EQ(split.at("at_f_req").at("a_tip_off").at("holding").at("n").get<std::size_t>(), off_at);
  // The hold-weight sweep: w = 0, 0.1, …, 1 of Q_net with the four equal. At 1 it is Q_hold's
  // ranking; at 0 it gains nothing over itself; each gain is its τ-b less w = 0's.
  const nlohmann::json& sweep = a.at("hold_weight");
  ASSERT_EQ(sweep.size(), 11u);
  EXPECT_EQ(sweep.at(10).at("hold").get<double>(), 1.0);
  EXPECT_EQ(sweep.at(10).at("share_held").at("tau_b"), a.at("measures").at(9).at("share_held").at("tau_b"));
  EXPECT_EQ(a.at("measures").at(9).at("measure"), "q_hold");
  if (sweep.at(0).at("share_held").at("tau_b").is_number()) {
    EXPECT_EQ(sweep.at(0).at("share_held").at("gain").at("tau_b").get<double>(), 0.0);
    EXPECT_EQ(sweep.at(0).at("share_held").at("gain").at("ci"), nlohmann::json::array({0.0, 0.0}));
    for (const nlohmann::json& e : sweep) {
      if (!e.at("share_held").at("tau_b").is_number()) continue;
      EXPECT_NEAR(e.at("share_held").at("gain").at("tau_b").get<double>(),
                  e.at("share_held").at("tau_b").get<double>() - sweep.at(0).at("share_held").at("tau_b").get<double>(),
                  1e-12);
    }
  }
  // Pooled with itself (validate --agreement-of): twice the grasps, and the block of one file is
  // its own agreement again.
  EXPECT_EQ(pooled_agreement({out}).at("measures"), a.at("measures"));
  const auto p = test::run_fingerforge("validate --agreement-of '" + out.string() + "' '" +
                                       (out / kValidationFile).string() + "' --agreement-json '" +
                                       (dir.path() / "pooled.json").string() + "'");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("agreement over " + std::to_string(2 * q_fc.size()) + " grasps"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("Q_net with Q_hold's weight w"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("  w = 0.5  share held "), std::string::npos) << p.out;
  const nlohmann::json pooled = nlohmann::json::parse(test::read_text(dir.path() / "pooled.json"));
  EXPECT_EQ(pooled.at("grasps").get<std::size_t>(), 2 * q_fc.size());
  EXPECT_EQ(pooled.at("sources").size(), 2u);
  // The report draws the agreement as a figure and a table.
  const std::string html = test::read_text(out / "report.html");
  EXPECT_NE(html.find("Which measure predicts the trials"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(out / "figures" / "validation_agreement.svg"));
  // … with each grasp's resting force in the table and the pooled resting figure below it.
  EXPECT_NE(html.find("<th>at rest from (N)</th>"), std::string::npos);
  EXPECT_NE(html.find("<th>every tip bore: at the grip / at F<sub>req</sub></th>"), std::string::npos);
  EXPECT_NE(html.find("comes to rest under the load (past the slip and rotation limits or not) against F<sub>req</sub> over " +
                      std::to_string(q_fc.size()) + " grasps"),
            std::string::npos);
  EXPECT_NE(html.find("comes to rest under the load (hollow)"), std::string::npos);  // the figure's caption
  // The draw is seeded: the same seed draws the same grasps, the library gives the same poses.
  ValidationOptions lib;
  lib.settings.chosen_only = true;
  lib.settings.samples = 0;
  lib.settings.trial.cycles = 0;
  lib.settings.load = 0.0;
  lib.settings.sample = 2;
  lib.settings.sample_seed = 5;
  lib.write_file = lib.store = false;
  const ValidationResult r = validate_run(out, lib);
  ASSERT_EQ(r.parts.at(0).grasps.size(), 3u);
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_EQ(r.parts[0].grasps[i].role, "sample");
    EXPECT_DOUBLE_EQ(r.parts[0].grasps[i].pose.theta, gs[i].at("theta").get<double>());
    EXPECT_DOUBLE_EQ(r.parts[0].grasps[i].pose.y_o, gs[i].at("y_o").get<double>());
  }
}

// --- Issue 13, defect 1: validate finds the run's own store from any working folder, checks
// that it is that run's, and does not write into another folder's store unasked.

// Two design runs of different boxes, each from its own working folder with `--out out` (a
// relative store path, as a designer types it): A/out and B/out, each with run 1.
class StoreLookup : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const auto& [name, size] : {std::pair{"A", 40.0}, std::pair{"B", 50.0}}) {
      const std::filesystem::path d = dir_.path() / name;
      std::filesystem::create_directories(d);
      write_stl_binary(test::box_mesh(size, 30, 20), d / "box.stl");
      test::write_text(d / "job.yaml", "finger: {d_f: [11]}\ngrasp_space: {theta: {from: 0, to: 3.1, step: 0.5}, "
                                       "y_o: {from: -4, to: 4, step: 4}}\nparts:\n  - name: box_" +
                                           std::string(name) + "\n    file: box.stl\n    mass: 100\n");
      const auto c = test::run_fingerforge_in(d, "design '" + (d / "job.yaml").string() +
                                                    "' --out out --no-fingers --no-report --threads 2");
      ASSERT_EQ(c.exit_code, 0) << c.err;
    }
  }
  std::filesystem::path a() const { return dir_.path() / "A" / "out"; }
  std::filesystem::path b() const { return dir_.path() / "B" / "out"; }
  static std::string validate(const std::filesystem::path& result_dir, const std::string& more = "") {
    return "validate '" + result_dir.string() + "' --chosen-only --samples 0 --cycles 1 --load 0 --threads 2 " + more;
  }
  static bool has_validation(const std::filesystem::path& db) {
    return store::ResultsStore::open(db)->attachment(1, kValidationFile).has_value();
  }
  test::TempDir dir_{"sim-store"};
};

TEST_F(StoreLookup, Defect1_ValidateFromAnotherFolderUsesTheRunsOwnStore) {
  const nlohmann::json prov = nlohmann::json::parse(test::read_text(a() / "result.json")).at("provenance");
  EXPECT_EQ(prov.at("db"), "fingerforge.db");  // relative to result.json's folder
  EXPECT_EQ(std::filesystem::path(prov.at("db_absolute").get<std::string>()),
            std::filesystem::weakly_canonical(a() / "fingerforge.db"));
  // From B's folder, where out/fingerforge.db is B's store with a run 1 of its own.
  const auto c = test::run_fingerforge_in(dir_.path() / "B", validate(a()));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("  box_A ("), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("stored with run 1 in " + (a() / "fingerforge.db").string() + "\n"), std::string::npos) << c.out;
  EXPECT_TRUE(has_validation(a() / "fingerforge.db"));
  EXPECT_FALSE(has_validation(b() / "fingerforge.db")) << "the validation of A went into B's store";
}

// A designer's usual command line: a relative job file and a relative output folder. The run's
// settings name the part files absolutely, so validate finds both the store and the parts.
TEST_F(StoreLookup, Defect1_RelativeJobAndOutputValidateFromElsewhere) {
  const std::filesystem::path c = dir_.path() / "C";
  std::filesystem::create_directories(c / "parts");
  write_stl_binary(test::box_mesh(40, 30, 20), c / "parts" / "box.stl");
  test::write_text(c / "job.yaml", "finger: {d_f: [11]}\ngrasp_space: {theta: {from: 0, to: 3.1, step: 0.5}, "
                                   "y_o: {from: -4, to: 4, step: 4}}\nparts:\n  - {name: box_C, file: parts/box.stl, "
                                   "mass: 100}\n");
  const auto d = test::run_fingerforge_in(c, "design job.yaml --out out --no-fingers --no-report --threads 2");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const nlohmann::json settings = nlohmann::json::parse(test::read_text(c / "out" / "result.json")).at("settings");
  EXPECT_TRUE(std::filesystem::path(settings.at("parts").at(0).at("file").get<std::string>()).is_absolute());
  const auto v = test::run_fingerforge_in(dir_.path(), validate("C/out"));
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("  box_C ("), std::string::npos) << v.out;
  EXPECT_TRUE(has_validation(c / "out" / "fingerforge.db"));
}

TEST_F(StoreLookup, Defect1_AStoreOfAnotherRunIsRefusedNamingBoth) {
  const auto c = test::run_fingerforge(validate(a(), "--db '" + (b() / "fingerforge.db").string() + "'"));
  EXPECT_EQ(c.exit_code, 2) << c.out << c.err;
  EXPECT_NE(c.err.find("fingerforge: error: run 1 in " + (b() / "fingerforge.db").string() + " is not the run in " +
                       a().string() + ": its job settings differ from result.json's (result folder " + a().string() +
                       ", results store " + (b() / "fingerforge.db").string() + "); name the run's store with --db\n"),
            std::string::npos)
      << c.err;
  EXPECT_FALSE(has_validation(b() / "fingerforge.db"));
  // A run id the store does not have.
  const auto r = test::run_fingerforge(validate(a(), "--run 7"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((a() / "fingerforge.db").string() + ": has no run 7, which " + (a() / "result.json").string() +
                       " names"),
            std::string::npos)
      << r.err;
}

TEST_F(StoreLookup, Defect1_ACopiedFolderDoesNotWriteIntoTheOriginalsStore) {
  namespace fs = std::filesystem;
  // Copied with its store: the copy's own store is found and written.
  const fs::path with = dir_.path() / "copy-with-store";
  fs::copy(a(), with, fs::copy_options::recursive);
  const auto c = test::run_fingerforge(validate(with));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("stored with run 1 in " + (with / "fingerforge.db").string() + "\n"), std::string::npos) << c.out;
  EXPECT_TRUE(has_validation(with / "fingerforge.db"));
  EXPECT_FALSE(has_validation(a() / "fingerforge.db"));
  // Copied without it: result.json's absolute path leads to the original's store, which is
  // not written without --db.
  const fs::path without = dir_.path() / "copy-without-store";
  fs::create_directories(without);
  fs::copy_file(a() / "result.json", without / "result.json");
  const auto r = test::run_fingerforge(validate(without));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("fingerforge: error: " + (without / "result.json").string() + ": its results store " +
                       fs::weakly_canonical(a() / "fingerforge.db").string() + " is outside the result folder " +
                       without.string() + " (a copied or moved folder, or a design run with --db); validating would "
                       "add to that store, so name it with --db to use it, or copy the store into the folder\n"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(has_validation(a() / "fingerforge.db"));
  EXPECT_FALSE(fs::exists(without / kValidationFile));
  // Named with --db, it is used.
  const auto e = test::run_fingerforge(validate(without, "--db '" + (a() / "fingerforge.db").string() + "'"));
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_TRUE(has_validation(a() / "fingerforge.db"));
}

}  // namespace
}  // namespace fingerforge::sim
