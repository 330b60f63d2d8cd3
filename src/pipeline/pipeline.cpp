// A design job end to end: design → fingers → validation → report (pipeline.hpp).
#include "fingerforge/pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <exception>
#include <functional>
#include <system_error>
#include <thread>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/io.hpp"
#include "fingerforge/part/readers.hpp"
#include "fingerforge/report/report.hpp"
#include "fingerforge/store/store.hpp"

#ifdef FINGERFORGE_HAVE_OCCT
#include <nlohmann/json.hpp>

#include "fingerforge/cad/finger.hpp"
#include "fingerforge/cad/robot.hpp"
#include "fingerforge/core/version.hpp"
#include "fingerforge/design/verify.hpp"
#endif
#ifdef FINGERFORGE_HAVE_SIM
#include "fingerforge/sim/validate.hpp"
#endif

namespace fingerforge {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

#ifdef FINGERFORGE_HAVE_OCCT
using ojson = nlohmann::ordered_json;

ojson matrix_json(const Mat4& T) {
  ojson rows = ojson::array();
  for (int i = 0; i < 4; ++i) {
    ojson row = ojson::array();
    for (int j = 0; j < 4; ++j) row.push_back(T(i, j) == 0.0 ? 0.0 : T(i, j));  // no "-0.0"
    rows.push_back(row);
  }
  return rows;
}

// The part's frame O in its file's frame (m): p_file = R_OFᵀ·p_O + the COM in the file's axes
// (part/part.hpp), the file's coordinates after units and scale.
Mat4 T_file_O(const Part& part) {
  Mat4 T = Mat4::Identity();
  T.block<3, 3>(0, 0) = part.R_OF.transpose();
  T.block<3, 1>(0, 3) = part.com_file_mm * 1e-3;
  return T;
}

// The pose the run chose for part pi: the verified grasp with design --verify, else the best.
std::size_t chosen_pose(const DesignRun& run, std::size_t pi) {
  if (run.verification) {
    const VerifiedPart& p = run.verification->chosen_design().parts[pi];
    if (!p.grasps.empty()) return p.grasps[p.chosen].pose;
  }
  return *run.result.summaries[*run.result.chosen].parts[pi].best;
}

std::string grasps_text(const DesignRun& run, const RobotModel& model) {
  const SearchResult& r = run.result;
  if (!r.chosen) throw InputError("grasps.json: no design was chosen");
  const std::size_t di = *r.chosen;
  const FingerShape shape = finger_shape(run.job.finger, r.designs[di]);
  const std::size_t n1 = shape.finger_tips(1).size();
  ojson root;
  root["generator"] = std::string("fingerforge ") + kVersion;
  root["units"] = "m, rad; Q and FS are fingerforge's (docs/design.md)";
  root["matrices"] = "row-major 4x4 homogeneous transforms; T_A_B maps a point in frame B to frame A";
  root["frames"] = "O: the part's frame (SPEC 1); file: the part file's own axes and origin, after units and scale; "
                   "hand: the URDF's root link (flange, z towards the fingers); tcp: on the contact plane, mid-jaw";
  ojson hand;
  hand["name"] = model.hand.name;
  hand["urdf"] = "hand.urdf";
  hand["mjcf"] = "hand.xml";
  hand["joints"] = {"finger1_joint", "finger2_joint"};
  hand["joint_lower_m"] = model.hand.joint_lower;
  hand["joint_upper_m"] = model.hand.joint_upper;
  hand["closed_position_m"] = 0.0;
  Mat4 T_hand_tcp = Mat4::Identity();
  T_hand_tcp(2, 3) = model.tcp_z();
  hand["T_hand_tcp"] = matrix_json(T_hand_tcp);
  root["hand"] = hand;
  root["design"] = {{"label", design_label(r.designs[di], run.job.finger)},
                    {"d_f_mm", r.designs[di].d_f},
                    {"tip_depth_mm", r.designs[di].tip_depth},
                    {"fs", r.summaries[di].score}};
  ojson parts = ojson::array();
  for (std::size_t pi = 0; pi < run.parts.size(); ++pi) {
    const PreparedPart& part = run.parts[pi];
    const Mat4 T_fO = T_file_O(part.part);
    // The chosen pose, then the best by Q_net that is not it.
    std::vector<std::size_t> poses{chosen_pose(run, pi)};
    if (pi < r.comparison.parts.size()) {
      for (const RankedGrasp& g : r.comparison.parts[pi].by_q_net) {
        if (g.pose != poses[0]) {
          poses.push_back(g.pose);
          break;
        }
      }
    }
    ojson grasps = ojson::array();
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const PoseOutcome o = r.outcomes.at(pi, di, poses[k]);
      const GraspPose pose = pose_of(r.grid, poses[k], o);
      double front1 = o.s[0], front2 = o.s[n1];
      for (std::size_t i = 0; i < n1; ++i) front1 = std::min(front1, o.s[i]);
      for (std::size_t i = n1; i < o.n_contacts; ++i) front2 = std::max(front2, o.s[i]);
      const HandGrasp hg = hand_grasp(model, pose, part.z_c, front1, front2);
      ojson g;
      g["rank"] = k == 0 ? "chosen" : "next_best";
      g["theta_rad"] = pose.theta;
      g["y_o_mm"] = pose.y_o;
      g["z_c_mm"] = part.z_c;
      g["q_net"] = o.m.q_net;
      g["q_fc"] = o.m.q_fc;
      g["opening_m"] = hg.opening_m;
      g["finger_joints_m"] = {hg.joint_m, hg.joint_m};
      g["within_stroke"] = hg.within_stroke;
      g["T_O_hand"] = matrix_json(hg.T_O_hand);
      g["T_file_hand"] = matrix_json(T_fO * hg.T_O_hand);
      g["T_O_tcp"] = matrix_json(hg.T_O_tcp);
      ojson contacts = ojson::array();
      for (const Contact& c : pose_contacts(part, pose, shape, o)) {
        contacts.push_back({c.p_O.x() * 1e-3, c.p_O.y() * 1e-3, c.p_O.z() * 1e-3});
      }
      g["contacts_O_m"] = contacts;
      grasps.push_back(g);
    }
    parts.push_back({{"name", part.spec.name}, {"file", part.spec.file.string()}, {"T_file_O", matrix_json(T_fO)},
                     {"grasps", grasps}});
  }
  root["parts"] = parts;
  return root.dump(2) + "\n";
}
#endif

}  // namespace

