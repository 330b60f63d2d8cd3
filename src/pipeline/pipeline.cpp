// A design job end to end: design → fingers → validation → report (pipeline.hpp).
#include "fingerforge/pipeline/pipeline.hpp"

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
#include "fingerforge/cad/finger.hpp"
#endif
#ifdef FINGERFORGE_HAVE_SIM
#include "fingerforge/sim/validate.hpp"
#endif

namespace fingerforge {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

bool write_chosen_fingers(const DesignRun& run, const std::filesystem::path& out_dir, std::string& line) {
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
          [&](std::string& line) { return write_chosen_fingers(run, out / "fingers", line); });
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
        fingers_event.ok = write_chosen_fingers(run, out / "fingers", fingers_event.line);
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