std::string robot_grasps_text(const DesignRun& run) {
#ifdef FINGERFORGE_HAVE_OCCT
  if (!run.result.chosen) throw InputError("grasps.json: no design was chosen");
  RobotModel m;  // the hand's geometry alone: the poses need no finger masses
  m.shape = finger_shape(run.job.finger, run.result.designs[*run.result.chosen]);
  m.hand = robot_hand(m.shape, run.job.gripper, run.job.method);
  return grasps_text(run, m);
#else
  (void)run;
  throw InputError("grasps.json: this fingerforge was built without OpenCASCADE");
#endif
}

bool write_chosen_fingers(const DesignRun& run, const std::filesystem::path& out_dir, std::string& line, bool robot) {
  line.clear();
  if (!run.result.chosen) return false;
#ifdef FINGERFORGE_HAVE_OCCT
  FingerDesign d;
  d.grasp_depth = run.job.grasp_space.depth;
  try {
    d.shape = finger_shape(run.job.finger, run.result.designs[*run.result.chosen]);
    const FingerFiles files = write_fingers(d, out_dir);
    // The preview and the manifest go into the store with the run, so that the report
    // (drawn from the store alone) shows them and a re-drawn report is the same.
    {
      const auto db = store::ResultsStore::open(run.db_path);
      for (const char* name : {"preview.png", "fingers.json"}) {
        const std::filesystem::path p = files.dir / name;
        if (std::filesystem::exists(p)) db->put_attachment(run.run_id, std::string("fingers/") + name, read_file(p));
      }
    }
    line = "fingers for " + design_label(run.result.designs[*run.result.chosen], run.job.finger) +
           " (finger1, finger2 as STEP, STL, 3MF; preview.png) in " + files.dir.string();
    if (robot) {
      const std::filesystem::path dir = files.dir / kRobotDirName;
      try {
        const RobotModel model = robot_model(d, run.job.gripper, run.job.method);
        const RobotFiles rf = write_robot(model, files, dir);
        write_file(dir / "grasps.json", grasps_text(run, model));
        line += "\nrobot: the " + model.hand.name + " with these fingers (hand.urdf, hand.xml) and grasps.json in " +
                rf.dir.string();
      } catch (const InputError& e) {
        (void)remove_robot_files(dir);
        line += std::string("\nrobot not written: ") + e.what();
      }
    }
    return true;
  } catch (const InputError& e) {
    line = std::string("fingers not written: ") + e.what();
    return false;
  }
#else
  (void)out_dir;
  line = "fingers not written: this fingerforge was built without OpenCASCADE";
  return false;
#endif
}

bool write_run_report(const std::filesystem::path& db, std::int64_t run_id, const std::filesystem::path& out_dir,
                      std::string& line, bool pdf, const std::function<void()>& before_page) {
  try {
    report::ReportOptions o;
    o.out_dir = out_dir;
    o.run_id = run_id;
    o.pdf = pdf;
    o.before_page = before_page;
    const report::ReportFiles files = report::write_report(db, o);
    line = "report in " + files.html.string() + " (" + std::to_string(files.figures) + " figures in " +
           (out_dir / "figures").string() + ")";
    return true;
  } catch (const InputError& e) {
    line = std::string("report not written: ") + e.what();
    return false;
  }
}

PipelineResult run_job(const Job& job, const PipelineOptions& options,
                       const std::function<void(const PipelineEvent&)>& on_event) {
  const auto emit = [&](PipelineEvent e) {
    if (on_event) on_event(e);
  };
  PipelineResult res;
  res.run = run_design(job, options.design);
  DesignRun& run = res.run;
  const std::filesystem::path& out = options.design.out_dir;
  const bool chosen = run.result.chosen.has_value();
  {
    PipelineEvent e;
    e.kind = PipelineEvent::Kind::designed;
    e.run = &run;
    emit(e);
  }
  // What this run writes; the rest of an earlier run's outputs in out_dir goes now.
  RunOutputs& writes = res.written;
  writes.fingers = chosen && options.fingers;
  writes.robot = writes.fingers && options.robot;
  writes.report = options.report;
  writes.validation = chosen && options.validate;
  writes.verification = chosen && options.verify.has_value();
  const auto removed = [&](bool first) {
    PipelineEvent e;
    e.kind = PipelineEvent::Kind::removed;
    e.run = &run;
    e.first = first;
    e.removed = remove_previous_outputs(out, writes);
    emit(e);
  };
  removed(true);
  if (options.verify) {
    const auto t0 = Clock::now();
    VerifyOptions vo = *options.verify;
    vo.threads = options.design.threads;
    vo.lp = options.design.lp;
    vo.write_file = options.design.write_outputs;
    PipelineEvent e;
    e.kind = PipelineEvent::Kind::verified;
    e.run = &run;
    const Verification* v = verify_run(run, vo);
    e.ok = v != nullptr;
    if (v) e.line = verification_text(*v);
    emit(e);
    res.verify_s = seconds_since(t0);
  }
  // A stage that may fail without failing the run: fingers, report.
  const auto stage = [&](PipelineEvent::Kind kind, bool& wanted, std::optional<double>& seconds, auto&& write) {
    const auto t0 = Clock::now();
    PipelineEvent e;
    e.kind = kind;
    e.run = &run;
    e.ok = write(e.line);
    emit(e);
    if (!e.ok) {
      wanted = false;
      removed(false);
    }
    seconds = seconds_since(t0);
  };
  // With nothing between them (no validation), the fingers are written on a thread of their
  // own while the report draws its figures; the page waits for them (it shows their preview),
  // and their event still comes before the report's.
  const bool beside = writes.fingers && writes.report && !options.validate;
  if (writes.fingers && !beside) {
    stage(PipelineEvent::Kind::fingers, writes.fingers, res.fingers_s,
          [&](std::string& line) { return write_chosen_fingers(run, out / "fingers", line, options.robot); });
  }
  std::thread fingers_thread;
  PipelineEvent fingers_event;
  std::exception_ptr fingers_error;
  std::optional<double> fingers_s;
  bool fingers_reported = false;
  const auto fingers_done = [&] {
    if (fingers_reported) return;
    fingers_reported = true;
    fingers_thread.join();
    if (fingers_error) std::rethrow_exception(fingers_error);
    res.fingers_s = fingers_s;
    emit(fingers_event);
    if (!fingers_event.ok) {
      writes.fingers = false;
      removed(false);
    }
  };
  if (beside) {
    fingers_event.kind = PipelineEvent::Kind::fingers;
    fingers_event.run = &run;
    fingers_thread = std::thread([&] {
      const auto t0 = Clock::now();
      try {
        fingers_event.ok = write_chosen_fingers(run, out / "fingers", fingers_event.line, options.robot);
      } catch (...) {
        fingers_error = std::current_exception();
      }
      fingers_s = seconds_since(t0);
    });
  }
  // The thread is joined on every way out, a failed report and an exception included.
  struct Join {
    std::thread& t;
    ~Join() {
      if (t.joinable()) t.join();
    }
  } join{fingers_thread};
  if (options.validate) {
#ifdef FINGERFORGE_HAVE_SIM
    PipelineEvent e;
    e.kind = PipelineEvent::Kind::validated;
    e.run = &run;
    if (!chosen) {
      e.ok = false;
      emit(e);
    } else {
      const auto t0 = Clock::now();
      // An earlier run's validation.json must not outlive a validation that fails.
      std::error_code ec;
      std::filesystem::remove(out / sim::kValidationFile, ec);
      sim::ValidationOptions o;
      o.threads = options.design.threads;
      o.db = run.db_path;
      o.run_id = run.run_id;
      o.progress = options.validation_progress;
      o.executor = options.validation_executor;
      const sim::ValidationResult v = sim::validate_run(out, o);
      e.line = sim::validation_summary_text(v);
      emit(e);
      res.validation_s = seconds_since(t0);
    }
#else
    throw InputError("--validate: this fingerforge was built without MuJoCo and CGAL; install libmujoco-dev and "
                     "libcgal-dev and rebuild (the design results are in " + out.string() + ")");
#endif
  }
  if (writes.report) {
    const std::function<void()> before_page = beside ? std::function<void()>(fingers_done) : std::function<void()>();
    const auto t0 = Clock::now();
    PipelineEvent e;
    e.kind = PipelineEvent::Kind::report;
    e.run = &run;
    e.ok = write_run_report(run.db_path, run.run_id, out, e.line, options.report_pdf, before_page);
    if (beside) fingers_done();  // when the report failed before its page
    emit(e);
    if (!e.ok) {
      writes.report = false;
      removed(false);
    }
    res.report_s = seconds_since(t0);
  }
  return res;
}

}  // namespace fingerforge
